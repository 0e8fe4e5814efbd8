//! C strings the FMU hands back (log messages, `fmi2GetString`, version and platform).

use std::ffi::{CStr, c_char};

/// A C string as an owned Rust string (lossy), or `None` for NULL.
///
/// # Safety
/// `p` is NULL or points to a NUL-terminated string valid for the call.
pub unsafe fn string_from(p: *const c_char) -> Option<String> {
    if p.is_null() {
        return None;
    }
    // SAFETY: non-null and NUL-terminated per the caller.
    Some(unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned())
}
