//! `<TypeDefinitions>`: named types that variables refer to with `declaredType`, one element
//! per base type (`<Float64Type>`, `<Int32Type>`, `<EnumerationType>` with its `<Item>`s,
//! ...; FMI 3.0 section 2.4.6). On the wire as the variables are: one struct of texts for
//! every element, parsed into the typed [`TypeKind`].

use serde::{Deserialize, Serialize};

use super::enums::{BaseType, IntervalVariability};
use super::values::{XmlValue, parse_opt, write_opt};
use super::variables::ClockAttributes;

/// `<TypeDefinitions>`; written only when it has types.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct TypeDefinitions {
    #[serde(rename = "$value", default)]
    pub types: Vec<TypeDefinition>,
}

impl TypeDefinitions {
    pub fn is_empty(&self) -> bool {
        self.types.is_empty()
    }

    pub fn get(&self, name: &str) -> Option<&TypeDefinition> {
        self.types.iter().find(|t| t.name == name)
    }
}

/// One type definition.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "WireType", into = "WireType")]
pub struct TypeDefinition {
    pub name: String,
    pub description: Option<String>,
    pub kind: TypeKind,
}

/// The element of a type definition with its attributes.
#[derive(Debug, Clone, PartialEq)]
pub enum TypeKind {
    Float32(FloatType<f32>),
    Float64(FloatType<f64>),
    Int8(IntegerType<i8>),
    UInt8(IntegerType<u8>),
    Int16(IntegerType<i16>),
    UInt16(IntegerType<u16>),
    Int32(IntegerType<i32>),
    UInt32(IntegerType<u32>),
    Int64(IntegerType<i64>),
    UInt64(IntegerType<u64>),
    Boolean,
    String,
    Binary {
        mime_type: Option<String>,
        max_size: Option<u64>,
    },
    Enumeration {
        quantity: Option<String>,
        min: Option<i64>,
        max: Option<i64>,
        items: Vec<EnumerationItem>,
    },
    Clock(ClockAttributes),
}

impl TypeKind {
    /// The variable element this type can be the `declaredType` of.
    pub fn base_type(&self) -> BaseType {
        use BaseType as B;
        use TypeKind as K;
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
            K::Boolean => B::Boolean,
            K::String => B::String,
            K::Binary { .. } => B::Binary,
            K::Enumeration { .. } => B::Enumeration,
            K::Clock(_) => B::Clock,
        }
    }

    /// The items of an EnumerationType, `None` for other types.
    pub fn items(&self) -> Option<&[EnumerationItem]> {
        match self {
            TypeKind::Enumeration { items, .. } => Some(items),
            _ => None,
        }
    }

    /// The unit of a float type, if it names one.
    pub fn unit(&self) -> Option<&str> {
        match self {
            TypeKind::Float32(t) => t.unit.as_deref(),
            TypeKind::Float64(t) => t.unit.as_deref(),
            _ => None,
        }
    }
}

/// `<Float32Type>`, `<Float64Type>`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct FloatType<T> {
    pub quantity: Option<String>,
    pub unit: Option<String>,
    pub display_unit: Option<String>,
    pub relative_quantity: Option<bool>,
    pub unbounded: Option<bool>,
    pub min: Option<T>,
    pub max: Option<T>,
    pub nominal: Option<T>,
}

/// The integer type elements.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct IntegerType<T> {
    pub quantity: Option<String>,
    pub min: Option<T>,
    pub max: Option<T>,
}

/// `<Item>` of an EnumerationType; values are `xs:long` in FMI 3.0.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct EnumerationItem {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "@value")]
    pub value: i64,
    #[serde(rename = "@description", skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
}

/// The wire form of every type element. Public only because serde's `try_from` needs it.
#[doc(hidden)]
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct RawType {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "@description", skip_serializing_if = "Option::is_none")]
    description: Option<String>,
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
    #[serde(rename = "Item", default, skip_serializing_if = "Vec::is_empty")]
    items: Vec<EnumerationItem>,
}

/// A type element by its name (the variants are named as the schema's elements).
#[doc(hidden)]
#[allow(clippy::enum_variant_names)]
#[derive(Debug, Clone, Serialize, Deserialize)]
pub enum WireType {
    Float32Type(RawType),
    Float64Type(RawType),
    Int8Type(RawType),
    UInt8Type(RawType),
    Int16Type(RawType),
    UInt16Type(RawType),
    Int32Type(RawType),
    UInt32Type(RawType),
    Int64Type(RawType),
    UInt64Type(RawType),
    BooleanType(RawType),
    StringType(RawType),
    BinaryType(RawType),
    EnumerationType(RawType),
    ClockType(RawType),
}

fn float<T: XmlValue>(r: &RawType) -> Result<FloatType<T>, String> {
    Ok(FloatType {
        quantity: r.quantity.clone(),
        unit: r.unit.clone(),
        display_unit: r.display_unit.clone(),
        relative_quantity: r.relative_quantity,
        unbounded: r.unbounded,
        min: parse_opt(r.min.as_deref())?,
        max: parse_opt(r.max.as_deref())?,
        nominal: parse_opt(r.nominal.as_deref())?,
    })
}

