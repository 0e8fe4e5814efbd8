//! A [`NetworkProblem`] with what a training's epochs share: how each pass over the data
//! runs ([`Exec`]: serial when restarts already fill every core) and PGNN-II's constant
//! block of `J'J`, computed once per training instead of once per epoch. Same bits as
//! the plain problem; `trainlm` sees no difference.

use nalgebra::{DMatrix, DVector};

use crate::kernel::{self, ConstantBlock, Exec};
use crate::lm::{LeastSquaresProblem, NormalEquations};
use crate::problem::NetworkProblem;

/// The problem with its shared parts.
#[derive(Debug, Clone)]
pub struct PreparedProblem<'a> {
    /// The network on its training data.
    pub problem: NetworkProblem<'a>,
    /// How the kernels run.
    pub exec: Exec,
    /// PGNN-II's constant block of this problem's data (ignored for layouts without a
    /// physics layer).
    pub constant: Option<&'a ConstantBlock>,
}

impl LeastSquaresProblem for PreparedProblem<'_> {
    fn num_params(&self) -> usize {
        self.problem.num_params()
    }

    fn num_residuals(&self) -> usize {
        self.problem.num_residuals()
    }

    fn residuals(&self, p: &[f64]) -> DVector<f64> {
        self.problem.residuals(p)
    }

    fn jacobian(&self, p: &[f64]) -> DMatrix<f64> {
        self.problem.jacobian(p)
    }

    fn sum_of_squares(&self, p: &[f64]) -> f64 {
        let data = self.problem.data;
        kernel::sum_of_squares_with(self.problem.net, p, &data.columns, &data.target, self.exec)
    }

    fn normal_equations(&self, p: &[f64]) -> NormalEquations {
        let data = self.problem.data;
        let s = kernel::normal_equations_with(
            self.problem.net,
            p,
            &data.columns,
            &data.target,
            self.exec,
            self.constant,
        );
        NormalEquations::from(s)
    }

    fn project(&self, p: &mut [f64]) {
        self.problem.project(p);
    }
}
