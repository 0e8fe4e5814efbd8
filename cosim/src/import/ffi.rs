//! The FMI 2.0 C types (from `fmi2FunctionTypes.h`) and the table of resolved functions.

use std::ffi::{c_char, c_int, c_uint, c_void};
use std::path::Path;

use libloading::Library;

use crate::error::{Error, Result};

pub type Component = *mut c_void;
pub type ComponentEnvironment = *mut c_void;
pub type FmiString = *const c_char;
pub type FmiBoolean = c_int;
pub type FmiInteger = c_int;
pub type FmiReal = f64;
pub type ValueReference = c_uint;
pub type RawStatus = c_int;
/// `fmi2Type`: `fmi2ModelExchange = 0`, `fmi2CoSimulation = 1`.
pub type FmiType = c_int;
pub const FMI2_CO_SIMULATION: FmiType = 1;
/// `fmi2StatusKind`; `fmi2Terminated = 3`.
pub type StatusKind = c_int;
pub const FMI2_TERMINATED: StatusKind = 3;
pub const FMI2_TRUE: FmiBoolean = 1;
pub const FMI2_FALSE: FmiBoolean = 0;

/// `fmi2CallbackLogger`: C-variadic, printf-style.
pub type CallbackLogger =
    unsafe extern "C" fn(ComponentEnvironment, FmiString, RawStatus, FmiString, FmiString, ...);

/// `fmi2CallbackFunctions`.
#[repr(C)]
#[derive(Debug)]
pub struct CallbackFunctions {
    pub logger: Option<CallbackLogger>,
    pub allocate_memory: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    pub free_memory: Option<unsafe extern "C" fn(*mut c_void)>,
    pub step_finished: Option<unsafe extern "C" fn(ComponentEnvironment, RawStatus)>,
    pub component_environment: ComponentEnvironment,
}

type GetStr = unsafe extern "C" fn() -> FmiString;
type SetDebugLogging =
    unsafe extern "C" fn(Component, FmiBoolean, usize, *const FmiString) -> RawStatus;
type Instantiate = unsafe extern "C" fn(
    FmiString,
    FmiType,
    FmiString,
    FmiString,
    *const CallbackFunctions,
    FmiBoolean,
    FmiBoolean,
) -> Component;
type FreeInstance = unsafe extern "C" fn(Component);
type SetupExperiment =
    unsafe extern "C" fn(Component, FmiBoolean, FmiReal, FmiReal, FmiBoolean, FmiReal) -> RawStatus;
type ComponentFn = unsafe extern "C" fn(Component) -> RawStatus;
type GetReal =
    unsafe extern "C" fn(Component, *const ValueReference, usize, *mut FmiReal) -> RawStatus;
type SetReal =
    unsafe extern "C" fn(Component, *const ValueReference, usize, *const FmiReal) -> RawStatus;
type GetInteger =
    unsafe extern "C" fn(Component, *const ValueReference, usize, *mut FmiInteger) -> RawStatus;
type SetInteger =
    unsafe extern "C" fn(Component, *const ValueReference, usize, *const FmiInteger) -> RawStatus;
type GetBoolean =
    unsafe extern "C" fn(Component, *const ValueReference, usize, *mut FmiBoolean) -> RawStatus;
type SetBoolean =
    unsafe extern "C" fn(Component, *const ValueReference, usize, *const FmiBoolean) -> RawStatus;
type GetString =
    unsafe extern "C" fn(Component, *const ValueReference, usize, *mut FmiString) -> RawStatus;
type SetString =
    unsafe extern "C" fn(Component, *const ValueReference, usize, *const FmiString) -> RawStatus;
type DoStep = unsafe extern "C" fn(Component, FmiReal, FmiReal, FmiBoolean) -> RawStatus;
type GetBooleanStatus = unsafe extern "C" fn(Component, StatusKind, *mut FmiBoolean) -> RawStatus;

/// The functions the master calls, as plain function pointers. They stay valid while the
/// [`Library`] they came from is loaded; [`super::fmu`] keeps both in one struct for that.
#[derive(Debug, Clone, Copy)]
pub struct Functions {
    pub get_types_platform: GetStr,
    pub get_version: GetStr,
    pub set_debug_logging: SetDebugLogging,
    pub instantiate: Instantiate,
    pub free_instance: FreeInstance,
    pub setup_experiment: SetupExperiment,
    pub enter_initialization_mode: ComponentFn,
    pub exit_initialization_mode: ComponentFn,
    pub terminate: ComponentFn,
    pub reset: ComponentFn,
    pub get_real: GetReal,
    pub set_real: SetReal,
    pub get_integer: GetInteger,
    pub set_integer: SetInteger,
    pub get_boolean: GetBoolean,
    pub set_boolean: SetBoolean,
    pub get_string: GetString,
    pub set_string: SetString,
    pub do_step: DoStep,
    /// Asked after fmi2Discard whether the slave has terminated; optional, since an FMU
    /// that never discards need not answer (absent: it has not terminated).
    pub get_boolean_status: Option<GetBooleanStatus>,
}

