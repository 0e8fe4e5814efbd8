//! Training of the learned feedforwards (docs/paper.md §5): the identification data turned into
//! series-parallel regression data, Levenberg-Marquardt as MATLAB's `trainlm`, seeded
//! restarts across all cores, and a selection that guards against networks that
//! misbehave where the data are thin. Beyond the paper (Bolderman et al. 2022, Kon et al. 2022): PGNN-II
//! regularized towards its physics, or with the network kept out of the physics' span.

pub mod augmented;
pub mod certify;
pub mod compliance;
pub mod configuration;
pub mod dataset;
pub mod decomposition;
pub mod guard;
pub mod init;
pub mod isa;
pub mod kernel;
pub mod lcurve;
pub mod lm;
pub mod orthogonal;
pub mod pair_penalty;
pub mod physics_penalty;
pub mod prefilter;
pub mod prepared;
pub mod problem;
pub mod regularization;
mod regularized;
pub mod train;

pub use regularization::{LCurve, LCurvePoint, Lambda, Regularization};
