//! `<fmiModelDescription fmiVersion="3.0">` and its interface elements (FMI 3.0 sections
//! 2.4.1 and 2.4.2), with the XML reading and writing.

use serde::{Deserialize, Serialize};

use super::structure::ModelStructure;
use super::type_defs::TypeDefinitions;
use super::variables::{ModelVariables, Variable};
use crate::description::{DefaultExperiment, LogCategories};
use crate::enums::VariableNamingConvention;
use crate::units::UnitDefinitions;
use crate::xml::Error;

/// The root element. Unknown attributes and elements (Annotations, tool-specific ones) are
/// ignored when parsing, so third-party files load.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(rename = "fmiModelDescription")]
pub struct ModelDescription {
    /// "3.0" for this module; checked by `validate`.
    #[serde(rename = "@fmiVersion")]
    pub fmi_version: String,
    #[serde(rename = "@modelName")]
    pub model_name: String,
    /// FMI 2.0's `guid`: the string `fmi3Instantiate*` must be given, so the binary can
    /// refuse a description from another build.
    #[serde(rename = "@instantiationToken")]
    pub instantiation_token: String,
    #[serde(rename = "@description", skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
    #[serde(rename = "@author", skip_serializing_if = "Option::is_none")]
    pub author: Option<String>,
    #[serde(rename = "@version", skip_serializing_if = "Option::is_none")]
    pub version: Option<String>,
    #[serde(rename = "@copyright", skip_serializing_if = "Option::is_none")]
    pub copyright: Option<String>,
    #[serde(rename = "@license", skip_serializing_if = "Option::is_none")]
    pub license: Option<String>,
    #[serde(rename = "@generationTool", skip_serializing_if = "Option::is_none")]
    pub generation_tool: Option<String>,
    /// xs:dateTime, kept as text.
    #[serde(
        rename = "@generationDateAndTime",
        skip_serializing_if = "Option::is_none"
    )]
    pub generation_date_and_time: Option<String>,
    #[serde(
        rename = "@variableNamingConvention",
        skip_serializing_if = "Option::is_none"
    )]
    pub variable_naming_convention: Option<VariableNamingConvention>,

    #[serde(rename = "ModelExchange", skip_serializing_if = "Option::is_none")]
    pub model_exchange: Option<ModelExchange>,
    #[serde(rename = "CoSimulation", skip_serializing_if = "Option::is_none")]
    pub co_simulation: Option<CoSimulation>,
    #[serde(rename = "ScheduledExecution", skip_serializing_if = "Option::is_none")]
    pub scheduled_execution: Option<ScheduledExecution>,
    #[serde(
        rename = "UnitDefinitions",
        default,
        skip_serializing_if = "UnitDefinitions::is_empty"
    )]
    pub unit_definitions: UnitDefinitions,
    #[serde(
        rename = "TypeDefinitions",
        default,
        skip_serializing_if = "TypeDefinitions::is_empty"
    )]
    pub type_definitions: TypeDefinitions,
    #[serde(
        rename = "LogCategories",
        default,
        skip_serializing_if = "LogCategories::is_empty"
    )]
    pub log_categories: LogCategories,
    #[serde(rename = "DefaultExperiment", skip_serializing_if = "Option::is_none")]
    pub default_experiment: Option<DefaultExperiment>,
    #[serde(rename = "ModelVariables", default)]
    pub model_variables: ModelVariables,
    #[serde(rename = "ModelStructure", default)]
    pub model_structure: ModelStructure,
}

impl ModelDescription {
    /// The variables in document order.
    pub fn variables(&self) -> &[Variable] {
        &self.model_variables.variables
    }

    /// The variable with that name.
    pub fn variable(&self, name: &str) -> Option<&Variable> {
        self.variables().iter().find(|v| v.name == name)
    }

    /// The variable with that value reference (unique in FMI 3.0, whatever the type).
    pub fn variable_by_vr(&self, value_reference: u32) -> Option<&Variable> {
        self.variables()
            .iter()
            .find(|v| v.value_reference == value_reference)
    }

    /// The description as a pretty-printed (2-space) UTF-8 document with XML declaration.
    pub fn to_xml(&self) -> Result<String, Error> {
        crate::xml::write(self)
    }

    /// Parses a description; unknown attributes and elements are ignored. The version is
    /// not checked here (see [`crate::fmi_version`] to dispatch, and `validate`).
    pub fn from_xml(xml: &str) -> Result<Self, Error> {
        Ok(quick_xml::de::from_str(xml)?)
    }
}

/// `<CoSimulation>` (FMI 3.0 section 4.2.1) with every attribute of the schema. Absent
/// flags are false, the standard's defaults; the flags are always written.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct CoSimulation {
    #[serde(rename = "@modelIdentifier")]
    pub model_identifier: String,
    #[serde(rename = "@needsExecutionTool", default)]
    pub needs_execution_tool: bool,
    #[serde(rename = "@canBeInstantiatedOnlyOncePerProcess", default)]
    pub can_be_instantiated_only_once_per_process: bool,
    /// Spelled `FMUState` in FMI 3.0 (FMI 2.0: `FMUstate`).
    #[serde(rename = "@canGetAndSetFMUState", default)]
    pub can_get_and_set_fmu_state: bool,
    #[serde(rename = "@canSerializeFMUState", default)]
    pub can_serialize_fmu_state: bool,
    #[serde(rename = "@providesDirectionalDerivatives", default)]
    pub provides_directional_derivatives: bool,
    #[serde(rename = "@providesAdjointDerivatives", default)]
    pub provides_adjoint_derivatives: bool,
    #[serde(rename = "@providesPerElementDependencies", default)]
    pub provides_per_element_dependencies: bool,
    #[serde(rename = "@canHandleVariableCommunicationStepSize", default)]
    pub can_handle_variable_communication_step_size: bool,
    #[serde(
        rename = "@fixedInternalStepSize",
        skip_serializing_if = "Option::is_none",
        serialize_with = "crate::xml_f64::opt"
    )]
    pub fixed_internal_step_size: Option<f64>,
    #[serde(rename = "@maxOutputDerivativeOrder", default)]
    pub max_output_derivative_order: u32,
    #[serde(rename = "@recommendedIntermediateInputSmoothness", default)]
    pub recommended_intermediate_input_smoothness: i32,
    #[serde(rename = "@providesIntermediateUpdate", default)]
    pub provides_intermediate_update: bool,
    #[serde(rename = "@mightReturnEarlyFromDoStep", default)]
    pub might_return_early_from_do_step: bool,
    #[serde(rename = "@canReturnEarlyAfterIntermediateUpdate", default)]
    pub can_return_early_after_intermediate_update: bool,
    #[serde(rename = "@hasEventMode", default)]
    pub has_event_mode: bool,
    #[serde(rename = "@providesEvaluateDiscreteStates", default)]
    pub provides_evaluate_discrete_states: bool,
}

/// `<ModelExchange>`: kept so an importer can tell that an FMU offers it (and refuse it);
/// its capability flags other than the identifier are not modelled.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct ModelExchange {
    #[serde(rename = "@modelIdentifier")]
    pub model_identifier: String,
}

/// `<ScheduledExecution>`: as [`ModelExchange`].
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct ScheduledExecution {
    #[serde(rename = "@modelIdentifier")]
    pub model_identifier: String,
}
