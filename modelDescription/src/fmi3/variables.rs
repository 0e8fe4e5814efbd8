//! `<ModelVariables>`: one element per variable, named by its type (`<Float64>`, `<Int32>`,
//! ... , `<Clock>`; FMI 3.0 section 2.4.7), in any order.
//!
//! The public [`Variable`] holds the attributes every type has and a [`VariableKind`] with
//! the typed ones. On the wire it goes through [`RawVariable`], one struct with every
//! attribute as text, whatever the element: quick-xml reads and writes the element by its
//! name (an enum variant per type), and the typed values are parsed and checked against
//! their type's range (an Int8 `start="300"` is a parse error) in one place.

use serde::{Deserialize, Serialize};

use super::enums::{BaseType, Causality, IntervalVariability};
use super::values::{XmlValue, parse_list, parse_opt, write_list, write_opt};
use crate::enums::{Initial, Variability};

/// `<ModelVariables>`, in document order.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct ModelVariables {
    #[serde(rename = "$value", default)]
    pub variables: Vec<Variable>,
}

/// One variable of any type.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "WireVariable", into = "WireVariable")]
pub struct Variable {
    pub name: String,
    /// Unique across all variables of all types (FMI 3.0 section 2.4.7).
    pub value_reference: u32,
    pub description: Option<String>,
    /// Absent in the XML means [`Causality::Local`]; it is always written.
    pub causality: Causality,
    /// `None`: the standard's default (`continuous` for Float32/Float64, `discrete` for the
    /// others); see [`Variable::variability`].
    pub variability: Option<Variability>,
    /// `None`: the default of [`super::default_initial`]; see [`Variable::initial`].
    pub initial: Option<Initial>,
    pub can_handle_multiple_set_per_time_instant: Option<bool>,
    pub intermediate_update: Option<bool>,
    /// The value reference of the variable holding this one's previous value (clocked).
    pub previous: Option<u32>,
    /// The value references of the clocks this variable is clocked by.
    pub clocks: Vec<u32>,
    pub declared_type: Option<String>,
    /// `<Dimension>`s: none for a scalar, one per array dimension.
    pub dimensions: Vec<Dimension>,
    pub aliases: Vec<Alias>,
    pub kind: VariableKind,
}

impl Variable {
    /// A scalar variable with only the required attributes and `kind`.
    pub fn new(name: impl Into<String>, value_reference: u32, kind: VariableKind) -> Self {
        Variable {
            name: name.into(),
            value_reference,
            description: None,
            causality: Causality::Local,
            variability: None,
            initial: None,
            can_handle_multiple_set_per_time_instant: None,
            intermediate_update: None,
            previous: None,
            clocks: Vec::new(),
            declared_type: None,
            dimensions: Vec::new(),
            aliases: Vec::new(),
            kind,
        }
    }

    /// The variability in force: the attribute, else `continuous` for the float types and
    /// `discrete` for all others (FMI 3.0 section 2.4.7.4).
    pub fn variability(&self) -> Variability {
        self.variability.unwrap_or(if self.base_type().is_float() {
            Variability::Continuous
        } else {
            Variability::Discrete
        })
    }

    /// The `initial` in force: the attribute, else the default for causality/variability;
    /// `None` for clocks, which have no `initial`.
    pub fn initial(&self) -> Option<Initial> {
        if self.base_type() == BaseType::Clock {
            return None;
        }
        self.initial
            .or_else(|| super::default_initial(self.causality, self.variability()))
    }

    pub fn base_type(&self) -> BaseType {
        self.kind.base_type()
    }

    /// The number of start values (0: none given; more than 1: an array's).
    pub fn start_count(&self) -> usize {
        use VariableKind as K;
        match &self.kind {
            K::Float32(a) => a.start.len(),
            K::Float64(a) => a.start.len(),
            K::Int8(a) => a.start.len(),
            K::UInt8(a) => a.start.len(),
            K::Int16(a) => a.start.len(),
            K::UInt16(a) => a.start.len(),
            K::Int32(a) => a.start.len(),
            K::UInt32(a) => a.start.len(),
            K::Int64(a) => a.start.len(),
            K::UInt64(a) => a.start.len(),
            K::Enumeration(a) => a.start.len(),
            K::Boolean { start } => start.len(),
            K::String { start } => start.len(),
            K::Binary(b) => b.start.len(),
            K::Clock(_) => 0,
        }
    }

