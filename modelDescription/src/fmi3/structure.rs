//! `<ModelStructure>` (FMI 3.0 section 2.4.8): outputs, continuous-state derivatives,
//! clocked states, initial unknowns and event indicators, each referring to its variable
//! and dependencies by value reference (FMI 2.0 used 1-based indices).

use serde::{Deserialize, Serialize};

use crate::enums::DependencyKind;

/// `<ModelStructure>`; the lists in the schema's order, each element repeated directly
/// (no wrapping list element as in FMI 2.0).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct ModelStructure {
    #[serde(rename = "Output", default, skip_serializing_if = "Vec::is_empty")]
    pub outputs: Vec<Unknown>,
    #[serde(
        rename = "ContinuousStateDerivative",
        default,
        skip_serializing_if = "Vec::is_empty"
    )]
    pub continuous_state_derivatives: Vec<Unknown>,
    #[serde(
        rename = "ClockedState",
        default,
        skip_serializing_if = "Vec::is_empty"
    )]
    pub clocked_states: Vec<Unknown>,
    #[serde(
        rename = "InitialUnknown",
        default,
        skip_serializing_if = "Vec::is_empty"
    )]
    pub initial_unknowns: Vec<Unknown>,
    #[serde(
        rename = "EventIndicator",
        default,
        skip_serializing_if = "Vec::is_empty"
    )]
    pub event_indicators: Vec<Unknown>,
}

impl ModelStructure {
    /// Each list with its element name, in the schema's order.
    pub fn lists(&self) -> [(&'static str, &[Unknown]); 5] {
        [
            ("Output", &self.outputs),
            (
                "ContinuousStateDerivative",
                &self.continuous_state_derivatives,
            ),
            ("ClockedState", &self.clocked_states),
            ("InitialUnknown", &self.initial_unknowns),
            ("EventIndicator", &self.event_indicators),
        ]
    }
}

/// `<Output valueReference=".." dependencies=".." dependenciesKind=".."/>` and its
/// siblings. `dependencies` absent means "depends on all knowns"; present but empty, "on
/// none".
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Unknown {
    #[serde(rename = "@valueReference")]
    pub value_reference: u32,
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
    pub fn new(value_reference: u32, dependencies: Vec<u32>) -> Self {
        Unknown {
            value_reference,
            dependencies: Some(dependencies),
            dependencies_kind: None,
        }
    }

    /// An unknown that depends on all knowns (no `dependencies` attribute).
    pub fn on_all(value_reference: u32) -> Self {
        Unknown {
            value_reference,
            dependencies: None,
            dependencies_kind: None,
        }
    }
}
