//! A well-conditioned physics layer for PGNN-II (docs "Off the training motion"): the
//! physics-guided inputs come in nearly collinear pairs, `r(t), r(t-1)`, `dr(t), dr(t-1)`
//! and `sign dr(t), sign dr(t-1)`, and on them the regressor is exactly rank deficient
//! (`ddr(t) = 4/Ts dr(t) + 4/Ts^2 (r(t-1) - r(t))`). Training can then turn a pair into
//! large opposite weights that cancel on the training motion and nowhere else (docs/own_motor.md's
//! Motor8 example: r(t) 659.2, r(t-1) 671.0, dr(t) -651.8, dr(t-1) +658.9 for fv = 12). The
//! physics model gives both inputs of a pair one weight (`fv (dr + dr1)`, `fc (sign + sign1)`,
//! 0 on the positions), so the penalty here is on the difference of each pair's physical
//! weights: the layer stays a sum of each pair, as the physics is.
//!
//! Residuals, one per pair, `sqrt(kappa N) (theta_a - theta_b) g_a / g_u`: the difference of
//! the physical weights on input `a`'s normalized scale (`g` the normalization's half
//! ranges), so that `kappa = 1` weighs a difference that moves the normalized output by
//! one unit like `N` samples of unit misfit. They are linear in the weights.

use nalgebra::{DMatrix, DVector};
use pgnn_network::Network;

use crate::augmented::ExtraResiduals;

/// The pairs of the physics-guided inputs (indices of `FeatureMap::PhysicsGuided`).
pub const PAIRS: [(usize, usize); 3] = [(2, 3), (4, 5), (6, 7)];

/// The pair-difference residuals of a PGNN-II.
#[derive(Debug, Clone)]
pub struct PairPenalty<'a> {
    /// The network (kind, normalization; `params` ignored). PGNN-II only.
    pub net: &'a Network,
    /// `sqrt(kappa N)`.
    pub weight: f64,
}

impl<'a> PairPenalty<'a> {
    /// The penalty of weight `kappa` for `samples` training samples.
    pub fn new(net: &'a Network, kappa: f64, samples: usize) -> Self {
        assert!(
            net.layout().linear,
            "the pair penalty needs PGNN-II's physics layer"
        );
        Self {
            net,
            weight: (kappa * samples as f64).sqrt(),
        }
    }

    /// Row `k` of the (constant) Jacobian: `weight` at `Wp_a`, `-weight g_a / g_b` at `Wp_b`.
    fn row(&self, k: usize) -> Vec<(usize, f64)> {
        let (a, b) = PAIRS[k];
        let l = self.net.layout();
        let (ga, gb) = (self.net.input_norm.gain(a), self.net.input_norm.gain(b));
        vec![(l.wp(a), self.weight), (l.wp(b), -self.weight * ga / gb)]
    }
}

impl ExtraResiduals for PairPenalty<'_> {
    fn len(&self) -> usize {
        PAIRS.len()
    }

    fn residuals(&self, p: &[f64]) -> DVector<f64> {
        DVector::from_fn(PAIRS.len(), |k, _| {
            self.row(k).iter().map(|&(i, c)| c * p[i]).sum()
        })
    }

    fn residuals_and_jacobian(&self, p: &[f64]) -> (DVector<f64>, DMatrix<f64>) {
        let mut j = DMatrix::zeros(PAIRS.len(), p.len());
        for k in 0..PAIRS.len() {
            for (i, c) in self.row(k) {
                j[(k, i)] = c;
            }
        }
        (self.residuals(p), j)
    }
}