    /// Whether a start value is given.
    pub fn has_start(&self) -> bool {
        self.start_count() > 0
    }
}

/// The type element of a variable with its type's attributes.
#[derive(Debug, Clone, PartialEq)]
pub enum VariableKind {
    Float32(FloatAttributes<f32>),
    Float64(FloatAttributes<f64>),
    Int8(IntegerAttributes<i8>),
    UInt8(IntegerAttributes<u8>),
    Int16(IntegerAttributes<i16>),
    UInt16(IntegerAttributes<u16>),
    Int32(IntegerAttributes<i32>),
    UInt32(IntegerAttributes<u32>),
    Int64(IntegerAttributes<i64>),
    UInt64(IntegerAttributes<u64>),
    Boolean {
        start: Vec<bool>,
    },
    /// `<Start value=".."/>` children, one per element.
    String {
        start: Vec<String>,
    },
    Binary(BinaryAttributes),
    /// `declaredType` (on [`Variable`]) is required; values are the items' `value`s.
    Enumeration(IntegerAttributes<i64>),
    Clock(ClockAttributes),
}

impl VariableKind {
    pub fn base_type(&self) -> BaseType {
        use BaseType as B;
        use VariableKind as K;
        match self {
            K::Float32(_) => B::Float32,
            K::Float64(_) => B::Float64,
            K::Int8(_) => B::Int8,
            K::UInt8(_) => B::UInt8,
            K::Int16(_) => B::Int16,
            K::UInt16(_) => B::UInt16,
            K::Int32(_) => B::Int32,
            K::UInt32(_) => B::UInt32,
            K::Int64(_) => B::Int64,
            K::UInt64(_) => B::UInt64,
            K::Boolean { .. } => B::Boolean,
            K::String { .. } => B::String,
            K::Binary(_) => B::Binary,
            K::Enumeration(_) => B::Enumeration,
            K::Clock(_) => B::Clock,
        }
    }
}

/// The attributes of `<Float32>` and `<Float64>`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct FloatAttributes<T> {
    pub quantity: Option<String>,
    pub unit: Option<String>,
    pub display_unit: Option<String>,
    pub relative_quantity: Option<bool>,
    pub unbounded: Option<bool>,
    pub min: Option<T>,
    pub max: Option<T>,
    pub nominal: Option<T>,
    /// One value for a scalar; the elements in row-major order for an array.
    pub start: Vec<T>,
    /// The value reference of the variable this one is the time derivative of.
    pub derivative: Option<u32>,
    pub reinit: Option<bool>,
}

/// The attributes of the integer elements and `<Enumeration>`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct IntegerAttributes<T> {
    pub quantity: Option<String>,
    pub min: Option<T>,
    pub max: Option<T>,
    pub start: Vec<T>,
}

/// The attributes of `<Binary>`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct BinaryAttributes {
    /// Absent means `application/octet-stream`.
    pub mime_type: Option<String>,
    pub max_size: Option<u64>,
    pub start: Vec<Vec<u8>>,
}

/// The attributes of `<Clock>` (and of a `<ClockType>`).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ClockAttributes {
    pub can_be_deactivated: Option<bool>,
    pub priority: Option<u32>,
    /// Required by the schema; `None` only in a description being built.
    pub interval_variability: Option<IntervalVariability>,
    pub interval_decimal: Option<f32>,
    pub shift_decimal: Option<f32>,
    pub supports_fraction: Option<bool>,
    pub resolution: Option<u64>,
    pub interval_counter: Option<u64>,
    pub shift_counter: Option<u64>,
}

/// `<Dimension>`: a fixed size (`start`) or the value reference of a structural parameter
/// that holds the size (FMI 3.0 section 2.4.7.7); exactly one of the two.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Dimension {
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
    pub start: Option<u64>,
    #[serde(rename = "@valueReference", skip_serializing_if = "Option::is_none")]
    pub value_reference: Option<u32>,
}

impl Dimension {
    pub fn fixed(size: u64) -> Self {
        Dimension {
            start: Some(size),
            value_reference: None,
        }
    }

    pub fn structural(value_reference: u32) -> Self {
        Dimension {
            start: None,
            value_reference: Some(value_reference),
        }
    }
}

