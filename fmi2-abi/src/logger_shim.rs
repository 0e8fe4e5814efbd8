//! The importer's logger (feature `logger-shim`): the C shim `csrc/logger_shim.c` is the
//! `fmi2CallbackLogger` the FMU calls; it formats the variadic message with `vsnprintf` and
//! calls a plain Rust function, a [`FormattedLogger`], with the finished text.
//!
//! The Rust function and its context pointer travel in the component environment (a
//! [`ShimEnvironment`]), so nothing on the Rust side needs a linker-visible symbol and each
//! instance can log somewhere else.

use std::ffi::c_void;
use std::ops::Deref;

use crate::callbacks::{Fmi2CallbackFunctions, Fmi2CallbackLogger};
use crate::status::Fmi2Status;
use crate::types::Fmi2String;

/// What the shim calls with each message: the importer's context pointer, the FMU's
/// instance name, status and category as the FMU passed them, the message formatted, and
/// the printf format it was formatted from (NULL when the FMU passed a NULL message).
///
/// Called from C: it must not unwind (catch any panic).
pub type FormattedLogger = unsafe extern "C" fn(
    context: *mut c_void,
    instance_name: Fmi2String,
    status: Fmi2Status,
    category: Fmi2String,
    message: Fmi2String,
    format: Fmi2String,
);

/// The component environment the shim expects (layout of `fmi2_abi_shim_environment`).
#[repr(C)]
#[derive(Debug)]
pub struct ShimEnvironment {
    pub forward: FormattedLogger,
    pub context: *mut c_void,
}

unsafe extern "C" {
    /// The shim: an `fmi2CallbackLogger` whose environment is a [`ShimEnvironment`].
    fn fmi2_abi_logger_shim(
        env: *mut c_void,
        instance_name: Fmi2String,
        status: Fmi2Status,
        category: Fmi2String,
        message: Fmi2String,
        ...
    );
    fn fmi2_abi_calloc(count: usize, size: usize) -> *mut c_void;
    fn fmi2_abi_free(ptr: *mut c_void);
}

/// The shim as a logger callback (its environment must be a [`ShimEnvironment`]).
pub fn logger() -> Fmi2CallbackLogger {
    fmi2_abi_logger_shim
}

/// Callback functions for `fmi2Instantiate`: the shim as the logger, forwarding to
/// `forward(context, ..)`, and the C library's `calloc` and `free` as the memory functions.
///
/// The environment and the struct are boxed separately, so their addresses (which the FMU
/// keeps) do not change when a `ShimCallbacks` is moved. Keep it, and whatever `context`
/// points to, alive until every instance created with it is freed.
#[derive(Debug)]
pub struct ShimCallbacks {
    functions: Box<Fmi2CallbackFunctions>,
    _environment: Box<ShimEnvironment>,
}

impl ShimCallbacks {
    pub fn new(forward: FormattedLogger, context: *mut c_void) -> ShimCallbacks {
        let mut environment = Box::new(ShimEnvironment { forward, context });
        let env: *mut ShimEnvironment = &mut *environment;
        ShimCallbacks {
            functions: Box::new(Fmi2CallbackFunctions {
                logger: Some(logger()),
                allocate_memory: Some(fmi2_abi_calloc),
                free_memory: Some(fmi2_abi_free),
                step_finished: None,
                component_environment: env.cast(),
            }),
            _environment: environment,
        }
    }

    /// The struct to pass to `fmi2Instantiate`; its address is stable.
    pub fn functions(&self) -> &Fmi2CallbackFunctions {
        &self.functions
    }
}

impl Deref for ShimCallbacks {
    type Target = Fmi2CallbackFunctions;

    fn deref(&self) -> &Fmi2CallbackFunctions {
        self.functions()
    }
}

#[cfg(test)]
mod tests {
    use std::ffi::{CStr, c_char, c_int};
    use std::sync::Mutex;

    use super::*;

    type Received = Mutex<Vec<(String, Fmi2Status, String, String, Option<String>)>>;

    unsafe fn text(p: *const c_char) -> Option<String> {
        // SAFETY: NULL or NUL-terminated, per the shim.
        (!p.is_null()).then(|| unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned())
    }

    unsafe extern "C" fn record(
        context: *mut c_void,
        instance: Fmi2String,
        status: Fmi2Status,
        category: Fmi2String,
        message: Fmi2String,
        format: Fmi2String,
    ) {
        // SAFETY: `context` is the test's `Received`; the strings are valid for the call.
        unsafe {
            let received = &*context.cast::<Received>();
            received.lock().unwrap().push((
                text(instance).unwrap(),
                status,
                text(category).unwrap(),
                text(message).unwrap(),
                text(format),
            ));
        }
    }

    /// Calls the logger as a C FMU would: variadic arguments after the format.
    fn log_through_the_shim(received: &Received) {
        let callbacks = ShimCallbacks::new(record, std::ptr::from_ref(received).cast_mut().cast());
        // A move must not invalidate the pointers the FMU holds.
        let moved = callbacks;
        let f = moved.functions();
        let logger = f.logger.unwrap();
        let long = "x".repeat(3000);
        let long = std::ffi::CString::new(long).unwrap();
        let n: c_int = 42;
        // SAFETY: the environment is the shim's; arguments match the format.
        unsafe {
            logger(
                f.component_environment,
                c"inst".as_ptr(),
                Fmi2Status::WARNING,
                c"logEvents".as_ptr(),
                c"x = %d, y = %.2f, %s, 100%%".as_ptr(),
                n,
                1.5f64,
                c"text".as_ptr(),
            );
            logger(
                f.component_environment,
                c"inst".as_ptr(),
                Fmi2Status(7),
                c"cat".as_ptr(),
                c"%s".as_ptr(),
                long.as_ptr(),
            );
            logger(
                f.component_environment,
                c"inst".as_ptr(),
                Fmi2Status::ERROR,
                c"cat".as_ptr(),
                std::ptr::null(),
            );
        }
    }

    #[test]
    fn the_shim_formats_the_variadic_message_and_forwards_it() {
        let received = Received::default();
        log_through_the_shim(&received);
        let got = received.into_inner().unwrap();
        assert_eq!(got.len(), 3);
        assert_eq!(
            got[0],
            (
                "inst".to_owned(),
                Fmi2Status::WARNING,
                "logEvents".to_owned(),
                "x = 42, y = 1.50, text, 100%".to_owned(),
                Some("x = %d, y = %.2f, %s, 100%%".to_owned())
            )
        );
        // Longer than the shim's stack buffer, and a status outside the enumeration
        // passed through as the number it is.
        assert_eq!(got[1].1, Fmi2Status(7));
        assert_eq!(got[1].3, "x".repeat(3000));
        // A NULL message arrives as empty text with no format.
        assert_eq!((got[2].3.as_str(), got[2].4.as_deref()), ("", None));
    }

    #[test]
    fn the_memory_functions_allocate_zeroed_memory() {
        let callbacks = ShimCallbacks::new(record, std::ptr::null_mut());
        // SAFETY: calloc/free of the C library, used as a pair.
        unsafe {
            let p = (callbacks.allocate_memory.unwrap())(4, 8).cast::<u64>();
            assert!(!p.is_null());
            assert_eq!(std::slice::from_raw_parts(p, 4), [0, 0, 0, 0]);
            (callbacks.free_memory.unwrap())(p.cast());
        }
    }
}
