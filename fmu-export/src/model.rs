//! The [`Model`] trait: the few hooks a model implements. Everything FMI (call sequence,
//! argument checks, logging filters, FMU states, panics) is the generic layer's job.

use std::path::{Path, PathBuf};

use serde::{Serialize, de::DeserializeOwned};

use crate::declare::Variables;
use crate::logger::Logger;
use crate::variables::UnitDef;

/// Static facts about a model, from which its modelDescription is generated.
#[derive(Debug, Clone, Copy)]
pub struct ModelInfo {
    pub model_name: &'static str,
    /// The `modelIdentifier`: the cdylib must be named after it inside the FMU.
    pub model_identifier: &'static str,
    pub description: &'static str,
    pub author: &'static str,
    pub version: &'static str,
    /// `copyright` and `license` attributes; empty leaves one out.
    pub copyright: &'static str,
    pub license: &'static str,
    pub units: &'static [UnitDef],
    /// Categories in addition to the standard ones of [`crate::logger::STANDARD_CATEGORIES`]:
    /// `(name, description)`.
    pub log_categories: &'static [(&'static str, &'static str)],
    pub default_experiment: DefaultExperimentDef,
}

/// `<DefaultExperiment>` attributes; `None` leaves one out.
#[derive(Debug, Clone, Copy, Default)]
pub struct DefaultExperimentDef {
    pub start_time: Option<f64>,
    pub stop_time: Option<f64>,
    pub tolerance: Option<f64>,
    pub step_size: Option<f64>,
}

/// What `fmi2Instantiate` tells the model.
#[derive(Debug, Clone)]
pub struct InstantiateContext {
    pub instance_name: String,
    /// The FMU's `resources` folder, from the `fmuResourceLocation` URI; `None` when the
    /// importer gave none or it is not a `file:` URI.
    pub resources: Option<PathBuf>,
}

/// Why a step failed.
#[derive(Debug, Clone, PartialEq)]
pub enum StepError {
    /// The step cannot be done (e.g. a solver limit); `fmi2Discard`, the instance enters
    /// StepFailed and its time stays at the start of the step.
    Discard(String),
    /// The model is broken; `fmi2Error`, the instance enters Error.
    Error(String),
}

/// A model exported as an FMI 2.0 co-simulation FMU by [`crate::export_fmi2!`].
///
/// Its variables ([`Variables`], written by [`crate::variables!`]) give the table and
/// the get/set dispatch: the layer calls a variable's setter only with values that passed
/// the table's rules (causality, variability, state, finite, in range, an Enumeration's
/// item), so setters only store values. A setter may still reject a value with `Err`
/// (e.g. a malformed file name); it must then leave `self` unchanged.
///
/// `Clone` gives `fmi2GetFMUstate`/`fmi2SetFMUstate`; `Serialize + DeserializeOwned` gives
/// the serialized FMU states (JSON; a NaN stored in a model field cannot be restored and
/// makes `fmi2DeSerializeFMUstate` fail with a logged error).
pub trait Model: Variables + Clone + Serialize + DeserializeOwned + 'static {
    const INFO: ModelInfo;

    /// Creates the model. The layer then applies every parameter's and input's declared
    /// `start` through the setters, so start values are written only in the declarations,
    /// and then the start values the FMU ships in its resources
    /// ([`crate::START_VALUES_FILE`]), which replace the compiled-in ones.
    fn instantiate(ctx: &InstantiateContext) -> Result<Self, String>;

    /// Whether `given`, a GUID other than the one generated from the table (`builtin`), is
    /// still this model's, for an FMU repackaged with other resources: e.g. a GUID derived
    /// from `builtin` and the files in `resources`. Asked at `fmi2Instantiate` before
    /// anything is created; `false` (the default) refuses every other GUID.
    fn accepts_guid(_given: &str, _builtin: &str, _resources: Option<&Path>) -> bool {
        false
    }

    /// `fmi2ExitInitializationMode`: build the model from its parameters (load files,
    /// precompute). `Err` puts the instance into the Error state.
    fn exit_initialization(&mut self, log: &Logger) -> Result<(), String>;

    /// Advances from `t` to `t + h` (`h > 0`, `t` checked against the instance time).
    fn do_step(&mut self, t: f64, h: f64, log: &Logger) -> Result<(), StepError>;

    /// `fmi2SetFMUstate` and `fmi2DeSerializeFMUstate`: checks a restored model as
    /// [`Model::exit_initialization`] checks parameters, since a serialized state is bytes
    /// from anywhere (a state with `ts = 0` would loop forever in the next step, one with a
    /// negative mass or sizes the model does not have would compute nonsense or panic).
    /// `Err` refuses the state with `fmi2Error` and the reason logged, and the instance
    /// stays as it was. Built parts are best checked by building them again from the
    /// restored parameters and comparing ([`crate::restore::same_configuration`]). The
    /// default accepts every state.
    fn check_restored(&self) -> Result<(), String> {
        Ok(())
    }

    /// `fmi2Reset`: back to the freshly instantiated state; the layer re-applies the start
    /// values afterwards. The default re-instantiates.
    fn reset(&mut self, ctx: &InstantiateContext) -> Result<(), String> {
        *self = Self::instantiate(ctx)?;
        Ok(())
    }
}
