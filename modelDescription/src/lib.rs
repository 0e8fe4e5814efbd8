//! FMI 2.0 `modelDescription.xml` (co-simulation subset) as Rust types, and FMI 3.0 in
//! [`fmi3`]; [`fmi_version`] tells which of the two a document is written for.
//!
//! The same serde types write the project's generated descriptions and parse third-party
//! ones, so what we write is exactly what we can read back ([`ModelDescription::to_xml`],
//! [`ModelDescription::from_xml`]). [`ModelDescription::validate`] checks the standard's
//! consistency rules (section 2.2 of FMI 2.0) that the XML schema alone does not.

mod description;
pub mod enumeration;
mod enums;
pub mod fmi3;
mod structure;
mod type_defs;
mod units;
mod validate;
mod variables;
mod version;
mod xml;
mod xml_f64;

pub use description::{Category, CoSimulation, DefaultExperiment, LogCategories, ModelDescription};
pub use enums::{
    BaseType, Causality, DependencyKind, Initial, Variability, VariableNamingConvention,
    combination_is_legal,
};
pub use structure::{ModelStructure, Unknown, UnknownList};
pub use type_defs::{
    Empty, EnumerationItem, EnumerationType, IntegerType, RealType, SimpleType, TypeDefinitions,
};
pub use units::{BaseUnit, DisplayUnit, Unit, UnitDefinitions};
pub use validate::ValidationError;
pub use variables::{
    BooleanVariable, EnumerationVariable, IntegerVariable, ModelVariables, RawScalarVariable,
    RealVariable, ScalarVariable, StringVariable, VariableType,
};
pub use version::{FmiVersion, VersionError, fmi_version};
pub use xml::Error;
