//! Where each weight lives in the flat parameter vector: `W1` (n x d, row-major), `b1`
//! (n), `W2` (n), the physics layer `Wp` (d, PGNN-II only), `b2` (1).

use serde::{Deserialize, Serialize};

/// Sizes of a one-hidden-layer network with an optional parallel linear layer.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Layout {
    /// Inputs `d`.
    pub inputs: usize,
    /// Hidden neurons `n`.
    pub hidden: usize,
    /// Whether the parallel linear (physics-guided) layer exists.
    pub linear: bool,
}

impl Layout {
    /// Total number of parameters, `None` when it does not fit a `usize` (sizes read from
    /// a file, e.g. `hidden` near 2^63, whose unchecked count would wrap to a small number).
    pub const fn checked_len(&self) -> Option<usize> {
        let Some(w1) = self.hidden.checked_mul(self.inputs) else {
            return None;
        };
        let Some(b1_w2) = self.hidden.checked_mul(2) else {
            return None;
        };
        let wp_b2 = if self.linear { self.inputs } else { 0 };
        match w1.checked_add(b1_w2) {
            Some(n) => match n.checked_add(wp_b2) {
                Some(n) => n.checked_add(1),
                None => None,
            },
            None => None,
        }
    }

    /// Total number of parameters, saturated at `usize::MAX` when [`Self::checked_len`]
    /// overflows. Saturating is safe for what callers do with it: no parameter vector can
    /// be `usize::MAX` long (a `Vec<f64>` holds at most `isize::MAX / 8` elements), so a
    /// layout that overflows never matches a vector ([`crate::Network::validate`] refuses
    /// it), and allocating it fails instead of building a short vector.
    pub const fn len(&self) -> usize {
        match self.checked_len() {
            Some(n) => n,
            None => usize::MAX,
        }
    }

    /// Never empty (there is always the output bias).
    pub const fn is_empty(&self) -> bool {
        false
    }

    /// Index of `W1[j][i]`.
    #[inline]
    pub const fn w1(&self, j: usize, i: usize) -> usize {
        j * self.inputs + i
    }

    /// Index of `b1[j]`.
    #[inline]
    pub const fn b1(&self, j: usize) -> usize {
        self.hidden * self.inputs + j
    }

    /// Index of `W2[j]`.
    #[inline]
    pub const fn w2(&self, j: usize) -> usize {
        self.hidden * self.inputs + self.hidden + j
    }

    /// Index of `Wp[i]` (PGNN-II only).
    #[inline]
    pub const fn wp(&self, i: usize) -> usize {
        self.hidden * self.inputs + 2 * self.hidden + i
    }

    /// Index of `b2`.
    #[inline]
    pub const fn b2(&self) -> usize {
        self.len() - 1
    }
}
