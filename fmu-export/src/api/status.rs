//! `fmi2Get*Status`. With synchronous steps only two questions have answers: the last
//! successful time (Real) and whether the slave wants to terminate (Boolean); the others
//! return fmi2Discard with a logged reason, as the Reference FMUs do.

use crate::abi::*;
use crate::call_state::mask;
use crate::guard::with_instance;
use crate::instance::Instance;
use crate::model::Model;

fn unanswered<M: Model>(inst: &Instance<M>, function: &str, kind: Fmi2StatusKind) -> Fmi2Status {
    let why = match kind {
        Fmi2StatusKind::DO_STEP_STATUS | Fmi2StatusKind::PENDING_STATUS => {
            "there is no pending asynchronous step"
        }
        Fmi2StatusKind::LAST_SUCCESSFUL_TIME => {
            "fmi2LastSuccessfulTime is answered by fmi2GetRealStatus"
        }
        Fmi2StatusKind::TERMINATED => "fmi2Terminated is answered by fmi2GetBooleanStatus",
        _ => "unknown fmi2StatusKind",
    };
    inst.log.log(
        Status::Discard,
        "logStatusDiscard",
        &format!("{function}: status kind {}: {why}", kind.0),
    );
    Fmi2Status::DISCARD
}

/// # Safety
/// See the module contract of [`crate::api`].
unsafe fn status_query<M: Model, T>(
    c: Fmi2Component,
    function: &str,
    kind: Fmi2StatusKind,
    value: *mut T,
    answer: impl FnOnce(&Instance<M>, Fmi2StatusKind) -> Option<T>,
) -> Fmi2Status {
    // SAFETY: per the contract.
    unsafe {
        with_instance::<M>(c, function, mask::GET_STATUS, |inst| {
            if value.is_null() {
                return inst.reject(function, "value is NULL");
            }
            match answer(inst, kind) {
                Some(v) => {
                    value.write(v);
                    Fmi2Status::OK
                }
                None => unanswered(inst, function, kind),
            }
        })
    }
}

/// `fmi2GetStatus`.
///
/// # Safety
/// See the module contract of [`crate::api`].
pub unsafe fn get_status<M: Model>(
    c: Fmi2Component,
    kind: Fmi2StatusKind,
    value: *mut Fmi2Status,
) -> Fmi2Status {
    // SAFETY: per the contract.
    unsafe { status_query::<M, _>(c, "fmi2GetStatus", kind, value, |_, _| None) }
}

/// `fmi2GetRealStatus`: `fmi2LastSuccessfulTime` is the instance time.
///
/// # Safety
/// See the module contract of [`crate::api`].
pub unsafe fn get_real_status<M: Model>(
    c: Fmi2Component,
    kind: Fmi2StatusKind,
    value: *mut Fmi2Real,
) -> Fmi2Status {
    // SAFETY: per the contract.
    unsafe {
        status_query::<M, _>(c, "fmi2GetRealStatus", kind, value, |inst, k| {
            (k == Fmi2StatusKind::LAST_SUCCESSFUL_TIME).then_some(inst.time)
        })
    }
}

/// `fmi2GetIntegerStatus`.
///
/// # Safety
/// See the module contract of [`crate::api`].
pub unsafe fn get_integer_status<M: Model>(
    c: Fmi2Component,
    kind: Fmi2StatusKind,
    value: *mut Fmi2Integer,
) -> Fmi2Status {
    // SAFETY: per the contract.
    unsafe { status_query::<M, _>(c, "fmi2GetIntegerStatus", kind, value, |_, _| None) }
}

/// `fmi2GetBooleanStatus`: `fmi2Terminated` is true after a discarded step.
///
/// # Safety
/// See the module contract of [`crate::api`].
pub unsafe fn get_boolean_status<M: Model>(
    c: Fmi2Component,
    kind: Fmi2StatusKind,
    value: *mut Fmi2Boolean,
) -> Fmi2Status {
    // SAFETY: per the contract.
    unsafe {
        status_query::<M, _>(c, "fmi2GetBooleanStatus", kind, value, |inst, k| {
            (k == Fmi2StatusKind::TERMINATED).then_some(fmi2_boolean(inst.terminate_requested))
        })
    }
}

/// `fmi2GetStringStatus`.
///
/// # Safety
/// See the module contract of [`crate::api`].
pub unsafe fn get_string_status<M: Model>(
    c: Fmi2Component,
    kind: Fmi2StatusKind,
    value: *mut Fmi2String,
) -> Fmi2Status {
    // SAFETY: per the contract.
    unsafe { status_query::<M, _>(c, "fmi2GetStringStatus", kind, value, |_, _| None) }
}
