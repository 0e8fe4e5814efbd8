//! Per-channel normalization to [-1, 1] on the training data (MATLAB's `mapminmax`):
//! `y = 2 (x - xmin)/(xmax - xmin) - 1`; a constant channel is passed through as is.

use serde::{Deserialize, Serialize};

/// Minimum and maximum of each channel.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MinMax {
    /// Channel minima.
    pub min: Vec<f64>,
    /// Channel maxima.
    pub max: Vec<f64>,
}

impl MinMax {
    /// Fits the ranges of `dim` channels over `rows`.
    pub fn fit<'a>(dim: usize, rows: impl IntoIterator<Item = &'a [f64]>) -> Self {
        let mut min = vec![f64::INFINITY; dim];
        let mut max = vec![f64::NEG_INFINITY; dim];
        for row in rows {
            for i in 0..dim {
                min[i] = min[i].min(row[i]);
                max[i] = max[i].max(row[i]);
            }
        }
        Self { min, max }
    }

    /// `dim` channels of range [-1, 1]: the normalization is then the identity, so a
    /// network's weights are in physical units (for weights that are set, not fitted).
    pub fn identity(dim: usize) -> Self {
        Self {
            min: vec![-1.0; dim],
            max: vec![1.0; dim],
        }
    }

    /// Number of channels.
    pub fn dim(&self) -> usize {
        self.min.len()
    }

    /// Half-range of channel `i` (1 for a constant channel): `x = gain * xn + center`.
    #[inline]
    pub fn gain(&self, i: usize) -> f64 {
        let r = self.max[i] - self.min[i];
        if r > 0.0 { r / 2.0 } else { 1.0 }
    }

    /// Center of channel `i` (0 for a constant channel).
    #[inline]
    pub fn center(&self, i: usize) -> f64 {
        if self.max[i] > self.min[i] {
            (self.max[i] + self.min[i]) / 2.0
        } else {
            0.0
        }
    }

    /// Normalizes channel `i`.
    #[inline]
    pub fn apply(&self, i: usize, x: f64) -> f64 {
        let r = self.max[i] - self.min[i];
        if r > 0.0 {
            2.0 * (x - self.min[i]) / r - 1.0
        } else {
            x
        }
    }

    /// Inverts [`Self::apply`].
    #[inline]
    pub fn invert(&self, i: usize, xn: f64) -> f64 {
        let r = self.max[i] - self.min[i];
        if r > 0.0 {
            (xn + 1.0) * r / 2.0 + self.min[i]
        } else {
            xn
        }
    }

    /// True when every bound is finite and ordered.
    pub fn is_valid(&self) -> bool {
        self.min.len() == self.max.len()
            && self
                .min
                .iter()
                .zip(&self.max)
                .all(|(a, b)| a.is_finite() && b.is_finite() && a <= b)
    }
}
