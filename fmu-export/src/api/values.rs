//! `fmi2Get*`/`fmi2Set*` for the four base types. One generic getter and one generic setter
//! do the checks; the eight exported functions only say how to convert and which of the
//! variable's accessors ([`crate::Access`]) to call.
//!
//! A set call is checked completely (known value reference, settable now, legal value)
//! before any value is written, so a call these checks reject changes nothing. The
//! variable's setter can still refuse a value that passed them (its own consistency rules): the call
//! then returns `fmi2Error` naming the value, and the values before it in the same call stay
//! written (undoing them would mean cloning the model on every set). The instance keeps its
//! state, since every value it holds is one its hooks accepted.

use std::ffi::{CString, c_char};

use model_description::BaseType;

use crate::abi::*;
use crate::call_state::mask;
use crate::declare::Access;
use crate::guard::with_instance;
use crate::instance::Instance;
use crate::model::Model;

use super::c_str;
use super::set_rules::{check_integer, check_real, no_check, settable};

/// # Safety
/// See the module contract of [`crate::api`].
unsafe fn get_values<M: Model, T>(
    c: Fmi2Component,
    function: &str,
    base: BaseType,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    out: *mut T,
    mut read: impl FnMut(&mut Instance<M>, &Access<M>) -> Option<T>,
) -> Fmi2Status {
    // SAFETY: per the contract.
    unsafe {
        with_instance::<M>(c, function, mask::GET, |inst| {
            if nvr == 0 {
                return Fmi2Status::OK;
            }
            if vr.is_null() || out.is_null() {
                return inst.reject(function, "vr[] or value[] is NULL but nvr > 0");
            }
            let vrs = std::slice::from_raw_parts(vr, nvr);
            for (i, &r) in vrs.iter().enumerate() {
                let Some((pos, var)) = inst.index.find(base, r) else {
                    return inst.reject(function, &format!("unknown {base} value reference {r}"));
                };
                match M::ACCESS.get(pos).and_then(|access| read(inst, access)) {
                    Some(value) => out.add(i).write(value),
                    None => return inst.reject(function, &no_accessor(var, "getter of this type")),
                }
            }
            Fmi2Status::OK
        })
    }
}

/// # Safety
/// See the module contract of [`crate::api`].
#[allow(clippy::too_many_arguments)]
unsafe fn set_values<M: Model, R: Copy, T>(
    c: Fmi2Component,
    function: &str,
    base: BaseType,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    values: *const R,
    convert: impl Fn(R) -> Option<T>,
    check: impl Fn(&crate::variables::Variable, &T) -> Result<(), String>,
    write: impl Fn(&mut M, &Access<M>, T) -> Option<Result<(), String>>,
) -> Fmi2Status {
    // SAFETY: per the contract.
    unsafe {
        with_instance::<M>(c, function, mask::SET, |inst| {
            if nvr == 0 {
                return Fmi2Status::OK;
            }
            if vr.is_null() || values.is_null() {
                return inst.reject(function, "vr[] or value[] is NULL but nvr > 0");
            }
            let vrs = std::slice::from_raw_parts(vr, nvr);
            let raw = std::slice::from_raw_parts(values, nvr);
            // Two passes over the caller's arrays (check all, then convert again and
            // write) instead of collecting the checked values: a set call allocates
            // nothing, which a real-time host stepping the FMU needs.
            for (&r, &raw) in vrs.iter().zip(raw) {
                let Some((pos, var)) = inst.index.find(base, r) else {
                    return inst.reject(function, &format!("unknown {base} value reference {r}"));
                };
                let Some(value) = convert(raw) else {
                    return inst.reject(
                        function,
                        &format!("variable \"{}\": value is NULL", var.name),
                    );
                };
                if let Err(why) = settable(var, inst.state).and_then(|()| check(var, &value)) {
                    return inst.reject(function, &why);
                }
                if !M::ACCESS.get(pos).is_some_and(Access::has_setter) {
                    return inst.reject(function, &no_accessor(var, "setter"));
                }
            }
            for (&r, &raw) in vrs.iter().zip(raw) {
                let (Some(value), Some((pos, var))) = (convert(raw), inst.index.find(base, r))
                else {
                    return inst.reject(function, "a value changed between the two passes");
                };
                match M::ACCESS
                    .get(pos)
                    .and_then(|a| write(&mut inst.model, a, value))
                {
                    Some(Ok(())) => {}
                    Some(Err(why)) => return inst.reject(function, &why),
                    None => return inst.reject(function, &no_accessor(var, "setter")),
                }
            }
            Fmi2Status::OK
        })
    }
}

/// `fmi2GetReal`.
///
/// # Safety
/// See the module contract of [`crate::api`].
pub unsafe fn get_real<M: Model>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *mut Fmi2Real,
) -> Fmi2Status {
    // SAFETY: per the contract.
    unsafe {
        get_values::<M, _>(
            c,
            "fmi2GetReal",
            BaseType::Real,
            vr,
            nvr,
            value,
            |i, a| match *a {
                Access::Real { get, .. } => Some(get(&i.model)),
                _ => None,
            },
        )
    }
}

