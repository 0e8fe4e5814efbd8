//! Which variables may be set when, and which values are legal, from the variable table.

use model_description::{Causality, Variability};

use crate::call_state::CallState;
use crate::variables::{VarKind, Variable};

/// Whether `v` may be set in `state`: inputs and tunable parameters until the end of the
/// simulation, fixed parameters only before `fmi2ExitInitializationMode`; never outputs,
/// locals, calculated parameters, the independent variable or constants.
pub(crate) fn settable(v: &Variable, state: CallState) -> Result<(), String> {
    let before_init = matches!(
        state,
        CallState::Instantiated | CallState::InitializationMode
    );
    match (v.causality, v.variability) {
        (_, Variability::Constant) => Err(format!(
            "variable \"{}\" is a constant and cannot be set",
            v.name
        )),
        (Causality::Parameter, Variability::Fixed) if !before_init => Err(format!(
            "variable \"{}\" is a fixed parameter and cannot be set after initialization",
            v.name
        )),
        (Causality::Parameter | Causality::Input, _) => Ok(()),
        (causality, _) => Err(format!(
            "variable \"{}\" has causality {causality} and cannot be set",
            v.name
        )),
    }
}

/// A Real must be finite (NaN or infinity would poison the model silently) and in range.
pub(crate) fn check_real(v: &Variable, value: &f64) -> Result<(), String> {
    if !value.is_finite() {
        return Err(format!(
            "variable \"{}\": value {value} is not finite",
            v.name
        ));
    }
    if let VarKind::Real { min, max, .. } = v.kind {
        in_range(v.name, *value, min, max)?;
    }
    Ok(())
}

/// An Integer must be in range; an Enumeration must be the value of one of its items.
pub(crate) fn check_integer(v: &Variable, value: &i32) -> Result<(), String> {
    match v.kind {
        VarKind::Integer { min, max, .. } => in_range(v.name, *value, min, max),
        VarKind::Enumeration { declared_type, .. } => match declared_type.name_of(*value) {
            Some(_) => Ok(()),
            None => Err(format!(
                "variable \"{}\": value {value} is not an item of {}: {}",
                v.name,
                declared_type.name,
                declared_type.listing()
            )),
        },
        _ => Ok(()),
    }
}

pub(crate) fn no_check<T>(_: &Variable, _: &T) -> Result<(), String> {
    Ok(())
}

fn in_range<T: PartialOrd + std::fmt::Display + Copy>(
    name: &str,
    value: T,
    min: Option<T>,
    max: Option<T>,
) -> Result<(), String> {
    let below = min.filter(|m| value < *m).map(|m| format!("below min {m}"));
    let above = max.filter(|m| value > *m).map(|m| format!("above max {m}"));
    match below.or(above) {
        Some(why) => Err(format!("variable \"{name}\": value {value} is {why}")),
        None => Ok(()),
    }
}
