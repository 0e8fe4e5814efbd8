//! Physics of the coreless linear motor (CLM) study of Bolderman, Lazar and Butler,
//! "Physics-Guided Neural Networks for Inversion-based Feedforward Control applied to
//! Linear Motors" (IEEE CCTA 2021), as plain Rust: no FMI here, so that the FMUs, the
//! master and the training all reuse one implementation and are checked against it.
//!
//! - [`params`]: Table I and the force ripple;
//! - [`plant`]: the motor with an exact stick/slip integrator;
//! - [`feedback`]: the (corrected) PID of eq. (3), Tustin-discretized;
//! - [`trajectory`]: third-order references and back-and-forth cycles;
//! - [`feedforward`]: the recursive inverse-model feedforwards (eq. (7));
//! - [`closed_loop`]: the sampled-data loop of Fig. 2;
//! - [`identification`]: the dithered experiment and least-squares baselines;
//! - [`measurement`]: encoder quantization and position noise;
//! - [`envelope`]: the operating envelope the user declares (extrapolation grid, motions).
//!
//! # Ripple default
//! The default plant has a force ripple of one harmonic, [`params::Ripple::DEFAULT_AMPLITUDE`]
//! newton at a magnet pitch of [`params::Ripple::DEFAULT_PERIOD`] metre. The paper's model has a
//! ripple of unpublished size; under the 5 Hz feedback a 1 N ripple alone leaves tens
//! of micrometres of tracking error, so the paper's "< 10 um" implies a ripple of order
//! 0.1 N (see docs/deviations.md for the measurements behind the choice).

pub mod closed_loop;
pub mod controller;
pub mod dither;
pub mod envelope;
pub mod error;
pub mod evaluation;
pub mod feedback;
pub mod feedforward;
pub mod identification;
pub mod measurement;
pub mod params;
pub mod plant;
pub mod position_force;
pub mod trajectory;

pub use error::ParameterError;
pub use params::{PlantParams, TS};
