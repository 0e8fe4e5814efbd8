//! The orthogonal-projection PGNN of Kon et al. 2022 (SPEC 6b) as extra least-squares
//! residuals.
//!
//! Stack the physics regressor over the training data, `Phi` (N x n_phy: the eight
//! physics-guided inputs in physical units, no intercept, [`Decomposition`]), take its
//! thin SVD `Phi = Q S V'` once, and penalize the network part's output in the span of Q:
//! `N V = sum_t r_t^2 + beta ||Q' f_NN(X)||^2`, i.e.
//! `V = MSE + beta (1/N) ||P f_NN||^2` with `P = Q Q'` the projection on the span.
//! Normalization of `beta`: both terms are mean squares over the training samples in the
//! normalized output units the network is trained in, so `beta` is dimensionless and does
//! not depend on `N` or the force scale. `f_NN = W2 h + b_NN` is the network part: the
//! hidden layer's output and the network's own output bias (the bias counts as network,
//! [`Decomposition`]). The extra residuals are the `rank` entries of `sqrt(beta) Q' f_NN`,
//! their Jacobian rows `sqrt(beta) Q' J_NN`.
//!
//! Why any `beta > 0` works: for given `f_NN` the data fit over the physics weights only
//! sees `(I - P) f_NN`, so the in-span part of the network can move to the physics layer
//! at no cost in data fit; as `beta` grows the physics weights tend to the least-squares
//! fit of `u` on `Phi` (tested in `tests/regularized_training.rs`).
//!
//! The regressor is rank deficient: `ddr(t) = 4/Ts dr(t) + 4/Ts^2 (r(t-1) - r(t))`
//! exactly (three-point differences of the same positions), so the span has dimension 7,
//! and Q keeps the singular vectors above [`RANK_TOLERANCE`] times the largest singular
//! value. The combination of physics weights along that null direction changes no output;
//! trainlm's steps never move along it (its Jacobian column combination is zero), so it
//! stays where it started (the friction compensator).

use nalgebra::{DMatrix, DVector};
use pgnn_network::Network;
use rayon::prelude::*;

use crate::augmented::{Augmented, ExtraResiduals};
use crate::dataset::Normalized;
use crate::decomposition::Decomposition;

/// Singular values below this times the largest are dropped from Q (the regressor's exact
/// linear relation leaves one at the level of rounding).
pub const RANK_TOLERANCE: f64 = 1e-9;

/// Samples per parallel chunk; chunk sums are added in chunk order, so results do not
/// depend on the number of threads.
const CHUNK: usize = 8192;

/// The orthonormal basis `Q` of the physics regressor's span over the training data.
#[derive(Debug, Clone, PartialEq)]
pub struct PhysicsBasis {
    /// `Q` (N x rank).
    pub q: DMatrix<f64>,
    /// `Q' 1` (the span's share of a constant).
    pub q_ones: DVector<f64>,
    /// The regressor's singular values, largest first (all of them, dropped ones included).
    pub singular_values: Vec<f64>,
}

impl PhysicsBasis {
    /// The basis of `split`'s regressor over `data`.
    pub fn new(split: &Decomposition, data: &Normalized) -> Self {
        let (n, d) = (data.len(), split.n_phy());
        let mut phi = DMatrix::zeros(n, d);
        let mut row = vec![0.0; d];
        for t in 0..n {
            split.regressor(data, t, &mut row);
            for i in 0..d {
                phi[(t, i)] = row[i];
            }
        }
        let svd = phi.svd(true, false);
        let u = svd.u.expect("U was asked for");
        let mut order: Vec<usize> = (0..svd.singular_values.len()).collect();
        order.sort_by(|&a, &b| svd.singular_values[b].total_cmp(&svd.singular_values[a]));
        let singular_values: Vec<f64> = order.iter().map(|&k| svd.singular_values[k]).collect();
        let top = singular_values.first().copied().unwrap_or(0.0);
        let kept: Vec<usize> = order
            .into_iter()
            .filter(|&k| top > 0.0 && svd.singular_values[k] > RANK_TOLERANCE * top)
            .collect();
        let q = DMatrix::from_fn(n, kept.len(), |t, c| u[(t, kept[c])]);
        let q_ones = DVector::from_fn(kept.len(), |c, _| q.column(c).sum());
        Self {
            q,
            q_ones,
            singular_values,
        }
    }

