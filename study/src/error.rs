//! The study's one error type: each variant says what failed and where (file, FMU,
//! setting), so the CLI prints it as it is.

use std::path::PathBuf;

/// Why the study (or one of its steps) failed.
#[derive(Debug, thiserror::Error)]
pub enum StudyError {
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
}

impl StudyError {
    /// A file error of `path`, for `map_err`.
    pub fn file(path: impl Into<PathBuf>) -> impl FnOnce(std::io::Error) -> StudyError {
        let path = path.into();
        move |source| StudyError::File { path, source }
    }
}