/// `<Alias>`: another name for the same variable (FMI 3.0 replaces FMI 2.0's shared value
/// references with these).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Alias {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "@description", skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
    /// Float aliases only.
    #[serde(rename = "@displayUnit", skip_serializing_if = "Option::is_none")]
    pub display_unit: Option<String>,
}

/// `<Start value=".."/>` of String and Binary variables.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
struct StartElement {
    #[serde(rename = "@value")]
    value: String,
}

/// The wire form of every variable element: every attribute as text (parsed into the
/// typed [`VariableKind`] by the conversion), then the children in the schema's order.
/// Public only because serde's `try_from` needs it.
#[doc(hidden)]
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct RawVariable {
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
    #[serde(
        rename = "@canHandleMultipleSetPerTimeInstant",
        skip_serializing_if = "Option::is_none"
    )]
    can_handle_multiple_set_per_time_instant: Option<bool>,
    #[serde(rename = "@clocks", skip_serializing_if = "Option::is_none")]
    clocks: Option<String>,
    #[serde(
        rename = "@intermediateUpdate",
        skip_serializing_if = "Option::is_none"
    )]
    intermediate_update: Option<bool>,
    #[serde(rename = "@previous", skip_serializing_if = "Option::is_none")]
    previous: Option<u32>,
    #[serde(rename = "@declaredType", skip_serializing_if = "Option::is_none")]
    declared_type: Option<String>,
    #[serde(rename = "@initial", skip_serializing_if = "Option::is_none")]
    initial: Option<Initial>,
    #[serde(rename = "@quantity", skip_serializing_if = "Option::is_none")]
    quantity: Option<String>,
    #[serde(rename = "@unit", skip_serializing_if = "Option::is_none")]
    unit: Option<String>,
    #[serde(rename = "@displayUnit", skip_serializing_if = "Option::is_none")]
    display_unit: Option<String>,
    #[serde(rename = "@relativeQuantity", skip_serializing_if = "Option::is_none")]
    relative_quantity: Option<bool>,
    #[serde(rename = "@unbounded", skip_serializing_if = "Option::is_none")]
    unbounded: Option<bool>,
    #[serde(rename = "@min", skip_serializing_if = "Option::is_none")]
    min: Option<String>,
    #[serde(rename = "@max", skip_serializing_if = "Option::is_none")]
    max: Option<String>,
    #[serde(rename = "@nominal", skip_serializing_if = "Option::is_none")]
    nominal: Option<String>,
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
    start: Option<String>,
    #[serde(rename = "@derivative", skip_serializing_if = "Option::is_none")]
    derivative: Option<u32>,
    #[serde(rename = "@reinit", skip_serializing_if = "Option::is_none")]
    reinit: Option<bool>,
    #[serde(rename = "@mimeType", skip_serializing_if = "Option::is_none")]
    mime_type: Option<String>,
    #[serde(rename = "@maxSize", skip_serializing_if = "Option::is_none")]
    max_size: Option<u64>,
    #[serde(rename = "@canBeDeactivated", skip_serializing_if = "Option::is_none")]
    can_be_deactivated: Option<bool>,
    #[serde(rename = "@priority", skip_serializing_if = "Option::is_none")]
    priority: Option<u32>,
    #[serde(
        rename = "@intervalVariability",
        skip_serializing_if = "Option::is_none"
    )]
    interval_variability: Option<IntervalVariability>,
    #[serde(rename = "@intervalDecimal", skip_serializing_if = "Option::is_none")]
    interval_decimal: Option<String>,
    #[serde(rename = "@shiftDecimal", skip_serializing_if = "Option::is_none")]
    shift_decimal: Option<String>,
    #[serde(rename = "@supportsFraction", skip_serializing_if = "Option::is_none")]
    supports_fraction: Option<bool>,
    #[serde(rename = "@resolution", skip_serializing_if = "Option::is_none")]
    resolution: Option<u64>,
    #[serde(rename = "@intervalCounter", skip_serializing_if = "Option::is_none")]
    interval_counter: Option<u64>,
    #[serde(rename = "@shiftCounter", skip_serializing_if = "Option::is_none")]
    shift_counter: Option<u64>,
    #[serde(rename = "Dimension", default, skip_serializing_if = "Vec::is_empty")]
    dimensions: Vec<Dimension>,
    #[serde(rename = "Start", default, skip_serializing_if = "Vec::is_empty")]
    start_elements: Vec<StartElement>,
    #[serde(rename = "Alias", default, skip_serializing_if = "Vec::is_empty")]
    aliases: Vec<Alias>,
}

