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
    /// Total number of parameters.
    pub const fn len(&self) -> usize {
        self.hidden * self.inputs + 2 * self.hidden + if self.linear { self.inputs } else { 0 } + 1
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
