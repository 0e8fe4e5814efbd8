//! Training of the learned feedforwards (docs/paper.md §5): the identification data turned into
//! series-parallel regression data, Levenberg-Marquardt as MATLAB's `trainlm`, seeded
//! restarts across all cores, and a selection that guards against networks that
//! misbehave where the data are thin.

pub mod certify;
pub mod dataset;
pub mod guard;
pub mod init;
pub mod kernel;
pub mod lm;
pub mod problem;
pub mod train;