/// `fmi2GetInteger`.
///
/// # Safety
/// See the module contract of [`crate::api`].
pub unsafe fn get_integer<M: Model>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *mut Fmi2Integer,
) -> Fmi2Status {
    // SAFETY: per the contract.
    unsafe {
        get_values::<M, _>(
            c,
            "fmi2GetInteger",
            BaseType::Integer,
            vr,
            nvr,
            value,
            |i, a| match *a {
                Access::Integer { get, .. } => Some(get(&i.model)),
                _ => None,
            },
        )
    }
}

/// `fmi2GetBoolean`.
///
/// # Safety
/// See the module contract of [`crate::api`].
pub unsafe fn get_boolean<M: Model>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *mut Fmi2Boolean,
) -> Fmi2Status {
    // SAFETY: per the contract.
    unsafe {
        get_values::<M, _>(
            c,
            "fmi2GetBoolean",
            BaseType::Boolean,
            vr,
            nvr,
            value,
            |i, a| match *a {
                Access::Boolean { get, .. } => Some(fmi2_boolean(get(&i.model))),
                _ => None,
            },
        )
    }
}

/// `fmi2GetString`: the returned pointers stay valid until the next `fmi2GetString` call on
/// the instance (or its freeing).
///
/// # Safety
/// See the module contract of [`crate::api`].
pub unsafe fn get_string<M: Model>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *mut Fmi2String,
) -> Fmi2Status {
    let mut first = true;
    // SAFETY: per the contract.
    unsafe {
        get_values::<M, _>(
            c,
            "fmi2GetString",
            BaseType::String,
            vr,
            nvr,
            value,
            |i, a| {
                let Access::String { get, .. } = *a else {
                    return None;
                };
                if std::mem::take(&mut first) {
                    i.strings.clear();
                }
                let s = get(&i.model);
                let s = CString::new(s.replace('\0', "\\0")).unwrap_or_default();
                let ptr: *const c_char = s.as_ptr();
                i.strings.push(s);
                Some(ptr)
            },
        )
    }
}

/// `fmi2SetReal`.
///
/// # Safety
/// See the module contract of [`crate::api`].
pub unsafe fn set_real<M: Model>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const Fmi2Real,
) -> Fmi2Status {
    // SAFETY: per the contract.
    unsafe {
        set_values::<M, _, _>(
            c,
            "fmi2SetReal",
            BaseType::Real,
            vr,
            nvr,
            value,
            Some,
            check_real,
            |m, a, x| match *a {
                Access::Real { set: Some(set), .. } => Some(set(m, x)),
                _ => None,
            },
        )
    }
}

/// `fmi2SetInteger`.
///
/// # Safety
/// See the module contract of [`crate::api`].
pub unsafe fn set_integer<M: Model>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const Fmi2Integer,
) -> Fmi2Status {
    // SAFETY: per the contract.
    unsafe {
        set_values::<M, _, _>(
            c,
            "fmi2SetInteger",
            BaseType::Integer,
            vr,
            nvr,
            value,
            Some,
            check_integer,
            |m, a, x| match *a {
                Access::Integer { set: Some(set), .. } => Some(set(m, x)),
                _ => None,
            },
        )
    }
}

/// `fmi2SetBoolean`.
///
/// # Safety
/// See the module contract of [`crate::api`].
pub unsafe fn set_boolean<M: Model>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const Fmi2Boolean,
) -> Fmi2Status {
    let convert = |b: Fmi2Boolean| Some(b != FMI2_FALSE);
    // SAFETY: per the contract.
    unsafe {
        set_values::<M, _, _>(
            c,
            "fmi2SetBoolean",
            BaseType::Boolean,
            vr,
            nvr,
            value,
            convert,
            no_check,
            |m, a, x| match *a {
                Access::Boolean { set: Some(set), .. } => Some(set(m, x)),
                _ => None,
            },
        )
    }
}

/// `fmi2SetString`.
///
/// # Safety
/// See the module contract of [`crate::api`]; each string is NULL or NUL-terminated.
pub unsafe fn set_string<M: Model>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const Fmi2String,
) -> Fmi2Status {
    // SAFETY: per the contract, each pointer is NULL or a valid C string.
    let convert = |p: Fmi2String| unsafe { c_str(p) };
    let write = |m: &mut M, a: &Access<M>, s: String| match *a {
        Access::String { set: Some(set), .. } => Some(set(m, &s)),
        _ => None,
    };
    // SAFETY: per the contract.
    unsafe {
        set_values::<M, _, _>(
            c,
            "fmi2SetString",
            BaseType::String,
            vr,
            nvr,
            value,
            convert,
            no_check,
            write,
        )
    }
}

/// The message for a variable without the accessor a call needs: a getter of the call's
/// type, or a setter (e.g. a settable variable declared with a getter only).
fn no_accessor(var: &crate::variables::Variable, what: &str) -> String {
    format!(
        "variable \"{}\" has no {what} in the model's declarations",
        var.name
    )
}
