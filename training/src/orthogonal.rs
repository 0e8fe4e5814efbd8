//! The orthogonal-projection PGNN of Kon et al. 2022 as extra least-squares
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

use crate::augmented::{Augmented, ExtraResiduals};
use crate::dataset::Normalized;
use crate::decomposition::Decomposition;
use crate::kernel;

/// Singular values below this times the largest are dropped from Q (the regressor's exact
/// linear relation leaves one at the level of rounding).
pub const RANK_TOLERANCE: f64 = 1e-9;

/// Samples per chunk of the reference loop (the kernel's chunks): chunk sums are added
/// in chunk order, so results do not depend on the number of threads.
#[cfg(test)]
const CHUNK: usize = kernel::CHUNK;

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

/// The extra residuals of Kon et al. 2022, `sqrt(beta) Q' f_NN(X)`.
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
    /// One pass of the block kernels over the data ([`kernel::projections`]); the bits
    /// are those of the per-sample loop [`Self::projections_per_sample`].
    fn projections(&self, p: &[f64], jacobian: bool) -> (DVector<f64>, DMatrix<f64>) {
        let (rank, np, n) = (self.basis.rank(), self.split.layout.len(), self.data.len());
        let q: Vec<&[f64]> = (0..rank)
            .map(|c| &self.basis.q.as_slice()[c * n..(c + 1) * n])
            .collect();
        let (e, jh) = kernel::projections(self.net, p, &self.data.columns, &q, jacobian);
        let mut j = DMatrix::zeros(rank, if jacobian { np } else { 0 });
        if jacobian {
            let h = self.split.hidden_indices().len();
            for c in 0..rank {
                for k in self.split.hidden_indices() {
                    j[(c, k)] = jh[c * h + k];
                }
            }
        }
        (DVector::from_vec(e), j)
    }

    /// [`Self::projections`] sample by sample through `Network::output_and_gradient`: the
    /// reference the kernel is tested against.
    #[cfg(test)]
    fn projections_per_sample(&self, p: &[f64], jacobian: bool) -> (DVector<f64>, DMatrix<f64>) {
        let (rank, np, d) = (
            self.basis.rank(),
            self.split.layout.len(),
            self.split.n_phy(),
        );
        let starts: Vec<usize> = (0..self.data.len()).step_by(CHUNK).collect();
        let parts: Vec<(DVector<f64>, DMatrix<f64>)> = starts
            .into_iter()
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::isa::Isa;
    use pgnn_network::{Activation, Kind, MinMax};

    /// The block kernels give the bits of the per-sample loop on every instruction set,
    /// over two chunks and a partial block.
    #[test]
    fn the_kernel_projections_have_the_bits_of_the_per_sample_loop() {
        let n = CHUNK + 1000 + 37;
        let l = Kind::Pgnn2.layout(2);
        let columns: Vec<Vec<f64>> = (0..l.inputs)
            .map(|i| {
                (0..n)
                    .map(|t| ((t * (i + 3)) as f64 * 0.001 + i as f64).sin())
                    .collect()
            })
            .collect();
        let data = Normalized {
            target: (0..n).map(|t| (t as f64 * 0.0007).cos()).collect(),
            columns,
        };
        let norm = |d: usize| MinMax {
            min: (0..d).map(|i| -1.0 - 0.1 * i as f64).collect(),
            max: (0..d).map(|i| 2.0 + 0.3 * i as f64).collect(),
        };
        for (activation, hidden) in [(Activation::Tanh, 2), (Activation::Relu, 4)] {
            let l = Kind::Pgnn2.layout(hidden);
            let net = Network {
                kind: Kind::Pgnn2,
                activation,
                hidden,
                input_norm: norm(l.inputs),
                output_norm: norm(1),
                ts: 1e-3,
                params: (0..l.len()).map(|k| (k as f64 * 0.37).sin()).collect(),
            };
            let split = Decomposition::new(&net);
            let basis = PhysicsBasis::new(&split, &data);
            let penalty = OrthogonalPenalty {
                net: &net,
                data: &data,
                split: split.clone(),
                basis: &basis,
                beta: 1.0,
            };
            let p = &net.params;
            let q: Vec<&[f64]> = (0..basis.rank())
                .map(|c| &basis.q.as_slice()[c * n..(c + 1) * n])
                .collect();
            let h = split.hidden_indices().len();
            for jacobian in [false, true] {
                let (e, j) = penalty.projections_per_sample(p, jacobian);
                let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                let want_j: Vec<f64> = (0..basis.rank())
                    .flat_map(|c| (0..h).map(move |k| (c, k)))
                    .filter(|_| jacobian)
                    .map(|(c, k)| j[(c, k)])
                    .collect();
                for isa in Isa::available() {
                    let (ke, kj) =
                        kernel::projections_isa(isa, &net, p, &data.columns, &q, jacobian);
                    assert_eq!(bits(&ke), bits(e.as_slice()), "{isa} {activation:?}");
                    assert_eq!(bits(&kj), bits(&want_j), "{isa} {activation:?} J");
                }
                let (pe, pj) = penalty.projections(p, jacobian);
                assert_eq!(pe, e);
                assert_eq!(pj, j);
            }
        }
    }
}
