//! `fmi3Status` twice: [`Fmi3Status`], the `c_int` that crosses the C boundary in both
//! directions, and [`Status`], the Rust enum code reasons with.
//!
//! Every status that C hands us (a return value, the log callback's argument) is a plain
//! `c_int` first: a C FMU or importer can put any number there, and a Rust enum with an
//! unlisted discriminant would be undefined behaviour. [`Status::try_from`] turns the
//! number into the enum, and a number outside the enumeration into an [`UnknownStatus`]
//! error that carries it. FMI 3.0 dropped FMI 2.0's `fmi2Pending` (there are no
//! asynchronous steps), so 5 is not a status here.

use std::ffi::c_int;
use std::fmt;

/// `fmi3Status` as it crosses the C boundary.
#[repr(transparent)]
#[derive(Clone, Copy, PartialEq, Eq, Hash)]
pub struct Fmi3Status(pub c_int);

impl Fmi3Status {
    pub const OK: Fmi3Status = Fmi3Status(0);
    pub const WARNING: Fmi3Status = Fmi3Status(1);
    pub const DISCARD: Fmi3Status = Fmi3Status(2);
    pub const ERROR: Fmi3Status = Fmi3Status(3);
    pub const FATAL: Fmi3Status = Fmi3Status(4);
}

/// `fmi3Status` as code reasons with it. The order is the C numbering, so the maximum of
/// several statuses is the worst one ("worst wins", as the Reference FMUs combine them).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Status {
    Ok,
    Warning,
    Discard,
    Error,
    Fatal,
}

impl Status {
    /// Every status, in the C numbering.
    pub const ALL: [Status; 5] = [
        Status::Ok,
        Status::Warning,
        Status::Discard,
        Status::Error,
        Status::Fatal,
    ];

    /// The name of the C enumerator.
    pub const fn name(self) -> &'static str {
        match self {
            Status::Ok => "fmi3OK",
            Status::Warning => "fmi3Warning",
            Status::Discard => "fmi3Discard",
            Status::Error => "fmi3Error",
            Status::Fatal => "fmi3Fatal",
        }
    }
}

/// A number outside `fmi3Status`'s enumeration: whoever sent it broke the ABI.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[error("{0} is not an fmi3Status (fmi3OK = 0 .. fmi3Fatal = 4)")]
pub struct UnknownStatus(pub c_int);

impl TryFrom<Fmi3Status> for Status {
    type Error = UnknownStatus;

    fn try_from(raw: Fmi3Status) -> Result<Status, UnknownStatus> {
        Status::ALL
            .into_iter()
            .find(|s| Fmi3Status::from(*s) == raw)
            .ok_or(UnknownStatus(raw.0))
    }
}

impl From<Status> for Fmi3Status {
    fn from(status: Status) -> Fmi3Status {
        match status {
            Status::Ok => Fmi3Status::OK,
            Status::Warning => Fmi3Status::WARNING,
            Status::Discard => Fmi3Status::DISCARD,
            Status::Error => Fmi3Status::ERROR,
            Status::Fatal => Fmi3Status::FATAL,
        }
    }
}

impl fmt::Display for Status {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// `fmi3OK`, or `fmi3Status(7)` for a number outside the enumeration.
impl fmt::Display for Fmi3Status {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match Status::try_from(*self) {
            Ok(status) => f.write_str(status.name()),
            Err(UnknownStatus(n)) => write!(f, "fmi3Status({n})"),
        }
    }
}

/// As [`Display`](fmt::Display): assertion messages then read `fmi3Error`, not `3`.
impl fmt::Debug for Fmi3Status {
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
            Fmi3Status::OK,
            Fmi3Status::WARNING,
            Fmi3Status::DISCARD,
            Fmi3Status::ERROR,
            Fmi3Status::FATAL,
        ];
        assert_eq!(raw.map(|s| s.0), [0, 1, 2, 3, 4]);
        for (s, r) in Status::ALL.into_iter().zip(raw) {
            assert_eq!(Fmi3Status::from(s), r);
            assert_eq!(Status::try_from(r), Ok(s));
        }
    }

    #[test]
    fn a_number_outside_the_enumeration_is_an_error_carrying_it() {
        for n in [-1, 5, 7, c_int::MAX, c_int::MIN] {
            assert_eq!(Status::try_from(Fmi3Status(n)), Err(UnknownStatus(n)));
        }
        assert_eq!(Fmi3Status(5).to_string(), "fmi3Status(5)");
        assert_eq!(
            UnknownStatus(7).to_string(),
            "7 is not an fmi3Status (fmi3OK = 0 .. fmi3Fatal = 4)"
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
            worst(&[Status::Fatal, Status::Discard]),
            Some(Status::Fatal)
        );
    }

    #[test]
    fn statuses_print_as_the_c_enumerators() {
        let names: Vec<String> = Status::ALL.iter().map(ToString::to_string).collect();
        assert_eq!(
            names,
            [
                "fmi3OK",
                "fmi3Warning",
                "fmi3Discard",
                "fmi3Error",
                "fmi3Fatal"
            ]
        );
        assert_eq!(format!("{:?}", Fmi3Status::ERROR), "fmi3Error");
    }
}
