//! `<UnitDefinitions>`: the units that `unit`/`displayUnit` attributes may name.

use serde::{Deserialize, Serialize};

use crate::xml_f64;

/// `<UnitDefinitions>`; written only when it has units (the schema wants at least one).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct UnitDefinitions {
    #[serde(rename = "Unit", default)]
    pub units: Vec<Unit>,
}

impl UnitDefinitions {
    pub fn is_empty(&self) -> bool {
        self.units.is_empty()
    }

    /// The unit of that name, if declared.
    pub fn get(&self, name: &str) -> Option<&Unit> {
        self.units.iter().find(|u| u.name == name)
    }
}

/// `<Unit>`: a name, its SI base-unit exponents and the display units derived from it.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Unit {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "BaseUnit", skip_serializing_if = "Option::is_none")]
    pub base_unit: Option<BaseUnit>,
    #[serde(rename = "DisplayUnit", default, skip_serializing_if = "Vec::is_empty")]
    pub display_units: Vec<DisplayUnit>,
}

impl Unit {
    /// A unit with the given base-unit exponents and no display units.
    pub fn new(name: impl Into<String>, base_unit: BaseUnit) -> Self {
        Unit {
            name: name.into(),
            base_unit: Some(base_unit),
            display_units: Vec::new(),
        }
    }
}

/// `<BaseUnit>`: value_in_base = factor * value + offset, base = kg^kg * m^m * s^s * ...
/// Absent exponents are 0, absent factor 1, absent offset 0.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct BaseUnit {
    #[serde(rename = "@kg", skip_serializing_if = "Option::is_none")]
    pub kg: Option<i32>,
    #[serde(rename = "@m", skip_serializing_if = "Option::is_none")]
    pub m: Option<i32>,
    #[serde(rename = "@s", skip_serializing_if = "Option::is_none")]
    pub s: Option<i32>,
    #[serde(rename = "@A", skip_serializing_if = "Option::is_none")]
    pub a: Option<i32>,
    #[serde(rename = "@K", skip_serializing_if = "Option::is_none")]
    pub k: Option<i32>,
    #[serde(rename = "@mol", skip_serializing_if = "Option::is_none")]
    pub mol: Option<i32>,
    #[serde(rename = "@cd", skip_serializing_if = "Option::is_none")]
    pub cd: Option<i32>,
    #[serde(rename = "@rad", skip_serializing_if = "Option::is_none")]
    pub rad: Option<i32>,
    #[serde(
        rename = "@factor",
        skip_serializing_if = "Option::is_none",
        serialize_with = "xml_f64::opt"
    )]
    pub factor: Option<f64>,
    #[serde(
        rename = "@offset",
        skip_serializing_if = "Option::is_none",
        serialize_with = "xml_f64::opt"
    )]
    pub offset: Option<f64>,
}

/// `<DisplayUnit>`: value_display = factor * value_unit + offset.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct DisplayUnit {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(
        rename = "@factor",
        skip_serializing_if = "Option::is_none",
        serialize_with = "xml_f64::opt"
    )]
    pub factor: Option<f64>,
    #[serde(
        rename = "@offset",
        skip_serializing_if = "Option::is_none",
        serialize_with = "xml_f64::opt"
    )]
    pub offset: Option<f64>,
}
