//! `fmi2CallbackFunctions`: what the importer hands `fmi2Instantiate`.

use std::ffi::c_void;

use crate::status::Fmi2Status;
use crate::types::{Fmi2ComponentEnvironment, Fmi2String};

/// `fmi2CallbackLogger(componentEnvironment, instanceName, status, category, message, ...)`:
/// `message` is a printf format for the variadic arguments.
///
/// Stable Rust can call a C-variadic function (the FMU side passes a preformatted message
/// with `%` escaped and no variadic arguments) but cannot define one: an importer written in
/// Rust passes the C shim of the `logger-shim` feature.
pub type Fmi2CallbackLogger = unsafe extern "C" fn(
    env: Fmi2ComponentEnvironment,
    instance_name: Fmi2String,
    status: Fmi2Status,
    category: Fmi2String,
    message: Fmi2String,
    ...
);
/// `fmi2CallbackAllocateMemory(nobj, size)`: zeroed memory, like `calloc`.
pub type Fmi2CallbackAllocateMemory = unsafe extern "C" fn(nobj: usize, size: usize) -> *mut c_void;
/// `fmi2CallbackFreeMemory(obj)`.
pub type Fmi2CallbackFreeMemory = unsafe extern "C" fn(obj: *mut c_void);
/// `fmi2StepFinished(componentEnvironment, status)`: the end of an asynchronous step.
pub type Fmi2StepFinished = unsafe extern "C" fn(env: Fmi2ComponentEnvironment, status: Fmi2Status);

/// `fmi2CallbackFunctions`. Each pointer may be NULL (`None`) as far as the layout goes; the
/// standard requires `logger`, `allocateMemory` and `freeMemory` from importers, and an FMU
/// refuses to instantiate without a logger, since it could not say why anything fails.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct Fmi2CallbackFunctions {
    pub logger: Option<Fmi2CallbackLogger>,
    pub allocate_memory: Option<Fmi2CallbackAllocateMemory>,
    pub free_memory: Option<Fmi2CallbackFreeMemory>,
    pub step_finished: Option<Fmi2StepFinished>,
    pub component_environment: Fmi2ComponentEnvironment,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_struct_has_the_c_layout_of_five_pointers() {
        let p = std::mem::size_of::<*const c_void>();
        assert_eq!(std::mem::size_of::<Fmi2CallbackFunctions>(), 5 * p);
        assert_eq!(std::mem::offset_of!(Fmi2CallbackFunctions, logger), 0);
        assert_eq!(
            std::mem::offset_of!(Fmi2CallbackFunctions, component_environment),
            4 * p
        );
        assert_eq!(std::mem::size_of::<Option<Fmi2CallbackLogger>>(), p);
    }
}
