//! Restored FMU states are checked again (docs/hostile_input.md): bytes given to
//! `fmi2DeSerializeFMUstate`, and states given to `fmi2SetFMUstate`, whose parameters
//! `fmi2ExitInitializationMode` would refuse (ts = 0, which looped forever in the next
//! step, a negative mass, no substeps), whose built plant is not what its parameters give,
//! or whose numbers are not finite, are refused with `fmi2Error` and the reason, and the
//! instance goes on unchanged.

use fmi2_testkit::{Fmi2Status, Instance};
use serde_json::Value;

mod common;
use common::{fmi, vr};

const OK: Fmi2Status = Fmi2Status::OK;
const ERROR: Fmi2Status = Fmi2Status::ERROR;
const TS: f64 = 1e-4;

/// An initialized plant run 200 samples with a force that moves it.
fn moving(name: &str) -> Instance<'static> {
    let inst = fmi().instantiate(name);
    inst.initialize(0.0);
    assert_eq!(inst.set_real(&[(vr("u"), 80.0)]), OK);
    for k in 0..200 {
        assert_eq!(inst.step(k as f64 * TS, TS), OK);
    }
    inst
}

/// The serialized state of `inst`, as JSON.
fn state_json(inst: &Instance<'_>) -> Value {
    let saved = inst.get_fmu_state();
    serde_json::from_slice(&inst.serialize(&saved).unwrap()).unwrap()
}

/// Deserializing `bytes` into `inst` is refused naming `reason`, the instance
/// unchanged.
fn assert_refused(inst: &Instance<'_>, bytes: &[u8], reason: &str) {
    inst.assert_state_refused(bytes, reason, TS, |i: &Instance<'_>| {
        i.get_reals(&[vr("y"), vr("v")])
    });
}

fn edited(state: &Value, edit: impl FnOnce(&mut Value)) -> Vec<u8> {
    let mut s = state.clone();
    edit(&mut s);
    serde_json::to_vec(&s).unwrap()
}

#[test]
fn a_sound_state_is_accepted_and_its_edits_are_refused_naming_the_reason() {
    let a = moving("a");
    let state = state_json(&a);
    assert!(state["model"]["plant"]["state"]["v"].as_f64().unwrap() > 0.0);
    // The unedited bytes restore.
    let b = fmi().instantiate("b");
    b.initialize(0.0);
    let restored = b
        .deserialize(&serde_json::to_vec(&state).unwrap())
        .unwrap_or_else(|_| panic!("{}", b.last_error()));
    assert_eq!(b.set_fmu_state(&restored), OK);
    assert_eq!(
        b.get_reals(&[vr("y"), vr("v")]),
        a.get_reals(&[vr("y"), vr("v")])
    );

    let c = moving("c");
    // ts = 0 everywhere: initialization refuses it, and the next step would never end.
    let zero_ts = edited(&state, |s| {
        s["model"]["params"]["ts"] = 0.0.into();
        s["model"]["plant"]["ts"] = 0.0.into();
    });
    assert_refused(
        &c,
        &zero_ts,
        "the state is refused, the instance is unchanged: invalid parameter `ts` = 0: must be \
         finite and > 0",
    );
    // Only the built plant's ts changed: not what the parameters give.
    let plant_ts = edited(&state, |s| s["model"]["plant"]["ts"] = 0.0.into());
    assert_refused(
        &c,
        &plant_ts,
        "plant.ts is not what the state's parameters give",
    );
    // A negative mass in both.
    let mass = edited(&state, |s| {
        s["model"]["params"]["m"] = (-1.0).into();
        s["model"]["plant"]["params"]["mass"] = (-1.0).into();
    });
    assert_refused(&c, &mass, "-1");
    // No substeps.
    let substeps = edited(&state, |s| {
        s["model"]["params"]["substeps"] = 0.into();
        s["model"]["plant"]["config"]["substeps"] = 0.into();
    });
    assert_refused(&c, &substeps, "substeps");
    // A precomputed force bound that does not match the parameters.
    let bound = edited(&state, |s| s["model"]["plant"]["force_bound"] = 0.0.into());
    assert_refused(&c, &bound, "plant.force_bound");
    // A sliding direction against the velocity.
    let dir = edited(&state, |s| s["model"]["plant"]["dir"] = (-1.0).into());
    assert_refused(&c, &dir, "plant.dir");
    // NaN has no JSON form (null), nor has a number out of range.
    let nan = edited(&state, |s| s["model"]["plant"]["state"]["y"] = Value::Null);
    assert_refused(&c, &nan, "not a serialized state of this FMU");
    let text = String::from_utf8(serde_json::to_vec(&state).unwrap()).unwrap();
    let time = format!("\"time\":{}", state["time"]);
    assert!(text.contains(&time), "{text}");
    let huge = text.replacen(&time, "\"time\":1e999", 1);
    assert_refused(&c, huge.as_bytes(), "not a serialized state of this FMU");
}

#[test]
fn set_fmu_state_refuses_a_state_that_diverged() {
    let inst = fmi().instantiate("diverged");
    inst.initialize(0.0);
    let sound = inst.get_fmu_state();
    assert_eq!(inst.set_real(&[(vr("u"), f64::MAX)]), OK);
    let mut t = 0.0;
    while inst.step(t, 1.0) == OK {
        t += 1.0;
        assert!(t < 100.0, "the plant never diverged");
    }
    assert!(inst.last_error().contains("the state diverged"));
    // The diverged state may be taken, but restoring it is refused.
    let broken = inst.get_fmu_state();
    assert_eq!(inst.set_fmu_state(&broken), ERROR);
    let msg = inst.last_error();
    assert!(
        msg.starts_with("fmi2SetFMUstate: the state is refused, the instance is unchanged: ")
            && msg.contains("is not finite"),
        "{msg}"
    );
    // The sound state taken before still restores the instance out of Error.
    assert_eq!(inst.set_fmu_state(&sound), OK);
    assert_eq!(inst.set_real(&[(vr("u"), 80.0)]), OK);
    assert_eq!(inst.step(0.0, TS), OK);
    assert!(inst.get_real(vr("y")).is_finite());
}
