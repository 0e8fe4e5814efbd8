//! Levenberg-Marquardt as MATLAB's `trainlm` does it (docs/paper.md §5): the problem as a trait,
//! the solver as a builder of `with_*` settings, the termination reason as an enum.
//!
//! Why not the `levenberg-marquardt` crate: it is MINPACK's trust-region method on an
//! explicit Jacobian (QR of an `N x P` matrix, 110,000 x 49 here, every iteration), with
//! no hook for validation stopping. `trainlm` solves the normal equations
//! `(J'J + mu I) dw = -J'r` with a `mu` schedule and stops on validation failures, and
//! its `J'J` can be accumulated block by block without ever forming `J`.

mod problem;
mod solver;

pub use problem::{LeastSquaresProblem, NormalEquations};
pub use solver::{Termination, TrainLm, TrainReport, Validation};