fn integer<T: XmlValue>(r: &RawType) -> Result<IntegerType<T>, String> {
    Ok(IntegerType {
        quantity: r.quantity.clone(),
        min: parse_opt(r.min.as_deref())?,
        max: parse_opt(r.max.as_deref())?,
    })
}

impl TryFrom<WireType> for TypeDefinition {
    type Error = String;

    fn try_from(wire: WireType) -> Result<Self, String> {
        use TypeKind as K;
        use WireType as W;
        let (kind, r) = match wire {
            W::Float32Type(r) => (float(&r).map(K::Float32), r),
            W::Float64Type(r) => (float(&r).map(K::Float64), r),
            W::Int8Type(r) => (integer(&r).map(K::Int8), r),
            W::UInt8Type(r) => (integer(&r).map(K::UInt8), r),
            W::Int16Type(r) => (integer(&r).map(K::Int16), r),
            W::UInt16Type(r) => (integer(&r).map(K::UInt16), r),
            W::Int32Type(r) => (integer(&r).map(K::Int32), r),
            W::UInt32Type(r) => (integer(&r).map(K::UInt32), r),
            W::Int64Type(r) => (integer(&r).map(K::Int64), r),
            W::UInt64Type(r) => (integer(&r).map(K::UInt64), r),
            W::BooleanType(r) => (Ok(K::Boolean), r),
            W::StringType(r) => (Ok(K::String), r),
            W::BinaryType(r) => (
                Ok(K::Binary {
                    mime_type: r.mime_type.clone(),
                    max_size: r.max_size,
                }),
                r,
            ),
            W::EnumerationType(r) => (
                integer::<i64>(&r).map(|i| K::Enumeration {
                    quantity: i.quantity,
                    min: i.min,
                    max: i.max,
                    items: r.items.clone(),
                }),
                r,
            ),
            W::ClockType(r) => (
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
        let kind = kind.map_err(|e| format!("type \"{}\": {e}", r.name))?;
        Ok(TypeDefinition {
            name: r.name,
            description: r.description,
            kind,
        })
    }
}

fn write_float<T: XmlValue>(r: &mut RawType, t: FloatType<T>) {
    r.quantity = t.quantity;
    r.unit = t.unit;
    r.display_unit = t.display_unit;
    r.relative_quantity = t.relative_quantity;
    r.unbounded = t.unbounded;
    r.min = write_opt(&t.min);
    r.max = write_opt(&t.max);
    r.nominal = write_opt(&t.nominal);
}

fn write_integer<T: XmlValue>(r: &mut RawType, t: IntegerType<T>) {
    r.quantity = t.quantity;
    r.min = write_opt(&t.min);
    r.max = write_opt(&t.max);
}

impl From<TypeDefinition> for WireType {
    fn from(t: TypeDefinition) -> Self {
        use TypeKind as K;
        use WireType as W;
        let mut r = RawType {
            name: t.name,
            description: t.description,
            ..Default::default()
        };
        let wrap: fn(RawType) -> WireType = match t.kind {
            K::Float32(a) => {
                write_float(&mut r, a);
                W::Float32Type
            }
            K::Float64(a) => {
                write_float(&mut r, a);
                W::Float64Type
            }
            K::Int8(a) => {
                write_integer(&mut r, a);
                W::Int8Type
            }
            K::UInt8(a) => {
                write_integer(&mut r, a);
                W::UInt8Type
            }
            K::Int16(a) => {
                write_integer(&mut r, a);
                W::Int16Type
            }
            K::UInt16(a) => {
                write_integer(&mut r, a);
                W::UInt16Type
            }
            K::Int32(a) => {
                write_integer(&mut r, a);
                W::Int32Type
            }
            K::UInt32(a) => {
                write_integer(&mut r, a);
                W::UInt32Type
            }
            K::Int64(a) => {
                write_integer(&mut r, a);
                W::Int64Type
            }
            K::UInt64(a) => {
                write_integer(&mut r, a);
                W::UInt64Type
            }
            K::Boolean => W::BooleanType,
            K::String => W::StringType,
            K::Binary {
                mime_type,
                max_size,
            } => {
                r.mime_type = mime_type;
                r.max_size = max_size;
                W::BinaryType
            }
            K::Enumeration {
                quantity,
                min,
                max,
                items,
            } => {
                write_integer(&mut r, IntegerType { quantity, min, max });
                r.items = items;
                W::EnumerationType
            }
            K::Clock(c) => {
                r.can_be_deactivated = c.can_be_deactivated;
                r.priority = c.priority;
                r.interval_variability = c.interval_variability;
                r.interval_decimal = write_opt(&c.interval_decimal);
                r.shift_decimal = write_opt(&c.shift_decimal);
                r.supports_fraction = c.supports_fraction;
                r.resolution = c.resolution;
                r.interval_counter = c.interval_counter;
                r.shift_counter = c.shift_counter;
                W::ClockType
            }
        };
        wrap(r)
    }
}
