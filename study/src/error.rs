//! The study's error: a failure of the loop layer (a file, an FMU, a run) or a fit the
//! identification data are too poor for.

use std::path::PathBuf;

use pgnn_plant_loop::LoopError;

/// Why the study (or one of its steps) failed.
#[derive(Debug, thiserror::Error)]
pub enum StudyError {
    /// A loop run, a data file, a controller export or a file the study writes.
    #[error(transparent)]
    Loop(#[from] LoopError),
    /// The identification data are too poor for a least-squares fit.
    #[error(transparent)]
    Fit(#[from] pgnn_physics::identification::FitError),
}

impl StudyError {
    /// A file error of `path`, for `map_err`.
    pub fn file(path: impl Into<PathBuf>) -> impl FnOnce(std::io::Error) -> StudyError {
        let file = LoopError::file(path);
        move |source| StudyError::Loop(file(source))
    }
}

impl From<pgnn_physics::ParameterError> for StudyError {
    fn from(e: pgnn_physics::ParameterError) -> Self {
        StudyError::Loop(e.into())
    }
}
