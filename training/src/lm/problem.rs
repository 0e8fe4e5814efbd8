//! A nonlinear least-squares problem `min_p sum_i r_i(p)^2`.

use nalgebra::{DMatrix, DVector};

/// `J'J`, `J'r` and `r'r` at one parameter vector.
#[derive(Debug, Clone, PartialEq)]
pub struct NormalEquations {
    /// `J'J` (symmetric, `P x P`).
    pub jtj: DMatrix<f64>,
    /// `J'r`.
    pub jtr: DVector<f64>,
    /// `r'r`.
    pub sse: f64,
}

/// The problem: residuals and their Jacobian at a parameter vector.
///
/// Small problems implement [`Self::residuals`] and [`Self::jacobian`] and take the
/// default normal equations; large ones override [`Self::normal_equations`] and
/// [`Self::sum_of_squares`] to accumulate without forming `J`, keeping `jacobian` for
/// the finite-difference tests.
pub trait LeastSquaresProblem {
    /// Number of parameters `P`.
    fn num_params(&self) -> usize;

    /// Number of residuals `N` (the MSE is `sse / N`).
    fn num_residuals(&self) -> usize;

    /// Residuals `r(p)`.
    fn residuals(&self, p: &[f64]) -> DVector<f64>;

    /// Jacobian `dr/dp` (`N x P`).
    fn jacobian(&self, p: &[f64]) -> DMatrix<f64>;

    /// `r'r` at `p`.
    fn sum_of_squares(&self, p: &[f64]) -> f64 {
        self.residuals(p).norm_squared()
    }

    /// `J'J`, `J'r`, `r'r` at `p`.
    fn normal_equations(&self, p: &[f64]) -> NormalEquations {
        let j = self.jacobian(p);
        let r = self.residuals(p);
        NormalEquations {
            jtj: j.tr_mul(&j),
            jtr: j.tr_mul(&r),
            sse: r.norm_squared(),
        }
    }

    /// Projects `p` onto the feasible set after each step (constraints); default none.
    fn project(&self, _p: &mut [f64]) {}
}
