//! `fmi2Get*`/`fmi2Set*` against the variable table: start values, and every set the table
//! forbids (non-finite, out of bounds, unknown reference, wrong causality, fixed after
//! initialization) refused naming the variable, with nothing written.

use fmu_export::{Causality, VarKind, Variability};

use super::{
    Subject, Value, assert_error, other_legal_real, settable, some_value, start, type_name,
};
use crate::{FMI2_TRUE, Fmi2Status};

pub fn start_values_come_from_the_table(s: &Subject) {
    let inst = s.instance("starts");
    assert_eq!(inst.setup(0.0), Fmi2Status::OK);
    assert_eq!(inst.enter_initialization_mode(), Fmi2Status::OK);
    s.assert_start_values(&inst, "in initialization mode");
    assert_eq!(inst.exit_initialization_mode(), Fmi2Status::OK);
    s.assert_start_values(&inst, "after initialization");
}

pub fn non_finite_reals_are_rejected_by_name(s: &Subject) {
    let bad = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY];
    let reject = |inst: &crate::Instance<'_>, v: &fmu_export::Variable| {
        for x in bad {
            assert_eq!(inst.set_real(&[(v.value_reference, x)]), Fmi2Status::ERROR);
            assert_error(
                inst,
                &format!(
                    "fmi2SetReal: variable \"{}\": value {x} is not finite",
                    v.name
                ),
            );
        }
    };
    // Every Real parameter and input before initialization.
    let before = s.vars(|v| settable(v) && type_name(v) == "Real");
    let inst = s.instance("nan-before");
    for v in &before {
        reject(&inst, v);
    }
    assert_eq!(inst.setup(0.0), Fmi2Status::OK);
    assert_eq!(inst.enter_initialization_mode(), Fmi2Status::OK);
    s.assert_start_values(&inst, "after non-finite sets");
    assert_eq!(inst.exit_initialization_mode(), Fmi2Status::OK);
    s.assert_behaves_like_fresh(&inst, 0);

    // Inputs and tunable parameters after initialization.
    let after = s.vars(|v| {
        settable(v)
            && type_name(v) == "Real"
            && (v.causality == Causality::Input || v.variability == Variability::Tunable)
    });
    assert!(!after.is_empty(), "no Real input");
    let inst = s.initialized("nan-after");
    s.run(&inst, 0, 3);
    let held: Vec<Value> = after.iter().map(|v| s.get(&inst, v)).collect();
    for v in &after {
        reject(&inst, v);
    }
    for (v, x) in after.iter().zip(&held) {
        s.assert_reads(&inst, v, x, "after non-finite sets");
    }
    s.assert_behaves_like_fresh(&inst, 3);
}

pub fn a_rejected_set_writes_none_of_its_values(s: &Subject) {
    let input = s.real_inputs()[0];
    // Before initialization: a legal parameter value, then a NaN input.
    let param = s.vars(|v| {
        v.causality == Causality::Parameter && type_name(v) == "Real" && start(v).is_some()
    })[0];
    let inst = s.instance("atomic");
    let legal = other_legal_real(param);
    assert_eq!(
        inst.set_real(&[
            (param.value_reference, legal),
            (input.value_reference, f64::NAN)
        ]),
        Fmi2Status::ERROR
    );
    assert_error(
        &inst,
        &format!(
            "fmi2SetReal: variable \"{}\": value NaN is not finite",
            input.name
        ),
    );
    assert_eq!(inst.setup(0.0), Fmi2Status::OK);
    assert_eq!(inst.enter_initialization_mode(), Fmi2Status::OK);
    s.assert_reads(
        &inst,
        param,
        &start(param).unwrap(),
        "after the rejected set",
    );
    // The same value alone is written: the call was refused as a whole.
    assert_eq!(
        inst.set_real(&[(param.value_reference, legal)]),
        Fmi2Status::OK
    );
    s.assert_reads(&inst, param, &Value::Real(legal), "after a legal set");

    // After initialization: a legal input value, then an unknown reference.
    let inst = s.initialized("atomic-after");
    let unknown = s.unknown_references("Real")[0];
    assert_eq!(
        inst.set_real(&[
            (input.value_reference, other_legal_real(input)),
            (unknown, 1.0)
        ]),
        Fmi2Status::ERROR
    );
    assert_error(
        &inst,
        &format!("fmi2SetReal: unknown Real value reference {unknown}"),
    );
    s.assert_reads(
        &inst,
        input,
        &start(input).unwrap(),
        "after the rejected set",
    );
    s.assert_behaves_like_fresh(&inst, 0);
}

