//! The paper's study as a library (`pgnn reproduce` is a thin layer over it): the
//! identification experiment, the least-squares baselines (mass-acceleration, friction
//! compensator), the network configurations trained with restarts, every model evaluated
//! in closed loop on the three references, Tables II and III, the claims, the report,
//! the figures and `results.json`.
//!
//! The study does not know how a loop is simulated: an [`Evaluator`](pgnn_plant_loop::Evaluator) runs the
//! identification experiment and the tracking runs, either through a plant FMU and the
//! controller FMU co-simulated by the pgnn master ([`CoSimulation`](pgnn_plant_loop::CoSimulation), connected as
//! [`LoopTopology`](pgnn_plant_loop::LoopTopology) says) or in process ([`InProcess`](pgnn_plant_loop::InProcess)). [`StudyConfig`] names the plant,
//! the experiment and the training settings; [`run()`] does the rest and reports progress
//! through a [`Progress`].
//!
//! ```no_run
//! use pgnn_study::{Silent, Simulation, StudyConfig, run};
//! # fn main() -> Result<(), pgnn_study::StudyError> {
//! let fmus = std::path::Path::new("target/fmu");
//! let config = StudyConfig {
//!     restarts: StudyConfig::QUICK_RESTARTS,
//!     quick: true,
//!     ..StudyConfig::paper("out/reproduce".as_ref(), Simulation::clm_fmus(fmus))
//! };
//! let outcome = run(&config, &Silent)?;
//! println!("{}", outcome.table_iii());
//! # Ok(())
//! # }
//! ```

pub mod claims;
pub mod config;
pub mod drift;
pub mod error;
pub mod evaluation;
pub mod extrapolation;
pub mod figures;
pub mod models;
pub mod progress;
pub mod report;
pub mod results;
pub mod run;
pub mod seeds;
pub mod tables;
pub mod training;

pub use config::{Simulation, StudyConfig};
pub use error::StudyError;
pub use progress::{Progress, Silent, Stage};
pub use run::{StudyOutcome, run, run_with};
