//! `pgnn train --certify`: training with the stability certificate imposed (after Bolderman
//! et al. 2023). After every trainlm step (and on the initial weights) the weights
//! are projected onto `L <= max` by scaling the weights through which `u(t-1)` enters
//! ([`Network::scale_u_prev_weights`]), which scales the bound by the same factor; the
//! step is then accepted only if the projected weights lower the error, as trainlm's
//! projection of the mass floor is.
//!
//! What this does to the paper's form: its physics weight on `u(t-1)` is -1 (eq. (7)),
//! so a certified PGNN-II must give up that structure: its `|theta_u|` stays below 1 and
//! the network has to explain the rest of `-u(t-1)` from the other inputs.

use nalgebra::{DMatrix, DVector};
use pgnn_network::Network;

use crate::lm::{LeastSquaresProblem, NormalEquations};

/// The largest Lipschitz bound `--certify` allows: below 1 with a margin, so that the
/// stored certificate holds also after rounding.
pub const CERTIFY_MAX_LIPSCHITZ: f64 = 0.99;

/// Projects `p` (weights of `net`'s layout) onto `L <= max`.
pub fn project(net: &Network, p: &mut [f64], max: f64) {
    let l = net.u_prev_lipschitz_bound_with(p);
    if l > max {
        net.scale_u_prev_weights(p, max / l);
    }
}

/// `inner` with the certificate imposed by [`project`] after its own projection.
#[derive(Debug, Clone)]
pub struct Certified<'a, P: ?Sized> {
    /// The problem trained.
    pub inner: &'a P,
    /// The network whose weights `p` are (layout and normalization).
    pub net: &'a Network,
    /// The largest Lipschitz bound allowed (physical units).
    pub max_lipschitz: f64,
}

impl<P: LeastSquaresProblem + ?Sized> LeastSquaresProblem for Certified<'_, P> {
    fn num_params(&self) -> usize {
        self.inner.num_params()
    }

    fn num_residuals(&self) -> usize {
        self.inner.num_residuals()
    }

    fn residuals(&self, p: &[f64]) -> DVector<f64> {
        self.inner.residuals(p)
    }

    fn jacobian(&self, p: &[f64]) -> DMatrix<f64> {
        self.inner.jacobian(p)
    }

    fn sum_of_squares(&self, p: &[f64]) -> f64 {
        self.inner.sum_of_squares(p)
    }

    fn normal_equations(&self, p: &[f64]) -> NormalEquations {
        self.inner.normal_equations(p)
    }

    fn project(&self, p: &mut [f64]) {
        self.inner.project(p);
        project(self.net, p, self.max_lipschitz);
    }
}
