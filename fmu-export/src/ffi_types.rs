//! The handful of FMI 2.0 C types the exporter needs (from `fmi2TypesPlatform.h` and
//! `fmi2FunctionTypes.h`).
//!
//! Why not the `fmi` crate (rust-fmi): it is an importer whose C types come from bindgen, so
//! it needs libclang at build time on every machine and CI, for ~40 lines of stable,
//! standardised declarations. Its `fmi-export` part only exports FMI 3.0. Writing them here
//! keeps the cdylibs' build plain Rust.
//!
//! Enumerations that C passes *in* are plain `c_int`s (an out-of-range value from a buggy
//! importer must not be undefined behaviour); [`Fmi2Status`], which we only hand out, is a
//! `#[repr(C)]` enum.

use std::ffi::{c_char, c_int, c_uint, c_void};

pub type Fmi2Component = *mut c_void;
pub type Fmi2ComponentEnvironment = *mut c_void;
pub type Fmi2FmuState = *mut c_void;
pub type Fmi2ValueReference = c_uint;
pub type Fmi2Real = f64;
pub type Fmi2Integer = c_int;
pub type Fmi2Boolean = c_int;
pub type Fmi2String = *const c_char;
pub type Fmi2Byte = c_char;

pub const FMI2_TRUE: Fmi2Boolean = 1;
pub const FMI2_FALSE: Fmi2Boolean = 0;

/// `fmi2Status`, ordered so that `max` is "worst wins".
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Fmi2Status {
    Ok = 0,
    Warning = 1,
    Discard = 2,
    Error = 3,
    Fatal = 4,
    Pending = 5,
}

/// `fmi2Type` (passed in): `fmi2ModelExchange` = 0, `fmi2CoSimulation` = 1.
pub type Fmi2Type = c_int;
pub const FMI2_CO_SIMULATION: Fmi2Type = 1;

/// `fmi2StatusKind` (passed in).
pub type Fmi2StatusKind = c_int;
pub const FMI2_DO_STEP_STATUS: Fmi2StatusKind = 0;
pub const FMI2_PENDING_STATUS: Fmi2StatusKind = 1;
pub const FMI2_LAST_SUCCESSFUL_TIME: Fmi2StatusKind = 2;
pub const FMI2_TERMINATED: Fmi2StatusKind = 3;

/// `fmi2CallbackLogger`: variadic in C. We only ever call it with a pre-formatted message
/// (and `%` escaped), passing no variadic arguments, which Rust can do on stable.
pub type Fmi2CallbackLogger = Option<
    unsafe extern "C" fn(
        env: Fmi2ComponentEnvironment,
        instance_name: Fmi2String,
        status: Fmi2Status,
        category: Fmi2String,
        message: Fmi2String,
        ...
    ),
>;
pub type Fmi2CallbackAllocateMemory = Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>;
pub type Fmi2CallbackFreeMemory = Option<unsafe extern "C" fn(*mut c_void)>;
pub type Fmi2StepFinished = Option<unsafe extern "C" fn(Fmi2ComponentEnvironment, Fmi2Status)>;

/// `fmi2CallbackFunctions`. The memory functions are never used (Rust's allocator is;
/// the description says `canNotUseMemoryManagementFunctions="true"`), nor is
/// `stepFinished` (no asynchronous steps).
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct Fmi2CallbackFunctions {
    pub logger: Fmi2CallbackLogger,
    pub allocate_memory: Fmi2CallbackAllocateMemory,
    pub free_memory: Fmi2CallbackFreeMemory,
    pub step_finished: Fmi2StepFinished,
    pub component_environment: Fmi2ComponentEnvironment,
}
