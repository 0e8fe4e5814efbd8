//! The generic implementations of every FMI 2.0 common and co-simulation function. The
//! [`crate::export_fmi2!`] macro forwards each exported `fmi2*` symbol to the function of the
//! same name here (snake_case), instantiated for the model type.
//!
//! # Safety
//! All `unsafe fn`s here have the contract of the FMI 2.0 C API: a component is one this
//! layer returned and has not freed, array pointers are valid for the given lengths, and an
//! instance is used by one thread at a time.

mod fmu_state;
mod lifecycle;
pub(crate) mod set_rules;
mod status;
mod step;
mod values;

pub use fmu_state::*;
pub use lifecycle::*;
pub use status::*;
pub use step::*;
pub use values::*;

use std::ffi::{CStr, c_char};

/// The text of a C string; `None` for NULL. Invalid UTF-8 is replaced, not rejected.
///
/// # Safety
/// `p` is NULL or a NUL-terminated string valid for the call.
pub(crate) unsafe fn c_str(p: *const c_char) -> Option<String> {
    // SAFETY: per the contract above.
    (!p.is_null()).then(|| unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned())
}