pub fn unknown_value_references_are_named(s: &Subject) {
    let inst = s.initialized("unknown");
    for t in ["Real", "Integer", "Boolean", "String"] {
        for vr in s.unknown_references(t) {
            let (get, set) = match t {
                "Real" => (
                    inst.try_get_real(vr).map(|_| ()),
                    inst.set_real(&[(vr, 1.0)]),
                ),
                "Integer" => (
                    inst.try_get_integer(vr).map(|_| ()),
                    inst.set_integer(&[(vr, 1)]),
                ),
                "Boolean" => (
                    inst.try_get_boolean(vr).map(|_| ()),
                    inst.set_boolean(&[(vr, true)]),
                ),
                _ => (
                    inst.try_get_string(vr).map(|_| ()),
                    inst.set_string(&[(vr, "x")]),
                ),
            };
            assert_eq!(set, Fmi2Status::ERROR, "fmi2Set{t}({vr})");
            assert_error(
                &inst,
                &format!("fmi2Set{t}: unknown {t} value reference {vr}"),
            );
            // The getter ran after the setter; its message is the last but one.
            assert_eq!(get, Err(Fmi2Status::ERROR), "fmi2Get{t}({vr})");
            let msgs = inst.messages();
            assert_eq!(
                msgs[msgs.len() - 2].text,
                format!("fmi2Get{t}: unknown {t} value reference {vr}")
            );
        }
    }
    s.assert_behaves_like_fresh(&inst, 0);
}

pub fn null_arrays_with_nvr_above_zero_are_rejected(s: &Subject) {
    let inst = s.initialized("null");
    let f = &s.fmi;
    let input = s.real_inputs()[0].value_reference;
    let mut x = 0.0;
    let mut i = 0;
    // SAFETY: a live component; the NULL arrays are what is being checked, and with
    // nvr = 0 nothing is read or written.
    unsafe {
        assert_eq!(
            (f.get_real)(inst.c, std::ptr::null(), 1, &mut x),
            Fmi2Status::ERROR
        );
        assert_error(&inst, "fmi2GetReal: vr[] or value[] is NULL but nvr > 0");
        assert_eq!(
            (f.get_real)(inst.c, &input, 1, std::ptr::null_mut()),
            Fmi2Status::ERROR
        );
        assert_error(&inst, "fmi2GetReal: vr[] or value[] is NULL but nvr > 0");
        assert_eq!(
            (f.set_real)(inst.c, &input, 1, std::ptr::null()),
            Fmi2Status::ERROR
        );
        assert_error(&inst, "fmi2SetReal: vr[] or value[] is NULL but nvr > 0");
        assert_eq!(
            (f.get_integer)(inst.c, std::ptr::null(), 1, &mut i),
            Fmi2Status::ERROR
        );
        assert_error(&inst, "fmi2GetInteger: vr[] or value[] is NULL but nvr > 0");
        let b = FMI2_TRUE;
        assert_eq!(
            (f.set_boolean)(inst.c, std::ptr::null(), 1, &b),
            Fmi2Status::ERROR
        );
        assert_error(&inst, "fmi2SetBoolean: vr[] or value[] is NULL but nvr > 0");
        let mut p = std::ptr::null();
        assert_eq!(
            (f.get_string)(inst.c, std::ptr::null(), 1, &mut p),
            Fmi2Status::ERROR
        );
        assert_error(&inst, "fmi2GetString: vr[] or value[] is NULL but nvr > 0");
        assert_eq!(
            (f.get_real)(inst.c, std::ptr::null(), 0, std::ptr::null_mut()),
            Fmi2Status::OK
        );
        assert_eq!(
            (f.set_real)(inst.c, std::ptr::null(), 0, std::ptr::null()),
            Fmi2Status::OK
        );
    }
    // A NULL string in the values of fmi2SetString names its variable.
    let strings = s.vars(|v| settable(v) && type_name(v) == "String");
    if let Some(v) = strings.first() {
        let fresh = s.instance("null-string");
        let null = std::ptr::null();
        // SAFETY: a live component, one value reference, one (NULL) string.
        let status = unsafe { (f.set_string)(fresh.c, &v.value_reference, 1, &null) };
        assert_eq!(status, Fmi2Status::ERROR);
        assert_error(
            &fresh,
            &format!("fmi2SetString: variable \"{}\": value is NULL", v.name),
        );
    }
    s.assert_behaves_like_fresh(&inst, 0);
}

pub fn variables_other_than_parameters_and_inputs_cannot_be_set(s: &Subject) {
    let refused = s.vars(|v| !settable(v));
    assert!(
        !s.vars(|v| v.causality == Causality::Output).is_empty(),
        "no output"
    );
    let why = |v: &fmu_export::Variable| {
        if v.variability == Variability::Constant {
            format!("variable \"{}\" is a constant and cannot be set", v.name)
        } else {
            format!(
                "variable \"{}\" has causality {} and cannot be set",
                v.name, v.causality
            )
        }
    };
    let before = s.instance("not-settable");
    let after = s.initialized("not-settable-after");
    for inst in [&before, &after] {
        for v in &refused {
            let value = some_value(v);
            assert_eq!(s.set(inst, v, &value), Fmi2Status::ERROR, "{}", v.name);
            assert_error(inst, &format!("fmi2Set{}: {}", type_name(v), why(v)));
        }
    }
    s.assert_behaves_like_fresh(&after, 0);
}

