//! The regularized PGNN of Bolderman et al. 2022 as extra least-squares
//! residuals, and its optimized initialization.
//!
//! Cost, in N^2 as MATLAB's `mse` measures it (outputs denormalized, weights in the
//! normalized coordinates of `mapminmax`):
//! `V = (1/N) sum_t (u_t - u_hat_t)^2 + (lambda/n_phy) ||Lambda_phy (theta_phy - theta*)||^2
//!      + (lambda/n_NN) ||theta_NN||^2`.
//! trainlm minimizes `N V / g_u^2` (the data part is then the plain sum of squares in
//! normalized units the network is trained on; `g_u` the output's half-range):
//! - `theta_phy` = the physics layer's weights `Wp` (n_phy = 8), `theta*` = the friction
//!   compensator's, the start PGNN-II already uses ([`Network::normalized_linear`]).
//! - `theta_NN` = `W1`, `b1`, `W2` and the network's own output bias `b_NN`
//!   ([`Decomposition`]), `Lambda_NN = I`: the normalized weights against a data fit in
//!   N^2, so their rows carry `1/g_u`. (Against the normalized data fit, about 1e-5 here,
//!   `Lambda_NN = I` would crush the network for any `lambda` of the toolbox's range.)
//! - `Lambda_phy = sqrt(MSE* / n_phy) diag(|theta*|)^-1` (eps = 1), `MSE*` the friction
//!   compensator's training MSE: each physics weight is penalized relative to its own size,
//!   which makes the term the same in any units. Where `theta*_i` is zero (the weights on
//!   `r(t)` and `r(t-1)`, which the friction model does not use) the relative deviation is
//!   undefined; the rule here: such a weight is scaled by the largest `|theta*_j|` instead,
//!   so moving it by `delta` costs as much as moving the dominant physics term (the mass or
//!   the `-1` on `u(t-1)`, which are about 1 in normalized units) by `delta`.
//!   "Zero" means below `1e-9` times that largest weight.

use nalgebra::{DMatrix, DVector};
use pgnn_network::Network;

use crate::augmented::{Augmented, ExtraResiduals};
use crate::decomposition::Decomposition;
use crate::lm::{LeastSquaresProblem, NormalEquations};

/// A `theta*` entry below this times the largest `|theta*|` counts as zero.
pub const ZERO_WEIGHT: f64 = 1e-9;

/// The physics-layer scaling `Lambda_phy` (its diagonal) and the penalty's reference.
#[derive(Debug, Clone, PartialEq)]
pub struct PhysicsScaling {
    /// `theta*` in normalized units (one per physics-layer weight).
    pub theta_star: Vec<f64>,
    /// The diagonal of `Lambda_phy`.
    pub diag: Vec<f64>,
}

impl PhysicsScaling {
    /// `Lambda_phy` for `theta*` (normalized) and the physics model's normalized training
    /// MSE `mse_star`.
    pub fn new(theta_star: &[f64], mse_star: f64) -> Self {
        let n_phy = theta_star.len() as f64;
        let sigma = (mse_star / n_phy).sqrt();
        let largest = theta_star.iter().fold(0.0_f64, |m, t| m.max(t.abs()));
        let largest = if largest > 0.0 { largest } else { 1.0 };
        let diag = theta_star
            .iter()
            .map(|t| {
                let size = if t.abs() > ZERO_WEIGHT * largest {
                    t.abs()
                } else {
                    largest
                };
                sigma / size
            })
            .collect();
        Self {
            theta_star: theta_star.to_vec(),
            diag,
        }
    }
}

/// One linear residual `sum_k coef_k p_k + constant`.
#[derive(Debug, Clone, PartialEq)]
struct LinearRow {
    coef: Vec<(usize, f64)>,
    constant: f64,
}

impl LinearRow {
    fn value(&self, p: &[f64]) -> f64 {
        self.coef.iter().map(|&(k, a)| a * p[k]).sum::<f64>() + self.constant
    }
}

/// The penalty rows of Bolderman et al. 2022, linear in the weights.
#[derive(Debug, Clone, PartialEq)]
pub struct PhysicsPenalty {
    /// The decomposition into physics and network parameters.
    pub split: Decomposition,
    /// `Lambda_phy` and `theta*`.
    pub scaling: PhysicsScaling,
    /// The weight `lambda`.
    pub lambda: f64,
    /// Training samples `N`.
    pub samples: usize,
    /// `g_u`, the output's half-range: newtons per normalized unit.
    pub output_gain: f64,
    num_params: usize,
    /// The unweighted rows (`lambda = 1`, `N = 1`, normalized units): physics ones first,
    /// then `W1`, `b1`, `W2`, then `b_NN`.
    rows: Vec<LinearRow>,
}

