//! `<ModelVariables>`: the ScalarVariables and their type elements.
//!
//! A ScalarVariable holds exactly one of `<Real>`, `<Integer>`, `<Boolean>`, `<String>`,
//! `<Enumeration>`. The public type says so with [`VariableType`]; on the wire it goes
//! through [`RawScalarVariable`], whose optional child fields let quick-xml read and write the
//! element by name and let unknown children (e.g. `<Annotations>`) be ignored.

use serde::{Deserialize, Serialize};

use crate::enums::{BaseType, Causality, Initial, Variability};
use crate::xml_f64;

/// `<ModelVariables>`; the 1-based position in `variables` is the index that the
/// ModelStructure refers to.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct ModelVariables {
    #[serde(rename = "ScalarVariable", default)]
    pub variables: Vec<ScalarVariable>,
}

/// One `<ScalarVariable>`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "RawScalarVariable", into = "RawScalarVariable")]
pub struct ScalarVariable {
    pub name: String,
    pub value_reference: u32,
    pub description: Option<String>,
    /// Absent in the XML means [`Causality::Local`]; it is always written.
    pub causality: Causality,
    /// `None` means the standard's default, [`Variability::Continuous`]; see
    /// [`ScalarVariable::variability`].
    pub variability: Option<Variability>,
    /// `None` means the default of [`Initial::default_for`]; see [`ScalarVariable::initial`].
    pub initial: Option<Initial>,
    pub can_handle_multiple_set_per_time_instant: Option<bool>,
    pub kind: VariableType,
}

impl ScalarVariable {
    /// The variability in force: the attribute, else the standard's default `continuous`.
    pub fn variability(&self) -> Variability {
        self.variability.unwrap_or_default()
    }

    /// The `initial` in force: the attribute, else the default for causality/variability.
    pub fn initial(&self) -> Option<Initial> {
        self.initial
            .or_else(|| Initial::default_for(self.causality, self.variability()))
    }

    /// The base type, which decides the `fmi2Get*`/`fmi2Set*` family.
    pub fn base_type(&self) -> BaseType {
        self.kind.base_type()
    }

    /// Whether a start value is given, whatever the type.
    pub fn has_start(&self) -> bool {
        match &self.kind {
            VariableType::Real(r) => r.start.is_some(),
            VariableType::Integer(i) => i.start.is_some(),
            VariableType::Boolean(b) => b.start.is_some(),
            VariableType::String(s) => s.start.is_some(),
            VariableType::Enumeration(e) => e.start.is_some(),
        }
    }
}

/// The type element of a ScalarVariable.
#[derive(Debug, Clone, PartialEq)]
pub enum VariableType {
    Real(RealVariable),
    Integer(IntegerVariable),
    Boolean(BooleanVariable),
    String(StringVariable),
    Enumeration(EnumerationVariable),
}

impl VariableType {
    pub fn base_type(&self) -> BaseType {
        match self {
            VariableType::Real(_) => BaseType::Real,
            VariableType::Integer(_) => BaseType::Integer,
            VariableType::Boolean(_) => BaseType::Boolean,
            VariableType::String(_) => BaseType::String,
            VariableType::Enumeration(_) => BaseType::Enumeration,
        }
    }

    /// The `declaredType` attribute, for any type.
    pub fn declared_type(&self) -> Option<&str> {
        match self {
            VariableType::Real(r) => r.declared_type.as_deref(),
            VariableType::Integer(i) => i.declared_type.as_deref(),
            VariableType::Boolean(b) => b.declared_type.as_deref(),
            VariableType::String(s) => s.declared_type.as_deref(),
            VariableType::Enumeration(e) => Some(&e.declared_type),
        }
    }
}

/// `<Real>` of a ScalarVariable.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct RealVariable {
    #[serde(rename = "@declaredType", skip_serializing_if = "Option::is_none")]
    pub declared_type: Option<String>,
    #[serde(rename = "@quantity", skip_serializing_if = "Option::is_none")]
    pub quantity: Option<String>,
    #[serde(rename = "@unit", skip_serializing_if = "Option::is_none")]
    pub unit: Option<String>,
    #[serde(rename = "@displayUnit", skip_serializing_if = "Option::is_none")]
    pub display_unit: Option<String>,
    #[serde(rename = "@relativeQuantity", skip_serializing_if = "Option::is_none")]
    pub relative_quantity: Option<bool>,
    #[serde(
        rename = "@min",
        skip_serializing_if = "Option::is_none",
        serialize_with = "xml_f64::opt"
    )]
    pub min: Option<f64>,
    #[serde(
        rename = "@max",
        skip_serializing_if = "Option::is_none",
        serialize_with = "xml_f64::opt"
    )]
    pub max: Option<f64>,
    #[serde(
        rename = "@nominal",
        skip_serializing_if = "Option::is_none",
        serialize_with = "xml_f64::opt"
    )]
    pub nominal: Option<f64>,
    #[serde(rename = "@unbounded", skip_serializing_if = "Option::is_none")]
    pub unbounded: Option<bool>,
    #[serde(
        rename = "@start",
        skip_serializing_if = "Option::is_none",
        serialize_with = "xml_f64::opt"
    )]
    pub start: Option<f64>,
    /// 1-based index of the variable this one is the time derivative of.
    #[serde(rename = "@derivative", skip_serializing_if = "Option::is_none")]
    pub derivative: Option<u32>,
    #[serde(rename = "@reinit", skip_serializing_if = "Option::is_none")]
    pub reinit: Option<bool>,
}

