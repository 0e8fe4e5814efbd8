//! Training of the learned feedforwards (SPEC 5): the identification data turned into
//! series-parallel regression data, Levenberg-Marquardt as MATLAB's `trainlm`, seeded
//! restarts across all cores, and a selection that guards against networks that
//! misbehave where the data are thin.

pub mod lm;
pub mod dataset;
pub mod kernel;
pub mod problem;
pub mod guard;
pub mod init;
pub mod train;
