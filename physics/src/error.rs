//! One error type for every way a physics object can be built wrong.

use std::borrow::Cow;

/// A parameter that makes a model non-physical or a trajectory unrealisable.
///
/// The message always names the parameter, its value and the rule it breaks, so
/// that a user who typed `--set plant.m=-1` sees at once what to fix.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("invalid parameter `{name}` = {value}: {rule}")]
pub struct ParameterError {
    /// Name of the parameter as the user knows it (e.g. `m`, `vs`, `velocity`).
    pub name: &'static str,
    /// The offending value.
    pub value: f64,
    /// The rule it breaks, e.g. "must be > 0" (formatted when the rule names a limit
    /// computed from other parameters).
    pub rule: Cow<'static, str>,
}

impl ParameterError {
    pub(crate) fn new(name: &'static str, value: f64, rule: impl Into<Cow<'static, str>>) -> Self {
        Self {
            name,
            value,
            rule: rule.into(),
        }
    }
}

/// Checks that `value` is finite and strictly positive.
pub(crate) fn positive(name: &'static str, value: f64) -> Result<f64, ParameterError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(ParameterError::new(name, value, "must be finite and > 0"))
    }
}

/// Checks that `value` is finite and not negative.
pub(crate) fn non_negative(name: &'static str, value: f64) -> Result<f64, ParameterError> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(ParameterError::new(name, value, "must be finite and >= 0"))
    }
}

/// Checks that `value` is finite (any sign).
pub(crate) fn finite(name: &'static str, value: f64) -> Result<f64, ParameterError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(ParameterError::new(name, value, "must be finite"))
    }
}
