//! The C types of `fmi2TypesPlatform.h` (platform "default") and the two enumerations of
//! `fmi2FunctionTypes.h` that C passes *in*, `fmi2Type` and `fmi2StatusKind`.
//!
//! The enumerations are `c_int` newtypes with constants, not Rust enums: a value that a
//! buggy importer or FMU passes must be a value we can look at and reject, and an
//! out-of-range discriminant of a Rust enum would be undefined behaviour.

use std::ffi::{CStr, c_char, c_int, c_uint, c_void};
use std::fmt;

/// `fmi2Component`: the FMU's instance, opaque to the importer.
pub type Fmi2Component = *mut c_void;
/// `fmi2ComponentEnvironment`: the importer's pointer, opaque to the FMU, handed back to
/// the logger.
pub type Fmi2ComponentEnvironment = *mut c_void;
/// `fmi2FMUstate`: a saved FMU state, opaque to the importer.
pub type Fmi2FmuState = *mut c_void;
pub type Fmi2ValueReference = c_uint;
pub type Fmi2Real = f64;
pub type Fmi2Integer = c_int;
/// `fmi2Boolean`: zero is false, anything else true (`fmi2True` is 1).
pub type Fmi2Boolean = c_int;
pub type Fmi2Char = c_char;
/// `fmi2String`: NULL or a NUL-terminated string.
pub type Fmi2String = *const Fmi2Char;
pub type Fmi2Byte = c_char;

pub const FMI2_TRUE: Fmi2Boolean = 1;
pub const FMI2_FALSE: Fmi2Boolean = 0;

/// `fmi2TypesPlatform`: what `fmi2GetTypesPlatform` returns for these types.
pub const FMI2_TYPES_PLATFORM: &CStr = c"default";
/// `fmi2Version`: what `fmi2GetVersion` returns.
pub const FMI2_VERSION: &CStr = c"2.0";

/// The FMI boolean of a Rust `bool`.
pub const fn fmi2_boolean(b: bool) -> Fmi2Boolean {
    if b { FMI2_TRUE } else { FMI2_FALSE }
}

/// `fmi2Type`, the kind of instance `fmi2Instantiate` is asked for.
#[repr(transparent)]
#[derive(Clone, Copy, PartialEq, Eq, Hash)]
pub struct Fmi2Type(pub c_int);

impl Fmi2Type {
    pub const MODEL_EXCHANGE: Fmi2Type = Fmi2Type(0);
    pub const CO_SIMULATION: Fmi2Type = Fmi2Type(1);

    /// The C enumerator's name, `None` for a value outside the enumeration.
    pub const fn name(self) -> Option<&'static str> {
        match self {
            Fmi2Type::MODEL_EXCHANGE => Some("fmi2ModelExchange"),
            Fmi2Type::CO_SIMULATION => Some("fmi2CoSimulation"),
            _ => None,
        }
    }
}

/// `fmi2StatusKind`, the question of an `fmi2Get*Status` call.
#[repr(transparent)]
#[derive(Clone, Copy, PartialEq, Eq, Hash)]
pub struct Fmi2StatusKind(pub c_int);

impl Fmi2StatusKind {
    pub const DO_STEP_STATUS: Fmi2StatusKind = Fmi2StatusKind(0);
    pub const PENDING_STATUS: Fmi2StatusKind = Fmi2StatusKind(1);
    pub const LAST_SUCCESSFUL_TIME: Fmi2StatusKind = Fmi2StatusKind(2);
    pub const TERMINATED: Fmi2StatusKind = Fmi2StatusKind(3);

    /// The C enumerator's name, `None` for a value outside the enumeration.
    pub const fn name(self) -> Option<&'static str> {
        match self {
            Fmi2StatusKind::DO_STEP_STATUS => Some("fmi2DoStepStatus"),
            Fmi2StatusKind::PENDING_STATUS => Some("fmi2PendingStatus"),
            Fmi2StatusKind::LAST_SUCCESSFUL_TIME => Some("fmi2LastSuccessfulTime"),
            Fmi2StatusKind::TERMINATED => Some("fmi2Terminated"),
            _ => None,
        }
    }
}

/// `fmi2CoSimulation` (1), or the number with its type for values outside the enumeration.
fn write_named(
    f: &mut fmt::Formatter<'_>,
    ty: &str,
    name: Option<&str>,
    raw: c_int,
) -> fmt::Result {
    match name {
        Some(name) => write!(f, "{name} ({raw})"),
        None => write!(f, "{ty}({raw})"),
    }
}

impl fmt::Debug for Fmi2Type {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write_named(f, "Fmi2Type", self.name(), self.0)
    }
}

impl fmt::Debug for Fmi2StatusKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write_named(f, "Fmi2StatusKind", self.name(), self.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn enumerations_have_the_header_values_and_names() {
        assert_eq!(Fmi2Type::MODEL_EXCHANGE.0, 0);
        assert_eq!(Fmi2Type::CO_SIMULATION.0, 1);
        assert_eq!(Fmi2Type::CO_SIMULATION.name(), Some("fmi2CoSimulation"));
        assert_eq!(format!("{:?}", Fmi2Type(7)), "Fmi2Type(7)");
        let kinds = [
            Fmi2StatusKind::DO_STEP_STATUS,
            Fmi2StatusKind::PENDING_STATUS,
            Fmi2StatusKind::LAST_SUCCESSFUL_TIME,
            Fmi2StatusKind::TERMINATED,
        ];
        assert_eq!(kinds.map(|k| k.0), [0, 1, 2, 3]);
        assert_eq!(
            format!("{:?}", Fmi2StatusKind::TERMINATED),
            "fmi2Terminated (3)"
        );
        assert_eq!(Fmi2StatusKind(-1).name(), None);
    }

    #[test]
    fn booleans_and_platform_strings_are_the_headers() {
        assert_eq!((fmi2_boolean(true), fmi2_boolean(false)), (1, 0));
        assert_eq!(FMI2_TYPES_PLATFORM.to_str(), Ok("default"));
        assert_eq!(FMI2_VERSION.to_str(), Ok("2.0"));
    }
}