    /// Dimension of the span.
    pub fn rank(&self) -> usize {
        self.q.ncols()
    }
}

/// SPEC 6b's extra residuals `sqrt(beta) Q' f_NN(X)`.
#[derive(Debug, Clone)]
pub struct OrthogonalPenalty<'a> {
    /// The network (kind, normalization; `params` ignored).
    pub net: &'a Network,
    /// Normalized training data (the rows of Q).
    pub data: &'a Normalized,
    /// The physics/network split.
    pub split: Decomposition,
    /// Q.
    pub basis: &'a PhysicsBasis,
    /// The weight `beta`.
    pub beta: f64,
}

impl OrthogonalPenalty<'_> {
    /// `Q' (W2 h)` and, with `jacobian`, `Q' dh/dp` over the hidden indices (rank x P).
    fn projections(&self, p: &[f64], jacobian: bool) -> (DVector<f64>, DMatrix<f64>) {
        let (rank, np, d) = (
            self.basis.rank(),
            self.split.layout.len(),
            self.split.n_phy(),
        );
        let starts: Vec<usize> = (0..self.data.len()).step_by(CHUNK).collect();
        let parts: Vec<(DVector<f64>, DMatrix<f64>)> = starts
            .into_par_iter()
            .map(|s| {
                let mut e = DVector::zeros(rank);
                let mut j = DMatrix::zeros(rank, if jacobian { np } else { 0 });
                let (mut xn, mut g) = (vec![0.0; d], vec![0.0; np]);
                for t in s..(s + CHUNK).min(self.data.len()) {
                    for (i, x) in xn.iter_mut().enumerate() {
                        *x = self.data.columns[i][t];
                    }
                    let grad = jacobian.then_some(&mut g[..]);
                    let f = self.split.hidden_output(self.net, p, &xn, grad);
                    for c in 0..rank {
                        let q = self.basis.q[(t, c)];
                        e[c] += q * f;
                        if jacobian {
                            for k in self.split.hidden_indices() {
                                j[(c, k)] += q * g[k];
                            }
                        }
                    }
                }
                (e, j)
            })
            .collect();
        let mut e = DVector::zeros(rank);
        let mut j = DMatrix::zeros(rank, if jacobian { np } else { 0 });
        for (pe, pj) in parts {
            e += pe;
            j += pj;
        }
        (e, j)
    }
}

impl ExtraResiduals for OrthogonalPenalty<'_> {
    fn len(&self) -> usize {
        self.basis.rank()
    }

    fn residuals(&self, p: &[f64]) -> DVector<f64> {
        let (e, _) = self.projections(p, false);
        (e + &self.basis.q_ones * self.split.network_bias(p)) * self.beta.sqrt()
    }

    fn residuals_and_jacobian(&self, p: &[f64]) -> (DVector<f64>, DMatrix<f64>) {
        let w = self.beta.sqrt();
        let (e, mut j) = self.projections(p, true);
        let mut db = vec![0.0; self.split.layout.len()];
        self.split.network_bias_gradient(&mut db);
        for c in 0..self.basis.rank() {
            for (k, &b) in db.iter().enumerate() {
                j[(c, k)] += self.basis.q_ones[c] * b;
            }
        }
        let e = (e + &self.basis.q_ones * self.split.network_bias(p)) * w;
        (e, j * w)
    }
}

/// The orthogonal-projection training problem.
pub type Orthogonal<'a> = Augmented<'a, OrthogonalPenalty<'a>>;
