//! FMI 3.0 `modelDescription.xml` (co-simulation, and enough of model exchange and scheduled
//! execution for an importer to refuse them by name) as Rust types, beside the FMI 2.0 ones
//! of the crate root.
//!
//! As for FMI 2.0, the same serde types write and parse ([`ModelDescription::to_xml`],
//! [`ModelDescription::from_xml`]), and [`ModelDescription::validate`] checks the rules of
//! the standard's section 2.4 that the XML schema does not. [`ModelDescription::from_fmi2`]
//! turns an FMI 2.0 description into its FMI 3.0 twin, so both versions can be generated
//! from one declaration of the variables. Units, log categories and the default experiment
//! are spelled alike in both versions and reuse the FMI 2.0 types.

mod description;
mod enums;
mod from_fmi2;
mod structure;
mod type_defs;
mod validate;
mod values;
mod variables;

pub use crate::description::{Category, DefaultExperiment, LogCategories};
pub use crate::enums::{DependencyKind, Initial, Variability, VariableNamingConvention};
pub use crate::units::{BaseUnit, DisplayUnit, Unit, UnitDefinitions};
pub use description::{CoSimulation, ModelDescription, ModelExchange, ScheduledExecution};
pub use enums::{
    BaseType, Causality, IntervalVariability, combination_is_legal, default_initial,
    initial_allowed_for,
};
pub use from_fmi2::{ConversionError, INDEPENDENT_NAME};
pub use structure::{ModelStructure, Unknown};
pub use type_defs::{
    EnumerationItem, FloatType, IntegerType, TypeDefinition, TypeDefinitions, TypeKind,
};
pub use validate::ValidationError;
pub use values::XmlValue;
pub use variables::{
    Alias, BinaryAttributes, ClockAttributes, Dimension, FloatAttributes, IntegerAttributes,
    ModelVariables, RawVariable, Variable, VariableKind,
};
