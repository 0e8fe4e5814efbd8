//! Training a network as a least-squares problem: residuals `out(x_t; p) - u_t` of the
//! normalized output on the normalized training data (the MSE is minimized in normalized
//! units, which has the same minimizer as in newtons).

use nalgebra::{DMatrix, DVector};
use pgnn_network::Network;

use crate::dataset::Normalized;
use crate::kernel::{self, Exec};
use crate::lm::{LeastSquaresProblem, NormalEquations};

/// Optional constraint of the physics layer: the mass weight (on `ddr`) stays above a
/// floor, as the paper suggests (`m > 0`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MassFloor {
    /// Index of the constrained parameter.
    pub index: usize,
    /// Smallest allowed value (normalized units).
    pub min: f64,
}

/// A network (its kind, activation, size and normalization; `params` ignored) on data.
#[derive(Debug, Clone)]
pub struct NetworkProblem<'a> {
    /// The network whose weights are trained.
    pub net: &'a Network,
    /// Normalized training data.
    pub data: &'a Normalized,
    /// Constraint of the physics layer.
    pub mass_floor: Option<MassFloor>,
}

impl NetworkProblem<'_> {
    /// Mean squared error of weights `p` on `data` in normalized units.
    pub fn mse_on(net: &Network, p: &[f64], data: &Normalized) -> f64 {
        Self::mse_on_with(net, p, data, Exec::Parallel)
    }

    /// [`Self::mse_on`] with the chunks run as `exec` says (same bits).
    pub fn mse_on_with(net: &Network, p: &[f64], data: &Normalized, exec: Exec) -> f64 {
        kernel::sum_of_squares_with(net, p, &data.columns, &data.target, exec)
            / data.len().max(1) as f64
    }

    fn row(&self, t: usize) -> Vec<f64> {
        self.data.columns.iter().map(|c| c[t]).collect()
    }
}

impl LeastSquaresProblem for NetworkProblem<'_> {
    fn num_params(&self) -> usize {
        self.net.layout().len()
    }

    fn num_residuals(&self) -> usize {
        self.data.len()
    }

    fn residuals(&self, p: &[f64]) -> DVector<f64> {
        DVector::from_iterator(
            self.data.len(),
            (0..self.data.len())
                .map(|t| self.net.output_with(p, &self.row(t)) - self.data.target[t]),
        )
    }

    fn jacobian(&self, p: &[f64]) -> DMatrix<f64> {
        let np = self.num_params();
        let mut j = DMatrix::zeros(self.data.len(), np);
        let mut g = vec![0.0; np];
        for t in 0..self.data.len() {
            self.net.output_and_gradient(p, &self.row(t), &mut g);
            for k in 0..np {
                j[(t, k)] = g[k];
            }
        }
        j
    }

    fn sum_of_squares(&self, p: &[f64]) -> f64 {
        kernel::sum_of_squares(self.net, p, &self.data.columns, &self.data.target)
    }

    fn normal_equations(&self, p: &[f64]) -> NormalEquations {
        kernel::normal_equations(self.net, p, &self.data.columns, &self.data.target).into()
    }

    fn project(&self, p: &mut [f64]) {
        if let Some(c) = self.mass_floor {
            p[c.index] = p[c.index].max(c.min);
        }
    }
}

impl From<kernel::Sums> for NormalEquations {
    fn from(s: kernel::Sums) -> Self {
        let np = s.p;
        // The upper triangle is what the kernels compute; the lower is its mirror.
        let jtj = DMatrix::from_fn(np, np, |a, b| s.jtj[a.min(b) * np + a.max(b)]);
        NormalEquations {
            jtj,
            jtr: DVector::from_vec(s.jtr),
            sse: s.sse,
        }
    }
}
