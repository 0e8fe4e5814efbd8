//! The learned inverse models of the paper (docs/paper.md §4): NNARX (eq. (10)),
//! PGNN-I (eq. (15)) and PGNN-II (eq. (16)): a multi-layer
//! perceptron with one hidden layer, inputs and output normalized to [-1, 1], and for
//! PGNN-II a parallel linear physics-guided layer on the same inputs.
//!
//! This crate holds inference and the analytic gradient with respect to every weight
//! (what training needs), the bound on the recursion's gain through `u(t-1)` (after Bolderman et al. 2023)
//! and PGNN-II's physics layer in physical units; the training itself is `pgnn-training`.

mod activation;
mod features;
mod layout;
mod network;
mod normalization;
mod physics_parameters;
mod recursion;

pub use activation::{Activation, relu, tanh};
pub use features::{FeatureMap, Features, MAX_FEATURES};
pub use layout::Layout;
pub use network::{Kind, Network, NetworkError};
pub use normalization::MinMax;
pub use physics_parameters::PhysicsParameters;
pub use recursion::SlopeRange;
