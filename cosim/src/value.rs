//! Values exchanged with slaves, typed by the four FMI 2.0 get/set families.

use std::fmt;

use crate::error::{Error, Result};

/// The `fmi2Get*`/`fmi2Set*` family of a variable. Enumerations travel as `Integer`, as the
/// standard says.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum ValueType {
    Real,
    Integer,
    Boolean,
    String,
}

impl fmt::Display for ValueType {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Debug::fmt(self, f)
    }
}

impl From<model_description::BaseType> for ValueType {
    fn from(b: model_description::BaseType) -> Self {
        use model_description::BaseType as B;
        match b {
            B::Real => ValueType::Real,
            B::Integer | B::Enumeration => ValueType::Integer,
            B::Boolean => ValueType::Boolean,
            B::String => ValueType::String,
        }
    }
}

/// One value of one variable.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    Real(f64),
    Integer(i32),
    Boolean(bool),
    String(String),
}

impl Value {
    pub fn value_type(&self) -> ValueType {
        match self {
            Value::Real(_) => ValueType::Real,
            Value::Integer(_) => ValueType::Integer,
            Value::Boolean(_) => ValueType::Boolean,
            Value::String(_) => ValueType::String,
        }
    }

    /// Parses command-line or SSV text as a value of type `ty`; `variable` names the target
    /// in the error. Booleans accept `true`/`false`/`1`/`0`.
    pub fn parse(ty: ValueType, text: &str, variable: &str) -> Result<Value> {
        let t = text.trim();
        let bad = |expected: &str| Error::InvalidValue {
            variable: variable.to_owned(),
            value: text.to_owned(),
            expected: expected.to_owned(),
        };
        Ok(match ty {
            ValueType::Real => Value::Real(t.parse().map_err(|_| bad("a real number"))?),
            ValueType::Integer => Value::Integer(t.parse().map_err(|_| bad("a 32-bit integer"))?),
            ValueType::Boolean => Value::Boolean(match t {
                "true" | "1" => true,
                "false" | "0" => false,
                _ => return Err(bad("true, false, 1 or 0")),
            }),
            ValueType::String => Value::String(text.to_owned()),
        })
    }

    /// Converts to type `ty` where that is lossless (an integer to a real, a real that is
    /// an integer to an integer); SSP parameter files and command lines are not always
    /// typed the way the FMU is.
    pub fn convert_to(&self, ty: ValueType, variable: &str) -> Result<Value> {
        if self.value_type() == ty {
            return Ok(self.clone());
        }
        let converted = match (self, ty) {
            (Value::Integer(i), ValueType::Real) => Some(Value::Real(f64::from(*i))),
            (Value::Real(r), ValueType::Integer)
                if r.fract() == 0.0 && *r >= f64::from(i32::MIN) && *r <= f64::from(i32::MAX) =>
            {
                // Exact: checked to be an integer within range just above.
                Some(Value::Integer(*r as i32))
            }
            (Value::Integer(i), ValueType::Boolean) if *i == 0 || *i == 1 => {
                Some(Value::Boolean(*i == 1))
            }
            _ => None,
        };
        converted.ok_or_else(|| Error::InvalidValue {
            variable: variable.to_owned(),
            value: self.to_string(),
            expected: format!("a value of type {ty}"),
        })
    }
}

impl fmt::Display for Value {
    /// Reals in Rust's shortest round-trip form (exponent for very small or large numbers),
    /// booleans as 1/0, as result files hold them.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Value::Real(x) => write!(f, "{x:?}"),
            Value::Integer(i) => write!(f, "{i}"),
            Value::Boolean(b) => write!(f, "{}", u8::from(*b)),
            Value::String(s) => f.write_str(s),
        }
    }
}
