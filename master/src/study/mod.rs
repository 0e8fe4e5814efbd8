//! The paper's study (`pgnn reproduce`): identification, least-squares baselines, the
//! twelve network configurations trained with restarts, every model evaluated in closed
//! loop on the three references, Tables II and III, the claims, the report and figures.
//!
//! The study logic does not know how a loop is simulated: an [`Evaluator`] runs the
//! identification experiment and the tracking runs, either through the FMUs and the
//! co-simulation master (the default) or in process.

pub mod claims;
pub mod cosim_evaluator;
pub mod evaluator;
pub mod figures;
pub mod models;
pub mod report;
pub mod results;
pub mod tables;

pub use evaluator::{Evaluator, InProcess};
