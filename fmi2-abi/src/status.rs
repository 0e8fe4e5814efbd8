//! `fmi2Status` twice: [`Fmi2Status`], the `c_int` that crosses the C boundary in both
//! directions, and [`Status`], the Rust enum code reasons with.
//!
//! Every status that C hands us (a return value, the logger's argument, `fmi2GetStatus`'s
//! answer) is a plain `c_int` first: a C FMU or importer can put any number there, and a
//! Rust enum with an unlisted discriminant would be undefined behaviour. [`Status::try_from`]
//! turns the number into the enum, and a number outside the enumeration into an
//! [`UnknownStatus`] error that carries it.

use std::ffi::c_int;
use std::fmt;

/// `fmi2Status` as it crosses the C boundary.
#[repr(transparent)]
#[derive(Clone, Copy, PartialEq, Eq, Hash)]
pub struct Fmi2Status(pub c_int);

impl Fmi2Status {
    pub const OK: Fmi2Status = Fmi2Status(0);
    pub const WARNING: Fmi2Status = Fmi2Status(1);
    pub const DISCARD: Fmi2Status = Fmi2Status(2);
    pub const ERROR: Fmi2Status = Fmi2Status(3);
    pub const FATAL: Fmi2Status = Fmi2Status(4);
    pub const PENDING: Fmi2Status = Fmi2Status(5);
}

/// `fmi2Status` as code reasons with it. The order is the C numbering, so the maximum of
/// several statuses is the worst one ("worst wins", as the Reference FMUs combine them);
/// `Pending` (only ever returned by asynchronous steps) sorts last.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Status {
    Ok,
    Warning,
    Discard,
    Error,
    Fatal,
    Pending,
}

impl Status {
    /// Every status, in the C numbering.
    pub const ALL: [Status; 6] = [
        Status::Ok,
        Status::Warning,
        Status::Discard,
        Status::Error,
        Status::Fatal,
        Status::Pending,
    ];

    /// The name of the C enumerator.
    pub const fn name(self) -> &'static str {
        match self {
            Status::Ok => "fmi2OK",
            Status::Warning => "fmi2Warning",
            Status::Discard => "fmi2Discard",
            Status::Error => "fmi2Error",
            Status::Fatal => "fmi2Fatal",
            Status::Pending => "fmi2Pending",
        }
    }
}

/// A number outside `fmi2Status`'s enumeration: whoever sent it broke the ABI.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[error("{0} is not an fmi2Status (fmi2OK = 0 .. fmi2Pending = 5)")]
pub struct UnknownStatus(pub c_int);

impl TryFrom<Fmi2Status> for Status {
    type Error = UnknownStatus;

    fn try_from(raw: Fmi2Status) -> Result<Status, UnknownStatus> {
        Status::ALL
            .into_iter()
            .find(|s| Fmi2Status::from(*s) == raw)
            .ok_or(UnknownStatus(raw.0))
    }
}

impl From<Status> for Fmi2Status {
    fn from(status: Status) -> Fmi2Status {
        match status {
            Status::Ok => Fmi2Status::OK,
            Status::Warning => Fmi2Status::WARNING,
            Status::Discard => Fmi2Status::DISCARD,
            Status::Error => Fmi2Status::ERROR,
            Status::Fatal => Fmi2Status::FATAL,
            Status::Pending => Fmi2Status::PENDING,
        }
    }
}

impl fmt::Display for Status {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// `fmi2OK`, or `fmi2Status(7)` for a number outside the enumeration.
impl fmt::Display for Fmi2Status {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match Status::try_from(*self) {
            Ok(status) => f.write_str(status.name()),
            Err(UnknownStatus(n)) => write!(f, "fmi2Status({n})"),
        }
    }
}

/// As [`Display`](fmt::Display): assertion messages then read `fmi2Error`, not `3`.
impl fmt::Debug for Fmi2Status {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Display::fmt(self, f)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_constants_are_the_header_numbering() {
        let raw = [
            Fmi2Status::OK,
            Fmi2Status::WARNING,
            Fmi2Status::DISCARD,
            Fmi2Status::ERROR,
            Fmi2Status::FATAL,
            Fmi2Status::PENDING,
        ];
        assert_eq!(raw.map(|s| s.0), [0, 1, 2, 3, 4, 5]);
        for (s, r) in Status::ALL.into_iter().zip(raw) {
            assert_eq!(Fmi2Status::from(s), r);
            assert_eq!(Status::try_from(r), Ok(s));
        }
    }

    #[test]
    fn a_number_outside_the_enumeration_is_an_error_carrying_it() {
        for n in [-1, 6, 7, c_int::MAX, c_int::MIN] {
            assert_eq!(Status::try_from(Fmi2Status(n)), Err(UnknownStatus(n)));
        }
        assert_eq!(Fmi2Status(7).to_string(), "fmi2Status(7)");
        assert_eq!(
            UnknownStatus(7).to_string(),
            "7 is not an fmi2Status (fmi2OK = 0 .. fmi2Pending = 5)"
        );
    }

    #[test]
    fn the_worst_status_wins() {
        let worst = |s: &[Status]| s.iter().copied().max();
        assert_eq!(
            worst(&[Status::Ok, Status::Error, Status::Warning]),
            Some(Status::Error)
        );
        assert_eq!(
            worst(&[Status::Discard, Status::Warning]),
            Some(Status::Discard)
        );
        assert_eq!(
            worst(&[Status::Fatal, Status::Error, Status::Ok]),
            Some(Status::Fatal)
        );
        assert!(Status::Ok < Status::Warning && Status::Warning < Status::Discard);
    }

    #[test]
    fn statuses_print_as_the_c_enumerators() {
        let names: Vec<String> = Status::ALL.iter().map(ToString::to_string).collect();
        assert_eq!(
            names,
            [
                "fmi2OK",
                "fmi2Warning",
                "fmi2Discard",
                "fmi2Error",
                "fmi2Fatal",
                "fmi2Pending"
            ]
        );
        assert_eq!(format!("{:?}", Fmi2Status::ERROR), "fmi2Error");
        assert_eq!(Fmi2Status::DISCARD.to_string(), "fmi2Discard");
    }
}