/// A variable element by its name; every element carries the same [`RawVariable`].
#[doc(hidden)]
#[derive(Debug, Clone, Serialize, Deserialize)]
pub enum WireVariable {
    Float32(RawVariable),
    Float64(RawVariable),
    Int8(RawVariable),
    UInt8(RawVariable),
    Int16(RawVariable),
    UInt16(RawVariable),
    Int32(RawVariable),
    UInt32(RawVariable),
    Int64(RawVariable),
    UInt64(RawVariable),
    Boolean(RawVariable),
    String(RawVariable),
    Binary(RawVariable),
    Enumeration(RawVariable),
    Clock(RawVariable),
}

fn float<T: XmlValue>(raw: &RawVariable) -> Result<FloatAttributes<T>, String> {
    Ok(FloatAttributes {
        quantity: raw.quantity.clone(),
        unit: raw.unit.clone(),
        display_unit: raw.display_unit.clone(),
        relative_quantity: raw.relative_quantity,
        unbounded: raw.unbounded,
        min: parse_opt(raw.min.as_deref())?,
        max: parse_opt(raw.max.as_deref())?,
        nominal: parse_opt(raw.nominal.as_deref())?,
        start: parse_list(raw.start.as_deref())?,
        derivative: raw.derivative,
        reinit: raw.reinit,
    })
}

fn integer<T: XmlValue>(raw: &RawVariable) -> Result<IntegerAttributes<T>, String> {
    Ok(IntegerAttributes {
        quantity: raw.quantity.clone(),
        min: parse_opt(raw.min.as_deref())?,
        max: parse_opt(raw.max.as_deref())?,
        start: parse_list(raw.start.as_deref())?,
    })
}

fn start_elements<T: XmlValue>(raw: &RawVariable) -> Result<Vec<T>, String> {
    raw.start_elements
        .iter()
        .map(|s| T::from_xml(&s.value))
        .collect()
}

impl TryFrom<WireVariable> for Variable {
    type Error = String;

    fn try_from(wire: WireVariable) -> Result<Self, String> {
        use VariableKind as K;
        use WireVariable as W;
        let (kind, raw) = match wire {
            W::Float32(r) => (float(&r).map(K::Float32), r),
            W::Float64(r) => (float(&r).map(K::Float64), r),
            W::Int8(r) => (integer(&r).map(K::Int8), r),
            W::UInt8(r) => (integer(&r).map(K::UInt8), r),
            W::Int16(r) => (integer(&r).map(K::Int16), r),
            W::UInt16(r) => (integer(&r).map(K::UInt16), r),
            W::Int32(r) => (integer(&r).map(K::Int32), r),
            W::UInt32(r) => (integer(&r).map(K::UInt32), r),
            W::Int64(r) => (integer(&r).map(K::Int64), r),
            W::UInt64(r) => (integer(&r).map(K::UInt64), r),
            W::Enumeration(r) => (integer(&r).map(K::Enumeration), r),
            W::Boolean(r) => (
                parse_list(r.start.as_deref()).map(|start| K::Boolean { start }),
                r,
            ),
            W::String(r) => {
                let start = r.start_elements.iter().map(|s| s.value.clone()).collect();
                (Ok(K::String { start }), r)
            }
            W::Binary(r) => (
                start_elements(&r).map(|start| {
                    K::Binary(BinaryAttributes {
                        mime_type: r.mime_type.clone(),
                        max_size: r.max_size,
                        start,
                    })
                }),
                r,
            ),
            W::Clock(r) => (
                (|| {
                    Ok(K::Clock(ClockAttributes {
                        can_be_deactivated: r.can_be_deactivated,
                        priority: r.priority,
                        interval_variability: r.interval_variability,
                        interval_decimal: parse_opt(r.interval_decimal.as_deref())?,
                        shift_decimal: parse_opt(r.shift_decimal.as_deref())?,
                        supports_fraction: r.supports_fraction,
                        resolution: r.resolution,
                        interval_counter: r.interval_counter,
                        shift_counter: r.shift_counter,
                    }))
                })(),
                r,
            ),
        };
        let kind = kind.map_err(|e| format!("variable \"{}\": {e}", raw.name))?;
        let clocks = parse_list(raw.clocks.as_deref())
            .map_err(|e| format!("variable \"{}\": clocks: {e}", raw.name))?;
        Ok(Variable {
            name: raw.name,
            value_reference: raw.value_reference,
            description: raw.description,
            causality: raw.causality,
            variability: raw.variability,
            initial: raw.initial,
            can_handle_multiple_set_per_time_instant: raw.can_handle_multiple_set_per_time_instant,
            intermediate_update: raw.intermediate_update,
            previous: raw.previous,
            clocks,
            declared_type: raw.declared_type,
            dimensions: raw.dimensions,
            aliases: raw.aliases,
            kind,
        })
    }
}

