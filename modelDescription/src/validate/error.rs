//! The violations [`crate::ModelDescription::validate`] reports.

use crate::enums::{BaseType, Causality, Initial, Variability};

/// One violated rule. Variable-related variants carry the variable's name; ModelStructure
/// variants also carry the list (`Outputs`, `Derivatives`, `InitialUnknowns`).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ValidationError {
    #[error("fmiVersion is \"{0}\", expected \"2.0\"")]
    WrongFmiVersion(String),
    #[error("variable \"{name}\": the name is used by another variable too")]
    DuplicateName { name: String },
    #[error(
        "variable \"{name}\": {base_type} value reference {value_reference} is already used by \"{other}\""
    )]
    DuplicateValueReference {
        name: String,
        other: String,
        base_type: BaseType,
        value_reference: u32,
    },
    #[error(
        "variable \"{name}\": causality {causality} with variability {variability} is not allowed"
    )]
    IllegalCausalityVariability {
        name: String,
        causality: Causality,
        variability: Variability,
    },
    #[error(
        "variable \"{name}\": variability continuous is only allowed for Real, not {base_type}"
    )]
    ContinuousNonReal { name: String, base_type: BaseType },
    #[error(
        "variable \"{name}\": initial {initial} is not allowed for causality {causality} with variability {variability}"
    )]
    IllegalInitial {
        name: String,
        initial: Initial,
        causality: Causality,
        variability: Variability,
    },
    #[error("variable \"{name}\": a start value is required ({reason})")]
    MissingStart { name: String, reason: &'static str },
    #[error("variable \"{name}\": a start value is not allowed ({reason})")]
    ForbiddenStart { name: String, reason: &'static str },
    #[error("variable \"{name}\": unit \"{unit}\" is not declared in UnitDefinitions")]
    UndeclaredUnit { name: String, unit: String },
    #[error(
        "variable \"{name}\": displayUnit \"{display_unit}\" is not a DisplayUnit of unit \"{unit}\""
    )]
    UndeclaredDisplayUnit {
        name: String,
        unit: String,
        display_unit: String,
    },
    #[error(
        "variable \"{name}\": declaredType \"{declared_type}\" is not declared in TypeDefinitions"
    )]
    UndeclaredType { name: String, declared_type: String },
    #[error("variable \"{name}\": derivative={index} does not refer to a Real variable")]
    InvalidDerivative { name: String, index: u32 },
    #[error("variable \"{name}\": only one variable may have causality independent")]
    MultipleIndependent { name: String },
    #[error("ModelStructure {list}: index {index} is not a variable index")]
    InvalidIndex { list: &'static str, index: u32 },
    #[error("ModelStructure {list}: variable \"{name}\" (index {index}) is missing")]
    MissingUnknown {
        list: &'static str,
        name: String,
        index: u32,
    },
    #[error("ModelStructure {list}: variable \"{name}\" (index {index}) must not be listed")]
    UnexpectedUnknown {
        list: &'static str,
        name: String,
        index: u32,
    },
    #[error(
        "ModelStructure {list}: variable \"{name}\" (index {index}) is out of order or repeated"
    )]
    UnknownOutOfOrder {
        list: &'static str,
        name: String,
        index: u32,
    },
    #[error(
        "ModelStructure {list}: variable \"{name}\" depends on index {dependency}, which is not a variable index"
    )]
    InvalidDependency {
        list: &'static str,
        name: String,
        dependency: u32,
    },
    #[error(
        "ModelStructure {list}: variable \"{name}\" has {kinds} dependenciesKind entries for {dependencies} dependencies"
    )]
    DependenciesKindMismatch {
        list: &'static str,
        name: String,
        dependencies: usize,
        kinds: usize,
    },
}
