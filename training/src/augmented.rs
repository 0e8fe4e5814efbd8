//! The network's data residuals with extra residuals appended (a regularization written as
//! least squares, so that trainlm applies unchanged). The data part keeps its block kernels
//! ([`NetworkProblem`]); the extra part is a handful of rows whose `J'J`, `J'r` and `r'r`
//! are added to the data part's [`NormalEquations`].

use nalgebra::{DMatrix, DVector};

use crate::lm::{LeastSquaresProblem, NormalEquations};
use crate::problem::NetworkProblem;

/// A few residuals `e(p)` beside the data residuals.
pub trait ExtraResiduals: Sync {
    /// How many.
    fn len(&self) -> usize;

    /// True without residuals.
    fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// `e(p)`.
    fn residuals(&self, p: &[f64]) -> DVector<f64>;

    /// `e(p)'e(p)`; by default from [`Self::residuals`].
    fn sum_of_squares(&self, p: &[f64]) -> f64 {
        self.residuals(p).norm_squared()
    }

    /// `e(p)` and its Jacobian (`len() x P`), together (they may share a pass over data).
    fn residuals_and_jacobian(&self, p: &[f64]) -> (DVector<f64>, DMatrix<f64>);

    /// `J'J`, `J'r`, `r'r` of these residuals alone (`P x P`); by default from the dense
    /// Jacobian.
    fn normal_equations(&self, p: &[f64]) -> NormalEquations {
        let (e, je) = self.residuals_and_jacobian(p);
        NormalEquations {
            jtj: je.tr_mul(&je),
            jtr: je.tr_mul(&e),
            sse: e.norm_squared(),
        }
    }
}

/// The data residuals of `data`, then `extra`'s.
#[derive(Debug, Clone)]
pub struct Augmented<'a, E> {
    /// The data part.
    pub data: NetworkProblem<'a>,
    /// The extra rows.
    pub extra: E,
}

impl<E: ExtraResiduals> LeastSquaresProblem for Augmented<'_, E> {
    fn num_params(&self) -> usize {
        self.data.num_params()
    }

    fn num_residuals(&self) -> usize {
        self.data.num_residuals() + self.extra.len()
    }

    fn residuals(&self, p: &[f64]) -> DVector<f64> {
        let (a, b) = (self.data.residuals(p), self.extra.residuals(p));
        DVector::from_iterator(a.len() + b.len(), a.iter().chain(b.iter()).copied())
    }

    fn jacobian(&self, p: &[f64]) -> DMatrix<f64> {
        let a = self.data.jacobian(p);
        let (_, b) = self.extra.residuals_and_jacobian(p);
        let mut j = DMatrix::zeros(a.nrows() + b.nrows(), a.ncols());
        j.rows_mut(0, a.nrows()).copy_from(&a);
        j.rows_mut(a.nrows(), b.nrows()).copy_from(&b);
        j
    }

    fn sum_of_squares(&self, p: &[f64]) -> f64 {
        self.data.sum_of_squares(p) + self.extra.sum_of_squares(p)
    }

    fn normal_equations(&self, p: &[f64]) -> NormalEquations {
        let mut ne = self.data.normal_equations(p);
        let extra = self.extra.normal_equations(p);
        ne.jtj += extra.jtj;
        ne.jtr += extra.jtr;
        ne.sse += extra.sse;
        ne
    }

    fn project(&self, p: &mut [f64]) {
        self.data.project(p);
    }
}

/// Two sets of extra residuals, one after the other.
impl<A: ExtraResiduals, B: ExtraResiduals> ExtraResiduals for (A, B) {
    fn len(&self) -> usize {
        self.0.len() + self.1.len()
    }

    fn residuals(&self, p: &[f64]) -> DVector<f64> {
        let (a, b) = (self.0.residuals(p), self.1.residuals(p));
        DVector::from_iterator(a.len() + b.len(), a.iter().chain(b.iter()).copied())
    }

    fn sum_of_squares(&self, p: &[f64]) -> f64 {
        self.0.sum_of_squares(p) + self.1.sum_of_squares(p)
    }

    fn residuals_and_jacobian(&self, p: &[f64]) -> (DVector<f64>, DMatrix<f64>) {
        let ((ea, ja), (eb, jb)) = (
            self.0.residuals_and_jacobian(p),
            self.1.residuals_and_jacobian(p),
        );
        let mut j = DMatrix::zeros(ja.nrows() + jb.nrows(), p.len());
        j.rows_mut(0, ja.nrows()).copy_from(&ja);
        j.rows_mut(ja.nrows(), jb.nrows()).copy_from(&jb);
        let e = DVector::from_iterator(ea.len() + eb.len(), ea.iter().chain(eb.iter()).copied());
        (e, j)
    }

    fn normal_equations(&self, p: &[f64]) -> NormalEquations {
        let mut a = self.0.normal_equations(p);
        let b = self.1.normal_equations(p);
        a.jtj += b.jtj;
        a.jtr += b.jtr;
        a.sse += b.sse;
        a
    }
}

/// No residuals where a penalty is not asked for.
impl<A: ExtraResiduals> ExtraResiduals for Option<A> {
    fn len(&self) -> usize {
        self.as_ref().map_or(0, A::len)
    }

    fn residuals(&self, p: &[f64]) -> DVector<f64> {
        self.as_ref()
            .map_or_else(|| DVector::zeros(0), |a| a.residuals(p))
    }

    fn sum_of_squares(&self, p: &[f64]) -> f64 {
        self.as_ref().map_or(0.0, |a| a.sum_of_squares(p))
    }

    fn residuals_and_jacobian(&self, p: &[f64]) -> (DVector<f64>, DMatrix<f64>) {
        self.as_ref().map_or_else(
            || (DVector::zeros(0), DMatrix::zeros(0, p.len())),
            |a| a.residuals_and_jacobian(p),
        )
    }

    fn normal_equations(&self, p: &[f64]) -> NormalEquations {
        match self {
            Some(a) => a.normal_equations(p),
            None => NormalEquations {
                jtj: DMatrix::zeros(p.len(), p.len()),
                jtr: DVector::zeros(p.len()),
                sse: 0.0,
            },
        }
    }
}