pub fn fixed_parameters_cannot_be_set_after_initialization(s: &Subject) {
    let fixed = s.vars(|v| {
        v.causality == Causality::Parameter
            && v.variability == Variability::Fixed
            && start(v).is_some()
    });
    assert!(!fixed.is_empty(), "no fixed parameter");
    let inst = s.initialized("fixed");
    s.run(&inst, 0, 10);
    for v in &fixed {
        let value = start(v).unwrap();
        assert_eq!(s.set(&inst, v, &value), Fmi2Status::ERROR, "{}", v.name);
        assert_error(
            &inst,
            &format!(
                "fmi2Set{}: variable \"{}\" is a fixed parameter and cannot be set after initialization",
                type_name(v),
                v.name
            ),
        );
        s.assert_reads(&inst, v, &value, "after the refused set");
    }
    s.assert_behaves_like_fresh(&inst, 10);
}

/// A value just outside each declared bound, with the message's wording.
fn outside(kind: &VarKind) -> Vec<(Value, String)> {
    let mut out = Vec::new();
    match *kind {
        VarKind::Real { min, max, .. } => {
            if let Some(m) = min {
                out.push((
                    Value::Real(m - 1.0),
                    format!("value {} is below min {m}", m - 1.0),
                ));
            }
            if let Some(m) = max {
                out.push((
                    Value::Real(m + 1.0),
                    format!("value {} is above max {m}", m + 1.0),
                ));
            }
        }
        VarKind::Integer { min, max, .. } => {
            if let Some(m) = min.filter(|&m| m > i32::MIN) {
                out.push((
                    Value::Integer(m - 1),
                    format!("value {} is below min {m}", m - 1),
                ));
            }
            if let Some(m) = max.filter(|&m| m < i32::MAX) {
                out.push((
                    Value::Integer(m + 1),
                    format!("value {} is above max {m}", m + 1),
                ));
            }
        }
        VarKind::Enumeration { declared_type, .. } => {
            let n = declared_type.items.len() as i32;
            for value in [0, n + 1] {
                out.push((
                    Value::Integer(value),
                    format!(
                        "value {value} is not an item of {}: {}",
                        declared_type.name,
                        declared_type.listing()
                    ),
                ));
            }
        }
        _ => {}
    }
    out
}

/// The declared bounds themselves.
fn bounds(kind: &VarKind) -> Vec<Value> {
    match *kind {
        VarKind::Real { min, max, .. } => min.into_iter().chain(max).map(Value::Real).collect(),
        VarKind::Integer { min, max, .. } => {
            min.into_iter().chain(max).map(Value::Integer).collect()
        }
        VarKind::Enumeration { declared_type, .. } => (1..=declared_type.items.len() as i32)
            .map(Value::Integer)
            .collect(),
        _ => Vec::new(),
    }
}

pub fn bounds_are_enforced_as_declared(s: &Subject) {
    let numeric = s.vars(|v| settable(v) && matches!(type_name(v), "Real" | "Integer"));
    let inst = s.instance("bounds");
    let mut refused = 0;
    for v in &numeric {
        for (value, why) in outside(&v.kind) {
            assert_eq!(s.set(&inst, v, &value), Fmi2Status::ERROR, "{}", v.name);
            assert_error(
                &inst,
                &format!("fmi2Set{}: variable \"{}\": {why}", type_name(v), v.name),
            );
            refused += 1;
        }
    }
    assert_eq!(inst.setup(0.0), Fmi2Status::OK);
    assert_eq!(inst.enter_initialization_mode(), Fmi2Status::OK);
    s.assert_start_values(&inst, "after the refused sets");
    assert_eq!(inst.exit_initialization_mode(), Fmi2Status::OK);
    s.assert_behaves_like_fresh(&inst, 0);

    // The bounds themselves pass the set rules, and so does any finite value of an
    // unbounded Real (whether the model can run with it is its own check, at
    // initialization).
    let accepting = s.instance("bounds-accept");
    for v in &numeric {
        for value in bounds(&v.kind) {
            assert_eq!(
                s.set(&accepting, v, &value),
                Fmi2Status::OK,
                "{} = {value:?}",
                v.name
            );
        }
    }
    let unbounded = s.vars(|v| {
        settable(v)
            && matches!(
                v.kind,
                VarKind::Real {
                    min: None,
                    max: None,
                    ..
                }
            )
    });
    assert!(
        !unbounded.is_empty() || refused > 0,
        "neither a bounded nor an unbounded Real to check"
    );
    for v in &unbounded {
        for x in [-1e300, 1e300, f64::MIN_POSITIVE] {
            assert_eq!(
                accepting.set_real(&[(v.value_reference, x)]),
                Fmi2Status::OK,
                "{} = {x}: {:?}",
                v.name,
                accepting.messages()
            );
        }
    }
}