/// FMI 2.0 functions every FMU must export but that this master never calls (FMU states,
/// derivatives, asynchronous status) or calls only when present (fmi2GetBooleanStatus).
/// Their absence is reported, not fatal, so FMUs that leave out unused capabilities still
/// run.
pub const UNUSED_FUNCTIONS: &[&str] = &[
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
];

/// Resolves one symbol as a function pointer of type `T`.
///
/// # Safety
/// `T` must be the exact C signature of `name` in the FMI 2.0 headers.
unsafe fn symbol<T: Copy>(lib: &Library, path: &Path, name: &str) -> Result<T> {
    let mut cname = name.as_bytes().to_vec();
    cname.push(0);
    // SAFETY: the caller guarantees T is the symbol's signature; the pointer is copied out
    // and used only while `lib` stays loaded (see `Functions`).
    let sym = unsafe { lib.get::<T>(&cname) };
    match sym {
        Ok(s) => Ok(*s),
        Err(source) => Err(Error::MissingFunction {
            path: path.to_owned(),
            function: name.to_owned(),
            source,
        }),
    }
}

impl Functions {
    /// Resolves every function the master calls; a missing one is an error naming it.
    pub fn resolve(lib: &Library, path: &Path) -> Result<Functions> {
        // SAFETY: each type alias above is transcribed from fmi2FunctionTypes.h for the
        // function of that name.
        unsafe {
            Ok(Functions {
                get_types_platform: symbol(lib, path, "fmi2GetTypesPlatform")?,
                get_version: symbol(lib, path, "fmi2GetVersion")?,
                set_debug_logging: symbol(lib, path, "fmi2SetDebugLogging")?,
                instantiate: symbol(lib, path, "fmi2Instantiate")?,
                free_instance: symbol(lib, path, "fmi2FreeInstance")?,
                setup_experiment: symbol(lib, path, "fmi2SetupExperiment")?,
                enter_initialization_mode: symbol(lib, path, "fmi2EnterInitializationMode")?,
                exit_initialization_mode: symbol(lib, path, "fmi2ExitInitializationMode")?,
                terminate: symbol(lib, path, "fmi2Terminate")?,
                reset: symbol(lib, path, "fmi2Reset")?,
                get_real: symbol(lib, path, "fmi2GetReal")?,
                set_real: symbol(lib, path, "fmi2SetReal")?,
                get_integer: symbol(lib, path, "fmi2GetInteger")?,
                set_integer: symbol(lib, path, "fmi2SetInteger")?,
                get_boolean: symbol(lib, path, "fmi2GetBoolean")?,
                set_boolean: symbol(lib, path, "fmi2SetBoolean")?,
                get_string: symbol(lib, path, "fmi2GetString")?,
                set_string: symbol(lib, path, "fmi2SetString")?,
                do_step: symbol(lib, path, "fmi2DoStep")?,
                get_boolean_status: symbol(lib, path, "fmi2GetBooleanStatus").ok(),
            })
        }
    }

    /// The names of [`UNUSED_FUNCTIONS`] that `lib` does not export.
    pub fn absent_unused(lib: &Library) -> Vec<&'static str> {
        UNUSED_FUNCTIONS
            .iter()
            .copied()
            .filter(|name| {
                let mut cname = name.as_bytes().to_vec();
                cname.push(0);
                // SAFETY: only the symbol's presence is checked; the pointer is never
                // called, so its type does not matter.
                unsafe { lib.get::<*const c_void>(&cname) }.is_err()
            })
            .collect()
    }
}

/// A C string pointer as an owned Rust string (lossy), or `None` for NULL.
///
/// # Safety
/// `p` is NULL or points to a NUL-terminated string valid for the call.
pub unsafe fn string_from(p: *const c_char) -> Option<String> {
    if p.is_null() {
        return None;
    }
    // SAFETY: non-null and NUL-terminated per the caller.
    Some(
        unsafe { std::ffi::CStr::from_ptr(p) }
            .to_string_lossy()
            .into_owned(),
    )
}