/// `<Integer>` of a ScalarVariable.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct IntegerVariable {
    #[serde(rename = "@declaredType", skip_serializing_if = "Option::is_none")]
    pub declared_type: Option<String>,
    #[serde(rename = "@quantity", skip_serializing_if = "Option::is_none")]
    pub quantity: Option<String>,
    #[serde(rename = "@min", skip_serializing_if = "Option::is_none")]
    pub min: Option<i32>,
    #[serde(rename = "@max", skip_serializing_if = "Option::is_none")]
    pub max: Option<i32>,
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
    pub start: Option<i32>,
}

/// `<Boolean>` of a ScalarVariable.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct BooleanVariable {
    #[serde(rename = "@declaredType", skip_serializing_if = "Option::is_none")]
    pub declared_type: Option<String>,
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
    pub start: Option<bool>,
}

/// `<String>` of a ScalarVariable.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct StringVariable {
    #[serde(rename = "@declaredType", skip_serializing_if = "Option::is_none")]
    pub declared_type: Option<String>,
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
    pub start: Option<String>,
}

/// `<Enumeration>` of a ScalarVariable; `declaredType` is required for it.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct EnumerationVariable {
    #[serde(rename = "@declaredType")]
    pub declared_type: String,
    #[serde(rename = "@quantity", skip_serializing_if = "Option::is_none")]
    pub quantity: Option<String>,
    #[serde(rename = "@min", skip_serializing_if = "Option::is_none")]
    pub min: Option<i32>,
    #[serde(rename = "@max", skip_serializing_if = "Option::is_none")]
    pub max: Option<i32>,
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
    pub start: Option<i32>,
}

/// The wire form of [`ScalarVariable`]; public only because serde's `try_from` needs it.
#[doc(hidden)]
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct RawScalarVariable {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "@valueReference")]
    value_reference: u32,
    #[serde(rename = "@description", skip_serializing_if = "Option::is_none")]
    description: Option<String>,
    #[serde(rename = "@causality", default)]
    causality: Causality,
    #[serde(rename = "@variability", skip_serializing_if = "Option::is_none")]
    variability: Option<Variability>,
    #[serde(rename = "@initial", skip_serializing_if = "Option::is_none")]
    initial: Option<Initial>,
    #[serde(
        rename = "@canHandleMultipleSetPerTimeInstant",
        skip_serializing_if = "Option::is_none"
    )]
    can_handle_multiple_set_per_time_instant: Option<bool>,
    #[serde(rename = "Real", skip_serializing_if = "Option::is_none")]
    real: Option<RealVariable>,
    #[serde(rename = "Integer", skip_serializing_if = "Option::is_none")]
    integer: Option<IntegerVariable>,
    #[serde(rename = "Boolean", skip_serializing_if = "Option::is_none")]
    boolean: Option<BooleanVariable>,
    #[serde(rename = "String", skip_serializing_if = "Option::is_none")]
    string: Option<StringVariable>,
    #[serde(rename = "Enumeration", skip_serializing_if = "Option::is_none")]
    enumeration: Option<EnumerationVariable>,
}

impl TryFrom<RawScalarVariable> for ScalarVariable {
    type Error = String;

    fn try_from(raw: RawScalarVariable) -> Result<Self, String> {
        let mut kinds = [
            raw.real.map(VariableType::Real),
            raw.integer.map(VariableType::Integer),
            raw.boolean.map(VariableType::Boolean),
            raw.string.map(VariableType::String),
            raw.enumeration.map(VariableType::Enumeration),
        ]
        .into_iter()
        .flatten();
        let kind = kinds.next().ok_or_else(|| {
            format!(
                "ScalarVariable \"{}\" has no type element (Real, Integer, ...)",
                raw.name
            )
        })?;
        if kinds.next().is_some() {
            return Err(format!(
                "ScalarVariable \"{}\" has more than one type element",
                raw.name
            ));
        }
        Ok(ScalarVariable {
            name: raw.name,
            value_reference: raw.value_reference,
            description: raw.description,
            causality: raw.causality,
            variability: raw.variability,
            initial: raw.initial,
            can_handle_multiple_set_per_time_instant: raw.can_handle_multiple_set_per_time_instant,
            kind,
        })
    }
}

impl From<ScalarVariable> for RawScalarVariable {
    fn from(v: ScalarVariable) -> Self {
        let mut raw = RawScalarVariable {
            name: v.name,
            value_reference: v.value_reference,
            description: v.description,
            causality: v.causality,
            variability: v.variability,
            initial: v.initial,
            can_handle_multiple_set_per_time_instant: v.can_handle_multiple_set_per_time_instant,
            real: None,
            integer: None,
            boolean: None,
            string: None,
            enumeration: None,
        };
        match v.kind {
            VariableType::Real(r) => raw.real = Some(r),
            VariableType::Integer(i) => raw.integer = Some(i),
            VariableType::Boolean(b) => raw.boolean = Some(b),
            VariableType::String(s) => raw.string = Some(s),
            VariableType::Enumeration(e) => raw.enumeration = Some(e),
        }
        raw
    }
}
