//! The loop layer's one error type: each variant says what failed and where (file, FMU,
//! setting), so the CLI prints it as it is.

use std::path::PathBuf;

/// Why a loop run, a plant's inspection, a data file or a controller export failed.
#[derive(Debug, thiserror::Error)]
pub enum LoopError {
    /// A file or folder could not be written or read.
    #[error("{path}: {source}")]
    File {
        /// The file or folder.
        path: PathBuf,
        /// What the system said.
        #[source]
        source: std::io::Error,
    },
    /// A CSV file could not be written or read.
    #[error("{path}: {source}")]
    Csv {
        /// The file.
        path: PathBuf,
        /// What the CSV library said.
        #[source]
        source: csv::Error,
    },
    /// A file from someone else could not be read (not a regular file, unreadable).
    #[error(transparent)]
    Read(untrusted_input::Error),
    /// A CSV file was read but its content is unusable (a missing column, a value that is
    /// not a finite number, too few samples).
    #[error("{path}: {problem}")]
    Data {
        /// The file.
        path: PathBuf,
        /// What is wrong, with the row or column.
        problem: String,
    },
    /// The co-simulation (FMU import, system, run) failed; the error names the FMU, the
    /// variable and the time.
    #[error(transparent)]
    CoSimulation(#[from] pgnn_cosim::Error),
    /// A controller FMU could not be packaged.
    #[error(transparent)]
    Package(#[from] fmu_package::Error),
    /// A physical parameter or the in-process experiment was refused.
    #[error(transparent)]
    Parameter(#[from] pgnn_physics::ParameterError),
    /// A setting the simulation cannot take (e.g. a seed too large for the FMU's Integer).
    #[error("{0}")]
    Setting(String),
    /// The plant FMU does not fit the loop (no Real force input or position output, an
    /// unknown or ambiguous name, inputs the loop does not drive).
    #[error(transparent)]
    Plant(#[from] crate::plant_fmu::PlantError),
    /// The closed loop diverged: the tracking error left the bound.
    #[error(
        "the closed loop of {plant} and {controller} diverges: at t = {time} s the tracking error |e| = {error:.3} m \
         exceeds the bound {bound} m ({DIVERGENCE_STROKES} times the reference's stroke), so the run was stopped; {}",
        if *.feedback_only {
            "the feedback does not suit this plant: set it for the plant's moving mass (--mass M) or set its gain \
             (--fb-gain G, with --fb-bandwidth B)"
        } else {
            "either the feedback does not suit this plant (export the controller with --mass M, or --fb-gain G and \
             --fb-bandwidth B) or its feedforward diverges on this reference"
        }
    )]
    Diverged {
        /// The plant FMU's file name.
        plant: String,
        /// The controller FMU's file name.
        controller: String,
        /// When the bound was crossed \[s\].
        time: f64,
        /// `|e|` there \[m\] (NaN if it was not a number).
        error: f64,
        /// The bound \[m\].
        bound: f64,
        /// Whether the controller ran without feedforward (then the feedback diverges).
        feedback_only: bool,
    },
    /// A model made for another sample time than the controller's.
    #[error(
        "{what} was made for ts = {model_ts} s, but the controller {controller} samples at ts = {controller_ts} s; \
         identify and train at the controller's sample time"
    )]
    SampleTime {
        /// The model (file or FMU resource).
        what: String,
        /// The model's sample time \[s\].
        model_ts: f64,
        /// The controller FMU.
        controller: String,
        /// The controller's sample time \[s\].
        controller_ts: f64,
    },
}

/// The divergence bound in strokes of the reference: a loop whose error exceeds ten times
/// the distance it is asked to move is not tracking.
pub const DIVERGENCE_STROKES: f64 = 10.0;

impl LoopError {
    /// A file error of `path`, for `map_err`.
    pub fn file(path: impl Into<PathBuf>) -> impl FnOnce(std::io::Error) -> LoopError {
        let path = path.into();
        move |source| LoopError::File { path, source }
    }
}
