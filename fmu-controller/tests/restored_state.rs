//! Restored FMU states are checked again (docs/hostile_input.md): bytes given to
//! `fmi2DeSerializeFMUstate` whose parameters `fmi2ExitInitializationMode` would refuse
//! (ts = 0, which looped forever in the next step), whose built controller, reference or
//! feedforward model is not what the parameters give or does not hold together (a network
//! whose sizes do not match), or whose running state stepping cannot reach, are refused
//! with `fmi2Error` and the reason, and the instance goes on unchanged.

use fmi2_testkit::{Fmi2Status, Instance, file_uri};
use fmu_controller::PgnnController;
use pgnn_models::{FeedforwardModel, LearnedModel, TrainingRecord};
use pgnn_network::{Activation, Kind, MinMax, Network};
use pgnn_physics::params::TS;
use serde_json::Value;
use std::path::Path;

mod common;
use common::{fmi, items, vr};

const OK: Fmi2Status = Fmi2Status::OK;
const ERROR: Fmi2Status = Fmi2Status::ERROR;

/// A small PGNN-I model at the default sample time.
fn pgnn1() -> FeedforwardModel {
    let layout = Kind::Pgnn1.layout(2);
    let network = Network {
        kind: Kind::Pgnn1,
        activation: Activation::Tanh,
        hidden: 2,
        input_norm: MinMax {
            min: vec![-1.0; layout.inputs],
            max: vec![1.0; layout.inputs],
        },
        output_norm: MinMax {
            min: vec![-100.0],
            max: vec![100.0],
        },
        ts: TS,
        params: (0..layout.len()).map(|i| 0.01 * i as f64).collect(),
    };
    let record = TrainingRecord {
        data_hash: "00".into(),
        seed: 1,
        restarts: 1,
        restart: 0,
        epochs: 3,
        termination: "max epochs".into(),
        train_mse: 1.0,
        validation_mse: 1.5,
        test_mse: 2.0,
        guard_passed: true,
        ..TrainingRecord::set_by_hand()
    };
    FeedforwardModel::learned(LearnedModel::new(network, record))
}

/// A dithered PGNN-I controller on the nominal trajectory, run 250 samples.
fn running(name: &str, dir: &Path) -> Instance<'static> {
    let inst = fmi()
        .try_instantiate_logging(
            name,
            &fmu_export::guid::<PgnnController>(),
            Some(&file_uri(dir)),
            true,
        )
        .unwrap();
    assert_eq!(inst.set_integer(&items(&[("feedforward", "pgnn1")])), OK);
    assert_eq!(
        inst.set_real(&[(vr("dither_std"), 80.0), (vr("dither_hold"), 0.01)]),
        OK
    );
    inst.initialize(0.0);
    for k in 0..250 {
        assert_eq!(inst.set_real(&[(vr("y"), 1e-6 * k as f64)]), OK);
        assert_eq!(inst.step(k as f64 * TS, TS), OK);
    }
    inst
}

fn outputs(inst: &Instance<'_>) -> Vec<f64> {
    inst.get_reals(&[vr("u"), vr("u_ff"), vr("u_fb"), vr("r"), vr("dither")])
}

/// Deserializing `bytes` into `inst` is refused naming `reason`, the instance
/// unchanged.
fn assert_refused(inst: &Instance<'_>, bytes: &[u8], reason: &str) {
    inst.assert_state_refused(bytes, reason, TS, outputs);
}

/// The running part of a serialized state.
fn run(s: &mut Value) -> &mut Value {
    &mut s["model"]["running"]
}

/// The learned network of a serialized state.
fn network(s: &mut Value) -> &mut Value {
    &mut run(s)["controller"]["feedforward"]["model"]["network"]
}

fn edited(state: &Value, edit: impl FnOnce(&mut Value)) -> Vec<u8> {
    let mut s = state.clone();
    edit(&mut s);
    serde_json::to_vec(&s).unwrap()
}