fn write_float<T: XmlValue>(raw: &mut RawVariable, a: FloatAttributes<T>) {
    raw.quantity = a.quantity;
    raw.unit = a.unit;
    raw.display_unit = a.display_unit;
    raw.relative_quantity = a.relative_quantity;
    raw.unbounded = a.unbounded;
    raw.min = write_opt(&a.min);
    raw.max = write_opt(&a.max);
    raw.nominal = write_opt(&a.nominal);
    raw.start = write_list(&a.start);
    raw.derivative = a.derivative;
    raw.reinit = a.reinit;
}

fn write_integer<T: XmlValue>(raw: &mut RawVariable, a: IntegerAttributes<T>) {
    raw.quantity = a.quantity;
    raw.min = write_opt(&a.min);
    raw.max = write_opt(&a.max);
    raw.start = write_list(&a.start);
}

impl From<Variable> for WireVariable {
    fn from(v: Variable) -> Self {
        use VariableKind as K;
        use WireVariable as W;
        let mut raw = RawVariable {
            name: v.name,
            value_reference: v.value_reference,
            description: v.description,
            causality: v.causality,
            variability: v.variability,
            can_handle_multiple_set_per_time_instant: v.can_handle_multiple_set_per_time_instant,
            clocks: write_list(&v.clocks),
            intermediate_update: v.intermediate_update,
            previous: v.previous,
            declared_type: v.declared_type,
            initial: v.initial,
            dimensions: v.dimensions,
            aliases: v.aliases,
            ..Default::default()
        };
        let wrap: fn(RawVariable) -> WireVariable = match v.kind {
            K::Float32(a) => {
                write_float(&mut raw, a);
                W::Float32
            }
            K::Float64(a) => {
                write_float(&mut raw, a);
                W::Float64
            }
            K::Int8(a) => {
                write_integer(&mut raw, a);
                W::Int8
            }
            K::UInt8(a) => {
                write_integer(&mut raw, a);
                W::UInt8
            }
            K::Int16(a) => {
                write_integer(&mut raw, a);
                W::Int16
            }
            K::UInt16(a) => {
                write_integer(&mut raw, a);
                W::UInt16
            }
            K::Int32(a) => {
                write_integer(&mut raw, a);
                W::Int32
            }
            K::UInt32(a) => {
                write_integer(&mut raw, a);
                W::UInt32
            }
            K::Int64(a) => {
                write_integer(&mut raw, a);
                W::Int64
            }
            K::UInt64(a) => {
                write_integer(&mut raw, a);
                W::UInt64
            }
            K::Enumeration(a) => {
                write_integer(&mut raw, a);
                W::Enumeration
            }
            K::Boolean { start } => {
                raw.start = write_list(&start);
                W::Boolean
            }
            K::String { start } => {
                raw.start_elements = start
                    .into_iter()
                    .map(|value| StartElement { value })
                    .collect();
                W::String
            }
            K::Binary(b) => {
                raw.mime_type = b.mime_type;
                raw.max_size = b.max_size;
                raw.start_elements = b
                    .start
                    .iter()
                    .map(|bytes| StartElement {
                        value: bytes.to_xml(),
                    })
                    .collect();
                W::Binary
            }
            K::Clock(c) => {
                raw.can_be_deactivated = c.can_be_deactivated;
                raw.priority = c.priority;
                raw.interval_variability = c.interval_variability;
                raw.interval_decimal = write_opt(&c.interval_decimal);
                raw.shift_decimal = write_opt(&c.shift_decimal);
                raw.supports_fraction = c.supports_fraction;
                raw.resolution = c.resolution;
                raw.interval_counter = c.interval_counter;
                raw.shift_counter = c.shift_counter;
                W::Clock
            }
        };
        wrap(raw)
    }
}
