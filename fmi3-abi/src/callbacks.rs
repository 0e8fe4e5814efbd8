//! The callbacks an importer hands the `fmi3Instantiate*` functions. FMI 3.0 passes them
//! one by one (no struct as in FMI 2.0) and has no memory callbacks: the FMU allocates on
//! its own. Each may be NULL as far as the layout goes, hence the `Option`s in the
//! signatures; the standard requires `logMessage` only when logging is wanted.

use crate::status::Fmi3Status;
use crate::types::{Fmi3Boolean, Fmi3Float64, Fmi3InstanceEnvironment, Fmi3String};

/// `fmi3LogMessageCallback(instanceEnvironment, status, category, message)`. Unlike FMI
/// 2.0's logger it is not variadic: `message` is the finished text, so a Rust importer
/// defines it directly.
pub type Fmi3LogMessageCallback = unsafe extern "C" fn(
    instance_environment: Fmi3InstanceEnvironment,
    status: Fmi3Status,
    category: Fmi3String,
    message: Fmi3String,
);

/// `fmi3IntermediateUpdateCallback`: the FMU, inside `fmi3DoStep`, offers the importer an
/// intermediate point; the importer may ask for an early return through the two pointers.
pub type Fmi3IntermediateUpdateCallback = unsafe extern "C" fn(
    instance_environment: Fmi3InstanceEnvironment,
    intermediate_update_time: Fmi3Float64,
    intermediate_variable_set_requested: Fmi3Boolean,
    intermediate_variable_get_allowed: Fmi3Boolean,
    intermediate_step_finished: Fmi3Boolean,
    can_return_early: Fmi3Boolean,
    early_return_requested: *mut Fmi3Boolean,
    early_return_time: *mut Fmi3Float64,
);

/// `fmi3ClockUpdateCallback` (scheduled execution): a clock of the FMU ticked.
pub type Fmi3ClockUpdateCallback =
    unsafe extern "C" fn(instance_environment: Fmi3InstanceEnvironment);

/// `fmi3LockPreemptionCallback` (scheduled execution).
pub type Fmi3LockPreemptionCallback = unsafe extern "C" fn();

/// `fmi3UnlockPreemptionCallback` (scheduled execution).
pub type Fmi3UnlockPreemptionCallback = unsafe extern "C" fn();

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_nullable_callback_is_one_pointer() {
        let p = std::mem::size_of::<*const ()>();
        assert_eq!(std::mem::size_of::<Option<Fmi3LogMessageCallback>>(), p);
        assert_eq!(
            std::mem::size_of::<Option<Fmi3IntermediateUpdateCallback>>(),
            p
        );
        assert_eq!(std::mem::size_of::<Option<Fmi3LockPreemptionCallback>>(), p);
    }
}
