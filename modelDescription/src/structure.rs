//! `<ModelStructure>`: outputs, state derivatives and initial unknowns with their
//! dependencies, all as 1-based indices into ModelVariables.

use serde::{Deserialize, Serialize};

use crate::enums::DependencyKind;

/// `<ModelStructure>`; each list is written only when non-empty, as the schema asks.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct ModelStructure {
    #[serde(
        rename = "Outputs",
        default,
        skip_serializing_if = "UnknownList::is_empty"
    )]
    pub outputs: UnknownList,
    #[serde(
        rename = "Derivatives",
        default,
        skip_serializing_if = "UnknownList::is_empty"
    )]
    pub derivatives: UnknownList,
    #[serde(
        rename = "InitialUnknowns",
        default,
        skip_serializing_if = "UnknownList::is_empty"
    )]
    pub initial_unknowns: UnknownList,
}

/// A list of `<Unknown>` elements.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct UnknownList {
    #[serde(rename = "Unknown", default)]
    pub unknowns: Vec<Unknown>,
}

impl UnknownList {
    pub fn is_empty(&self) -> bool {
        self.unknowns.is_empty()
    }

    /// The 1-based variable indices, in list order.
    pub fn indices(&self) -> Vec<u32> {
        self.unknowns.iter().map(|u| u.index).collect()
    }
}

/// `<Unknown index=".." dependencies=".." dependenciesKind="..">`.
///
/// `dependencies` absent means "depends on all knowns"; present but empty means "depends on
/// none". The space-separated lists are `xs:list`s, which quick-xml maps to `Vec` directly.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Unknown {
    #[serde(rename = "@index")]
    pub index: u32,
    #[serde(
        rename = "@dependencies",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub dependencies: Option<Vec<u32>>,
    #[serde(
        rename = "@dependenciesKind",
        default,
        skip_serializing_if = "Option::is_none"
    )]
    pub dependencies_kind: Option<Vec<DependencyKind>>,
}

impl Unknown {
    /// An unknown that depends on exactly `dependencies` (an empty list: on nothing).
    pub fn new(index: u32, dependencies: Vec<u32>) -> Self {
        Unknown {
            index,
            dependencies: Some(dependencies),
            dependencies_kind: None,
        }
    }
}
