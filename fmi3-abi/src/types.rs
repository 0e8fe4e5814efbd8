//! The C types of `fmi3PlatformTypes.h` and the two enumerations of `fmi3FunctionTypes.h`
//! besides the status: `fmi3DependencyKind` and `fmi3IntervalQualifier`.
//!
//! The enumerations are `c_int` newtypes with constants, not Rust enums: a value that a
//! buggy importer or FMU passes must be a value we can look at and reject, and an
//! out-of-range discriminant of a Rust enum would be undefined behaviour. (C gives these
//! enums the size of `int` on every platform FMI 3.0 names; `tests/headers.rs` checks it
//! against the C compiler.)

use std::ffi::{CStr, c_char, c_int, c_void};
use std::fmt;

/// `fmi3Instance`: the FMU's instance, opaque to the importer.
pub type Fmi3Instance = *mut c_void;
/// `fmi3InstanceEnvironment`: the importer's pointer, opaque to the FMU, handed back to
/// every callback.
pub type Fmi3InstanceEnvironment = *mut c_void;
/// `fmi3FMUState`: a saved FMU state, opaque to the importer.
pub type Fmi3FmuState = *mut c_void;
/// `fmi3ValueReference` (`uint32_t`): in FMI 3.0 unique across all variable types.
pub type Fmi3ValueReference = u32;
pub type Fmi3Float32 = f32;
pub type Fmi3Float64 = f64;
pub type Fmi3Int8 = i8;
pub type Fmi3UInt8 = u8;
pub type Fmi3Int16 = i16;
pub type Fmi3UInt16 = u16;
pub type Fmi3Int32 = i32;
pub type Fmi3UInt32 = u32;
pub type Fmi3Int64 = i64;
pub type Fmi3UInt64 = u64;
/// `fmi3Boolean`: C99 `bool`, which has the ABI of Rust's `bool` (one byte, 0 or 1). A
/// value other than 0 or 1 in such a byte is undefined behaviour in C as in Rust, so the
/// type cannot carry FMI 2.0's "anything non-zero is true".
pub type Fmi3Boolean = bool;
pub type Fmi3Char = c_char;
/// `fmi3String`: NULL or a NUL-terminated UTF-8 string.
pub type Fmi3String = *const Fmi3Char;
/// `fmi3Byte` (`uint8_t`).
pub type Fmi3Byte = u8;
/// `fmi3Binary`: a pointer to bytes whose length travels separately (`valueSizes`).
pub type Fmi3Binary = *const Fmi3Byte;
/// `fmi3Clock`: C99 `bool`, [`FMI3_CLOCK_ACTIVE`] or [`FMI3_CLOCK_INACTIVE`].
pub type Fmi3Clock = bool;

pub const FMI3_TRUE: Fmi3Boolean = true;
pub const FMI3_FALSE: Fmi3Boolean = false;
pub const FMI3_CLOCK_ACTIVE: Fmi3Clock = true;
pub const FMI3_CLOCK_INACTIVE: Fmi3Clock = false;

/// `fmi3Version`: what `fmi3GetVersion` returns.
pub const FMI3_VERSION: &CStr = c"3.0";

/// Writes `fmi3Fixed (2)`, or the number with its type for values outside the enumeration.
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

/// Declares a `c_int` newtype with one constant per enumerator, in the C numbering
/// (0, 1, 2, ... in declaration order, as the header's enums leave it implicit).
macro_rules! c_enum {
    (
        $(#[doc = $doc:literal])*
        $Name:ident { $($CONST:ident = $value:literal => $c_name:literal,)* }
    ) => {
        $(#[doc = $doc])*
        #[repr(transparent)]
        #[derive(Clone, Copy, PartialEq, Eq, Hash)]
        pub struct $Name(pub c_int);

        impl $Name {
            $(
                #[doc = concat!("`", $c_name, "`.")]
                pub const $CONST: $Name = $Name($value);
            )*

            /// Every enumerator, in the C numbering.
            pub const ALL: &[$Name] = &[$($Name::$CONST),*];

            /// The C enumerator's name, `None` for a value outside the enumeration.
            pub const fn name(self) -> Option<&'static str> {
                match self.0 {
                    $($value => Some($c_name),)*
                    _ => None,
                }
            }
        }

        impl fmt::Debug for $Name {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                write_named(f, stringify!($Name), self.name(), self.0)
            }
        }
    };
}

c_enum! {
    /// `fmi3DependencyKind`, what `fmi3GetVariableDependencies` reports per dependency.
    Fmi3DependencyKind {
        INDEPENDENT = 0 => "fmi3Independent",
        CONSTANT = 1 => "fmi3Constant",
        FIXED = 2 => "fmi3Fixed",
        TUNABLE = 3 => "fmi3Tunable",
        DISCRETE = 4 => "fmi3Discrete",
        DEPENDENT = 5 => "fmi3Dependent",
    }
}

c_enum! {
    /// `fmi3IntervalQualifier`, the answer of `fmi3GetInterval*` about a clock's interval.
    Fmi3IntervalQualifier {
        INTERVAL_NOT_YET_KNOWN = 0 => "fmi3IntervalNotYetKnown",
        INTERVAL_UNCHANGED = 1 => "fmi3IntervalUnchanged",
        INTERVAL_CHANGED = 2 => "fmi3IntervalChanged",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn enumerations_have_the_header_values_and_names() {
        assert_eq!(
            Fmi3DependencyKind::ALL
                .iter()
                .map(|k| k.0)
                .collect::<Vec<_>>(),
            [0, 1, 2, 3, 4, 5]
        );
        assert_eq!(
            format!("{:?}", Fmi3DependencyKind::DEPENDENT),
            "fmi3Dependent (5)"
        );
        assert_eq!(
            format!("{:?}", Fmi3DependencyKind(9)),
            "Fmi3DependencyKind(9)"
        );
        assert_eq!(
            Fmi3IntervalQualifier::INTERVAL_CHANGED.name(),
            Some("fmi3IntervalChanged")
        );
        assert_eq!(Fmi3IntervalQualifier(-1).name(), None);
    }

    #[test]
    fn booleans_clocks_and_version_are_the_headers() {
        assert_eq!(std::mem::size_of::<Fmi3Boolean>(), 1);
        const { assert!(FMI3_TRUE && !FMI3_FALSE && FMI3_CLOCK_ACTIVE && !FMI3_CLOCK_INACTIVE) };
        assert_eq!(FMI3_VERSION.to_str(), Ok("3.0"));
    }
}