impl PhysicsPenalty {
    /// The penalty for `net` (PGNN-II; its normalization), `theta*` and `MSE*` in
    /// normalized units ([`PhysicsScaling`]), weight `lambda`, `samples` training samples.
    pub fn new(net: &Network, scaling: PhysicsScaling, lambda: f64, samples: usize) -> Self {
        let split = Decomposition::new(net);
        let l = split.layout;
        let (n_phy, n_nn) = (split.n_phy() as f64, split.n_nn() as f64);
        let mut rows = Vec::new();
        for i in 0..l.inputs {
            let s = scaling.diag[i] / n_phy.sqrt();
            rows.push(LinearRow {
                coef: vec![(l.wp(i), s)],
                constant: -s * scaling.theta_star[i],
            });
        }
        let output_gain = net.output_norm.gain(0);
        let w = 1.0 / (n_nn.sqrt() * output_gain);
        for k in split.hidden_indices() {
            rows.push(LinearRow {
                coef: vec![(k, w)],
                constant: 0.0,
            });
        }
        let mut bias = vec![(l.b2(), w)];
        bias.extend((0..l.inputs).map(|i| (l.wp(i), -w * split.input_offset[i])));
        rows.push(LinearRow {
            coef: bias,
            constant: w * split.output_offset,
        });
        Self {
            split,
            scaling,
            lambda,
            samples,
            output_gain,
            num_params: l.len(),
            rows,
        }
    }

    /// The same penalty with another weight.
    pub fn with_lambda(&self, lambda: f64) -> Self {
        Self {
            lambda,
            ..self.clone()
        }
    }

    fn weight(&self) -> f64 {
        (self.samples as f64 * self.lambda).sqrt()
    }

    /// The regularization term without its weight, `(1/n_phy) ||Lambda_phy (theta_phy -
    /// theta*)||^2 + (1/n_NN) ||theta_NN||^2` at `p`, in N^2 like the data fit (what the
    /// L-curve plots).
    pub fn penalty(&self, p: &[f64]) -> f64 {
        self.rows.iter().map(|r| r.value(p).powi(2)).sum::<f64>() * self.output_gain.powi(2)
    }
}

impl ExtraResiduals for PhysicsPenalty {
    fn len(&self) -> usize {
        self.rows.len()
    }

    fn residuals(&self, p: &[f64]) -> DVector<f64> {
        let w = self.weight();
        DVector::from_iterator(self.rows.len(), self.rows.iter().map(|r| w * r.value(p)))
    }

    fn residuals_and_jacobian(&self, p: &[f64]) -> (DVector<f64>, DMatrix<f64>) {
        let w = self.weight();
        let mut j = DMatrix::zeros(self.rows.len(), self.num_params);
        for (i, r) in self.rows.iter().enumerate() {
            for &(k, a) in &r.coef {
                j[(i, k)] += w * a;
            }
        }
        (self.residuals(p), j)
    }

    /// Sparse: each row touches one weight, the bias row nine.
    fn normal_equations(&self, p: &[f64]) -> NormalEquations {
        let w = self.weight();
        let n = self.num_params;
        let (mut jtj, mut jtr, mut sse) = (DMatrix::zeros(n, n), DVector::zeros(n), 0.0);
        for r in &self.rows {
            let e = w * r.value(p);
            sse += e * e;
            for &(a, ca) in &r.coef {
                jtr[a] += w * ca * e;
                for &(b, cb) in &r.coef {
                    jtj[(a, b)] += w * ca * w * cb;
                }
            }
        }
        NormalEquations { jtj, jtr, sse }
    }
}

/// The regularized training problem.
pub type Regularized<'a> = Augmented<'a, PhysicsPenalty>;

/// The indices the optimized initialization solves for: `W2`, `Wp`, `b2` (the output layer
/// and the physics layer; Bolderman et al. 2022's `[W_out, b_out, theta_phy]`).
pub fn output_indices(problem: &Regularized<'_>) -> Vec<usize> {
    let l = problem.extra.split.layout;
    let mut z: Vec<usize> = (0..l.hidden).map(|j| l.w2(j)).collect();
    z.extend((0..l.inputs).map(|i| l.wp(i)));
    z.push(l.b2());
    z
}

/// Bolderman et al. 2022's optimized initialization: with the hidden layer of `p0` fixed, the weights
/// of [`output_indices`] that minimize the regularized cost. The residuals are linear in
/// them, so one Gauss-Newton step from `p0` on that block reaches the minimizer exactly
/// (solved through the symmetric eigen-decomposition, smallest eigenvalues below
/// `1e-13` of the largest dropped: minimum-norm where `lambda = 0` leaves a direction
/// free). Whatever output weights `p0` holds are irrelevant (the toolbox's scaling of its
/// random output weights by 1e-3 therefore changes nothing here). The mass floor is applied
/// after.
pub fn optimized_init(problem: &Regularized<'_>, mut p0: Vec<f64>) -> Vec<f64> {
    let z = output_indices(problem);
    let ne = problem.normal_equations(&p0);
    let h = DMatrix::from_fn(z.len(), z.len(), |a, b| ne.jtj[(z[a], z[b])]);
    let g = DVector::from_fn(z.len(), |a, _| ne.jtr[z[a]]);
    let eig = h.symmetric_eigen();
    let top = eig.eigenvalues.amax();
    let mut step = DVector::zeros(z.len());
    for (k, &ev) in eig.eigenvalues.iter().enumerate() {
        if ev > 1e-13 * top {
            let v = eig.eigenvectors.column(k);
            step -= v * (v.dot(&g) / ev);
        }
    }
    for (a, &k) in z.iter().enumerate() {
        p0[k] += step[a];
    }
    problem.project(&mut p0);
    p0
}
