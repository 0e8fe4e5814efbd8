//! The errors of the Rust crates as the Python exceptions of `pgnn_fmu._errors`: one class
//! per kind of error the user can act on, carrying the message the CLI prints.

use pgnn_cosim::Error as CoSimError;
use pgnn_plant_loop::LoopError;
use pyo3::exceptions::{PyKeyboardInterrupt, PyRuntimeError};
use pyo3::prelude::*;

/// What the user can do about an error, as the Python class that carries it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// A data file, model file, SSP or CSV that cannot be used (`InputFileError`).
    Input,
    /// An FMU that cannot be opened, loaded or run, or a failing FMI call (`FmuError`).
    Fmu,
    /// The closed loop diverged (`DivergedError`).
    Diverged,
    /// An isolated FMU's host process crashed or was killed (`FmuCrashedError`).
    Crashed,
    /// A setting out of range or unknown (`SettingError`, also a `ValueError`).
    Setting,
    /// The run was interrupted (`KeyboardInterrupt`).
    Interrupted,
    /// Anything else (`PgnnError`).
    Other,
}

impl Kind {
    fn class(self) -> &'static str {
        match self {
            Kind::Input => "InputFileError",
            Kind::Fmu => "FmuError",
            Kind::Diverged => "DivergedError",
            Kind::Crashed => "FmuCrashedError",
            Kind::Setting => "SettingError",
            Kind::Interrupted => "KeyboardInterrupt",
            Kind::Other => "PgnnError",
        }
    }
}

/// A failed call: its kind and the CLI's message.
#[derive(Debug, Clone)]
pub struct Failure {
    pub kind: Kind,
    pub message: String,
}

impl Failure {
    pub fn new(kind: Kind, message: impl Into<String>) -> Self {
        Failure {
            kind,
            message: message.into(),
        }
    }

    pub fn setting(message: impl Into<String>) -> Self {
        Self::new(Kind::Setting, message)
    }

    pub fn input(message: impl Into<String>) -> Self {
        Self::new(Kind::Input, message)
    }

    pub fn other(message: impl Into<String>) -> Self {
        Self::new(Kind::Other, message)
    }

    /// The Python exception.
    pub fn into_py(self, py: Python<'_>) -> PyErr {
        if self.kind == Kind::Interrupted {
            return PyKeyboardInterrupt::new_err(self.message);
        }
        let class = py
            .import("pgnn_fmu._errors")
            .and_then(|m| m.getattr(self.kind.class()));
        match class.and_then(|c| c.call1((self.message.clone(),))) {
            Ok(value) => PyErr::from_value(value),
            Err(_) => PyRuntimeError::new_err(self.message),
        }
    }
}

/// The kind of a co-simulation error, looking through its context.
pub fn cosim_kind(e: &CoSimError) -> Kind {
    if e.crashed() {
        return Kind::Crashed;
    }
    if e.interrupted().is_some() {
        return Kind::Interrupted;
    }
    use CoSimError as E;
    match e {
        E::Run { source, .. } | E::Partial { source, .. } => cosim_kind(source),
        E::File { .. }
        | E::Io(_)
        | E::Ssp { .. }
        | E::Xml { .. }
        | E::NotAnSsp { .. }
        | E::Connection { .. }
        | E::AlgebraicLoop { .. }
        | E::InputCsv { .. }
        | E::Sets { .. }
        | E::Csv(_) => Kind::Input,
        E::Untrusted(u) => untrusted_kind(u),
        E::ZipRaw(_)
        | E::MissingEntry { .. }
        | E::ModelDescriptionXml { .. }
        | E::InvalidModelDescription { .. }
        | E::NotCoSimulation { .. }
        | E::ModelIdentifier { .. }
        | E::WrongBinary { .. }
        | E::MissingBinary { .. }
        | E::LoadLibrary { .. }
        | E::MissingFunction { .. }
        | E::Instance(_)
        | E::Discarded { .. }
        | E::Usage { .. }
        | E::Host { .. } => Kind::Fmu,
        E::UnknownVariable { .. }
        | E::UnknownComponent(_)
        | E::BadVariableName(_)
        | E::InvalidValue { .. }
        | E::Experiment(_)
        | E::OutputIsInput { .. } => Kind::Setting,
        _ => Kind::Other,
    }
}

/// An archive or file refused by the input policy: a bad FMU if it is an `.fmu`, else a
/// bad input file.
fn untrusted_kind(e: &pgnn_cosim::untrusted_input::Error) -> Kind {
    use pgnn_cosim::untrusted_input::Error as U;
    let path = match e {
        U::File { path, .. }
        | U::Zip { path, .. }
        | U::Limit { path, .. }
        | U::NotRegular { path, .. }
        | U::NotUtf8 { path } => Some(path),
        U::Entry { archive, .. } => Some(archive),
        #[allow(unreachable_patterns)]
        _ => None,
    };
    let fmu = path
        .and_then(|p| p.extension())
        .is_some_and(|x| x.eq_ignore_ascii_case("fmu"));
    if fmu { Kind::Fmu } else { Kind::Input }
}

/// The kind of a loop-layer error.
pub fn loop_kind(e: &LoopError) -> Kind {
    match e {
        LoopError::File { .. } | LoopError::Csv { .. } => Kind::Input,
        LoopError::Read(u) => untrusted_kind(u),
        LoopError::Data { .. } => Kind::Input,
        LoopError::CoSimulation(c) => cosim_kind(c),
        LoopError::Package(_) | LoopError::Plant(_) => Kind::Fmu,
        LoopError::Diverged { .. } => Kind::Diverged,
        LoopError::Parameter(_) | LoopError::SampleTime { .. } => Kind::Setting,
        LoopError::Setting(_) => Kind::Setting,
        #[allow(unreachable_patterns)]
        _ => Kind::Other,
    }
}

impl From<LoopError> for Failure {
    fn from(e: LoopError) -> Self {
        Failure::new(loop_kind(&e), e.to_string())
    }
}

impl From<CoSimError> for Failure {
    fn from(e: CoSimError) -> Self {
        Failure::new(cosim_kind(&e), e.to_string())
    }
}

impl From<pgnn_study::StudyError> for Failure {
    fn from(e: pgnn_study::StudyError) -> Self {
        match e {
            pgnn_study::StudyError::Loop(l) => l.into(),
            pgnn_study::StudyError::Fit(f) => Failure::input(f.to_string()),
        }
    }
}

impl From<pgnn_physics::ParameterError> for Failure {
    fn from(e: pgnn_physics::ParameterError) -> Self {
        Failure::setting(e.to_string())
    }
}

impl From<pgnn_models::ModelFileError> for Failure {
    fn from(e: pgnn_models::ModelFileError) -> Self {
        Failure::input(e.to_string())
    }
}
