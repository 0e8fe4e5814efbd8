//! The paper's study as a library (`pgnn reproduce` is a thin layer over it): the
//! identification experiment, the least-squares baselines (mass-acceleration, friction
//! compensator), the network configurations trained with restarts, every model evaluated
//! in closed loop on the three references, Tables II and III, the claims, the report,
//! the figures and `results.json`.
//!
//! The study does not know how a loop is simulated: an [`Evaluator`] runs the
//! identification experiment and the tracking runs, either through a plant FMU and the
//! controller FMU co-simulated by the pgnn master ([`CoSimulation`], connected as
//! [`LoopTopology`] says) or in process ([`InProcess`]). [`StudyConfig`] names the plant,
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
pub mod controller_fmu;
pub mod cosim_evaluator;
pub mod divergence;
pub mod drift;
pub mod error;
pub mod evaluation;
pub mod evaluator;
pub mod extrapolation;
pub mod figures;
pub mod io_csv;
pub mod models;
pub mod motion;
pub mod plant_fmu;
pub mod plant_loop;
pub mod plot;
pub mod progress;
pub mod report;
pub mod results;
pub mod run;
pub mod seeds;
pub mod ssp;
pub mod tables;
pub mod topology;
pub mod training;

pub use config::{Simulation, StudyConfig};
pub use cosim_evaluator::CoSimulation;
pub use error::{DIVERGENCE_STROKES, StudyError};
pub use evaluator::{Evaluator, InProcess};
pub use motion::Motion;
pub use plant_fmu::{PlantError, PlantPorts, inspect_plant};
pub use plant_loop::{PlantLoop, RunSpec};
pub use progress::{Progress, Silent, Stage};
pub use run::{StudyOutcome, run, run_with};
pub use topology::LoopTopology;
