//! `<fmiModelDescription>` and its small children: `<CoSimulation>`, `<LogCategories>`,
//! `<DefaultExperiment>`.

use serde::{Deserialize, Serialize};

use crate::enums::VariableNamingConvention;
use crate::structure::ModelStructure;
use crate::type_defs::TypeDefinitions;
use crate::units::UnitDefinitions;
use crate::variables::{ModelVariables, ScalarVariable};
use crate::xml_f64;

/// The root element. Unknown attributes and elements (ModelExchange, VendorAnnotations,
/// tool-specific ones) are ignored when parsing, so third-party files load.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(rename = "fmiModelDescription")]
pub struct ModelDescription {
    /// Always "2.0" for this crate; checked by `validate`.
    #[serde(rename = "@fmiVersion")]
    pub fmi_version: String,
    #[serde(rename = "@modelName")]
    pub model_name: String,
    #[serde(rename = "@guid")]
    pub guid: String,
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
    /// xs:dateTime, kept as text; generated descriptions take it from the sources' date,
    /// not the clock, and leave it out of the GUID's hash.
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
    #[serde(
        rename = "@numberOfEventIndicators",
        skip_serializing_if = "Option::is_none"
    )]
    pub number_of_event_indicators: Option<u32>,

    #[serde(rename = "CoSimulation", skip_serializing_if = "Option::is_none")]
    pub co_simulation: Option<CoSimulation>,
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
    /// The variables in document order (index i+1 in the ModelStructure).
    pub fn variables(&self) -> &[ScalarVariable] {
        &self.model_variables.variables
    }

    /// The variable with that name.
    pub fn variable(&self, name: &str) -> Option<&ScalarVariable> {
        self.variables().iter().find(|v| v.name == name)
    }

    /// The variable at a 1-based ModelStructure index.
    pub fn variable_at(&self, index: u32) -> Option<&ScalarVariable> {
        let i = usize::try_from(index).ok()?.checked_sub(1)?;
        self.variables().get(i)
    }
}

/// `<CoSimulation>` with every capability flag of FMI 2.0. Absent flags are false (and
/// `maxOutputDerivativeOrder` 0), the standard's defaults; all are written explicitly.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct CoSimulation {
    #[serde(rename = "@modelIdentifier")]
    pub model_identifier: String,
    #[serde(rename = "@needsExecutionTool", default)]
    pub needs_execution_tool: bool,
    #[serde(rename = "@canHandleVariableCommunicationStepSize", default)]
    pub can_handle_variable_communication_step_size: bool,
    #[serde(rename = "@canInterpolateInputs", default)]
    pub can_interpolate_inputs: bool,
    #[serde(rename = "@maxOutputDerivativeOrder", default)]
    pub max_output_derivative_order: u32,
    /// Spelled as the standard spells it (sic).
    #[serde(rename = "@canRunAsynchronuously", default)]
    pub can_run_asynchronuously: bool,
    #[serde(rename = "@canBeInstantiatedOnlyOncePerProcess", default)]
    pub can_be_instantiated_only_once_per_process: bool,
    #[serde(rename = "@canNotUseMemoryManagementFunctions", default)]
    pub can_not_use_memory_management_functions: bool,
    #[serde(rename = "@canGetAndSetFMUstate", default)]
    pub can_get_and_set_fmu_state: bool,
    #[serde(rename = "@canSerializeFMUstate", default)]
    pub can_serialize_fmu_state: bool,
    #[serde(rename = "@providesDirectionalDerivative", default)]
    pub provides_directional_derivative: bool,
}

/// `<LogCategories>`; written only when it has categories.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct LogCategories {
    #[serde(rename = "Category", default)]
    pub categories: Vec<Category>,
}

impl LogCategories {
    pub fn is_empty(&self) -> bool {
        self.categories.is_empty()
    }
}

/// `<Category name=".." description=".."/>`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Category {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "@description", skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
}

/// `<DefaultExperiment>`; every attribute is optional.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct DefaultExperiment {
    #[serde(
        rename = "@startTime",
        skip_serializing_if = "Option::is_none",
        serialize_with = "xml_f64::opt"
    )]
    pub start_time: Option<f64>,
    #[serde(
        rename = "@stopTime",
        skip_serializing_if = "Option::is_none",
        serialize_with = "xml_f64::opt"
    )]
    pub stop_time: Option<f64>,
    #[serde(
        rename = "@tolerance",
        skip_serializing_if = "Option::is_none",
        serialize_with = "xml_f64::opt"
    )]
    pub tolerance: Option<f64>,
    #[serde(
        rename = "@stepSize",
        skip_serializing_if = "Option::is_none",
        serialize_with = "xml_f64::opt"
    )]
    pub step_size: Option<f64>,
}