#[test]
fn a_sound_state_is_accepted_and_its_edits_are_refused_naming_the_reason() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("pgnn1.json"), pgnn1().to_json()).unwrap();
    let a = running("a", dir.path());
    let saved = a.get_fmu_state();
    let bytes = a.serialize(&saved).unwrap();
    let state: Value = serde_json::from_slice(&bytes).unwrap();
    // The unedited bytes restore into another instance.
    let b = running("b", dir.path());
    let restored = b
        .deserialize(&bytes)
        .unwrap_or_else(|_| panic!("{}", b.last_error()));
    assert_eq!(b.set_fmu_state(&restored), OK);
    assert_eq!(outputs(&b), outputs(&a));

    let c = running("c", dir.path());
    let zero_ts = edited(&state, |s| s["model"]["params"]["ts"] = 0.0.into());
    assert_refused(
        &c,
        &zero_ts,
        "fmi2DeSerializeFMUstate: the state is refused, the instance is unchanged: invalid \
         parameter `ts` = 0: must be > 0",
    );
    let fb_gain = edited(&state, |s| s["model"]["params"]["fb_gain"] = (-1.0).into());
    assert_refused(&c, &fb_gain, "-1");
    let trajectory = edited(&state, |s| {
        s["model"]["params"]["trajectory"] = "bogus".into()
    });
    // The choices are enums: another name is no state of this FMU.
    assert_refused(
        &c,
        &trajectory,
        "unknown variant `bogus`, expected one of `nominal`, `fast`, `slow`, `custom`, `external`",
    );

    // Built parts that are not what the parameters give.
    let d = edited(&state, |s| {
        run(s)["controller"]["feedback"]["sys"]["d"] = 0.0.into()
    });
    assert_refused(
        &c,
        &d,
        "controller.feedback.sys.d is not what the state's parameters give",
    );
    let limit = edited(&state, |s| run(s)["controller"]["force_limit"] = 1.0.into());
    assert_refused(&c, &limit, "controller.force_limit is not");
    let hold = edited(&state, |s| {
        run(s)["controller"]["dither"]["hold"] = 0.into()
    });
    assert_refused(&c, &hold, "controller.dither.hold is not");
    let left = edited(&state, |s| {
        run(s)["controller"]["dither"]["left"] = 0.into()
    });
    assert_refused(
        &c,
        &left,
        "the dither's hold counter or value is out of range",
    );
    let reference = edited(&state, |s| {
        run(s)["reference"]["Internal"][0]["Cycles"]["cycle"]["motion"]["ts"] = 0.0.into()
    });
    assert_refused(
        &c,
        &reference,
        "the reference is not the one the trajectory parameters give",
    );

    // A feedforward model the loader would refuse.
    let params = edited(&state, |s| {
        network(s)["params"].as_array_mut().unwrap().pop();
    });
    let needs = Kind::Pgnn1.layout(2).len();
    assert_refused(
        &c,
        &params,
        &format!(
            "the feedforward model: pgnn1 network with 2 hidden neurons needs {needs} parameters, got {}",
            needs - 1
        ),
    );
    let hidden = edited(&state, |s| network(s)["hidden"] = (1_u64 << 62).into());
    assert_refused(
        &c,
        &hidden,
        "hidden neurons, more than the 4096 a model file may have",
    );
    let ts = edited(&state, |s| network(s)["ts"] = 2e-4.into());
    assert_refused(
        &c,
        &ts,
        "a feedforward made for ts = 0.0002 s, the controller runs at ts = 0.0001 s",
    );
    let kind = edited(&state, |s| {
        s["model"]["params"]["feedforward"] = "mass".into()
    });
    assert_refused(&c, &kind, "a `pgnn1` feedforward, but `mass` was asked for");

    // A running state stepping cannot reach.
    let k = edited(&state, |s| run(s)["k"] = (-1).into());
    assert_refused(&c, &k, "the sample index k = -1 is not in 0..=2^53");
    let k = edited(&state, |s| run(s)["k"] = i64::MAX.into());
    assert_refused(
        &c,
        &k,
        "the sample index k = 9223372036854775807 is not in 0..=2^53",
    );
    let offset = edited(&state, |s| run(s)["offset"] = 0.5.into());
    assert_refused(&c, &offset, "the offset 0.5 is not in (-1, 0] samples");
}

#[test]
fn a_state_before_initialization_is_checked_for_its_choices_only() {
    let inst = fmi().instantiate("before");
    // ts = 0 is legal until initialization ends, which refuses it.
    assert_eq!(inst.set_real(&[(vr("ts"), 0.0)]), OK);
    let saved = inst.get_fmu_state();
    let bytes = inst.serialize(&saved).unwrap();
    let restored = inst.deserialize(&bytes).unwrap();
    assert_eq!(inst.set_fmu_state(&restored), OK);
    let state: Value = serde_json::from_slice(&bytes).unwrap();
    assert_eq!(state["model"]["params"]["ts"], 0.0);
    let bogus = edited(&state, |s| {
        s["model"]["params"]["feedforward"] = "bogus".into()
    });
    assert_eq!(inst.deserialize(&bogus).err(), Some(ERROR));
    assert!(
        inst.last_error()
            .contains("unknown variant `bogus`, expected one of `default`, `none`"),
        "{}",
        inst.last_error()
    );
}
