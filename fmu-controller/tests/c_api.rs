//! PgnnController through its exported C functions, what is specific to this model, in
//! closed loop with the in-process plant: the whole-sample step rule, bad model files and
//! mode names with logged reasons and the state they leave, FMU states with dither, and
//! bit-for-bit equality with the in-process closed loop. The generic C contract (rejected
//! calls, threads, FMU states, ...) is `tests/conformance.rs`.

mod common;

use std::path::Path;
use std::sync::OnceLock;

use common::{fmi, guid, item, items, vr};
use fmi2_testkit::{Fmi2Status, Instance, file_uri};
use fmu_controller::PgnnController;

use pgnn_models::FeedforwardModel;
use pgnn_physics::closed_loop::{ClosedLoop, Reference};
use pgnn_physics::feedback::FeedbackController;
use pgnn_physics::params::{PlantParams, TS};
use pgnn_physics::plant::Plant;
use pgnn_physics::trajectory::{BackAndForth, Preset};
use tempfile::TempDir;

const OK: Fmi2Status = Fmi2Status::OK;
const ERROR: Fmi2Status = Fmi2Status::ERROR;

/// The default baseline models (identified once per test binary).
fn baselines() -> &'static [FeedforwardModel] {
    static MODELS: OnceLock<Vec<FeedforwardModel>> = OnceLock::new();
    MODELS.get_or_init(pgnn_models::default_baselines)
}

fn baseline(kind: &str) -> &'static FeedforwardModel {
    baselines()
        .iter()
        .find(|m| m.kind().name() == kind)
        .unwrap()
}

/// A resources folder with `<kind>.json` of every baseline and the friction compensator
/// as the shipped model, as `cargo xtask fmu` packages it.
fn resources() -> TempDir {
    let dir = tempfile::tempdir().unwrap();
    for m in baselines() {
        std::fs::write(dir.path().join(format!("{}.json", m.kind())), m.to_json()).unwrap();
    }
    std::fs::write(
        dir.path().join(pgnn_models::DEFAULT_FILE),
        baseline("friction").to_json(),
    )
    .unwrap();
    dir
}

fn instance_in(name: &str, dir: &Path) -> Instance<'static> {
    fmi().instantiate_in(name, &file_uri(dir))
}

fn initialized(name: &str, dir: &Path) -> Instance<'static> {
    let inst = instance_in(name, dir);
    inst.initialize(0.0);
    inst
}

/// The outputs of one sample, as bits: u, u_ff, u_fb, r, e, dither, and the plant's y.
type Sample = [u64; 7];

/// Runs the controller instance against `plant` from sample `k0` for `n` samples.
fn closed_loop(inst: &Instance<'_>, plant: &mut Plant, k0: usize, n: usize) -> Vec<Sample> {
    let outs = ["u", "u_ff", "u_fb", "r", "e", "dither"].map(vr);
    (k0..k0 + n)
        .map(|k| {
            let y = plant.y();
            assert_eq!(inst.set_real(&[(vr("y"), y)]), OK);
            let o = inst.get_reals(&outs);
            assert_eq!(
                inst.step(k as f64 * TS, TS),
                OK,
                "k = {k}: {:?}",
                inst.messages()
            );
            plant.step(o[0]);
            let b = |x: f64| x.to_bits();
            [b(o[0]), b(o[1]), b(o[2]), b(o[3]), b(o[4]), b(o[5]), b(y)]
        })
        .collect()
}

fn nominal_plant() -> Plant {
    Plant::nominal(PlantParams::default()).unwrap()
}

/// After a rejected call the instance still gives exactly what a fresh one gives.
fn assert_behaves_like_fresh(inst: &Instance<'_>, dir: &Path) {
    let fresh = initialized("fresh", dir);
    assert_eq!(
        closed_loop(inst, &mut nominal_plant(), 0, 2000),
        closed_loop(&fresh, &mut nominal_plant(), 0, 2000)
    );
}

/// Exits initialization expecting a model error with `reason`; then Error state, and
/// fmi2Reset brings the instance back.
fn assert_init_fails(inst: &Instance<'_>, reason: &str) {
    assert_eq!(inst.setup(0.0), OK);
    assert_eq!(inst.enter_initialization_mode(), OK);
    assert_eq!(inst.exit_initialization_mode(), ERROR);
    let e = inst.last_error();
    assert!(
        e.starts_with("fmi2ExitInitializationMode: ") && e.contains(reason),
        "{e}\nexpected: {reason}"
    );
    assert_eq!(inst.step(0.0, TS), ERROR);
    assert_eq!(
        inst.last_error(),
        "fmi2DoStep: illegal call sequence: not allowed in state Error"
    );
    assert_eq!(inst.reset(), OK);
}

#[test]
fn missing_malformed_and_wrong_kind_model_files_fail_initialization_naming_the_file() {
    let empty = tempfile::tempdir().unwrap();
    let path = empty.path().join("friction.json");
    let inst = instance_in("missing", empty.path());
    assert_eq!(inst.set_integer(&items(&[("feedforward", "friction")])), OK);
    assert_init_fails(
        &inst,
        &format!(
            "feedforward `friction` needs a model file: this FMU does not ship one ({} does not exist); \
             set `model_file` to a model made by `pgnn train --kind friction`",
            path.display()
        ),
    );

    std::fs::write(&path, "{\"kind\": \"friction\", \"m\": ").unwrap();
    assert_eq!(inst.set_integer(&items(&[("feedforward", "friction")])), OK);
    assert_init_fails(
        &inst,
        &format!("malformed feedforward model file {}", path.display()),
    );

    std::fs::write(&path, baseline("mass").to_json()).unwrap();
    assert_eq!(inst.set_integer(&items(&[("feedforward", "friction")])), OK);
    assert_init_fails(
        &inst,
        &format!(
            "the model file {} holds a `mass` feedforward, but `friction` was asked for",
            path.display()
        ),
    );

    // After the reset, a good file given by `model_file` makes the same instance work.
    let good = resources();
    let file = good.path().join("friction.json");
    assert_eq!(
        inst.set_string(&[(vr("model_file"), file.to_str().unwrap())]),
        OK
    );
    inst.initialize(0.0);
    assert_behaves_like_fresh(&inst, good.path());

    // No resources folder at all, and a model file that does not exist.
    let nores = fmi().try_instantiate("nores", &guid(), None).unwrap();
    assert_init_fails(&nores, "no resources folder is known");
    let gone = good.path().join("gone.json");
    assert_eq!(
        nores.set_string(&[(vr("model_file"), gone.to_str().unwrap())]),
        OK
    );
    assert_init_fails(
        &nores,
        &format!("cannot read the feedforward model file {}", gone.display()),
    );
}

#[test]
fn feedforward_and_trajectory_are_enumerations_refusing_other_values_at_set() {
    let dir = resources();
    let inst = instance_in("names", dir.path());
    for (name, ty, n) in [
        ("feedforward", "Feedforward", 8),
        ("trajectory", "Trajectory", 5),
    ] {
        for value in [0, n + 1, -1] {
            assert_eq!(inst.set_integer(&[(vr(name), value)]), ERROR);
            let e = inst.last_error();
            assert!(
                e.starts_with(&format!(
                    "fmi2SetInteger: variable \"{name}\": value {value} is not an item of {ty}: 1 = "
                )),
                "{e}"
            );
        }
    }
    // The names are no longer Strings.
    assert_eq!(inst.set_string(&[(vr("model_file"), "")]), OK);
    assert_eq!(inst.setup(0.0), OK);
    assert_eq!(inst.enter_initialization_mode(), OK);
    assert_eq!(
        inst.get_integer(vr("feedforward")),
        item("feedforward", "default")
    );
    assert_eq!(
        inst.get_integer(vr("trajectory")),
        item("trajectory", "nominal")
    );
    assert_eq!(inst.exit_initialization_mode(), OK);
    assert_behaves_like_fresh(&inst, dir.path());
}

/// The item names are the strings the controller accepted as Strings before, in the order
/// of `pgnn_models::FeedforwardKind` and of `fmu_controller::Trajectory`, whose values
/// they are.
#[test]
fn enumeration_items_are_the_kinds_and_trajectories() {
    use pgnn_models::FeedforwardKind;
    let kinds = [
        "default", "none", "mass", "friction", "ideal", "nnarx", "pgnn1", "pgnn2",
    ];
    for (i, kind) in kinds.iter().enumerate() {
        assert_eq!(item("feedforward", kind), i as i32 + 1);
        let parsed: FeedforwardKind = kind.parse().unwrap();
        assert_eq!(parsed.value(), i as i32 + 1);
    }
    for (i, name) in ["nominal", "fast", "slow", "custom", "external"]
        .iter()
        .enumerate()
    {
        assert_eq!(item("trajectory", name), i as i32 + 1);
        let parsed: fmu_controller::Trajectory = name.parse().unwrap();
        assert_eq!(parsed.value(), i as i32 + 1);
    }
    let ty = |name: &str| {
        let v = <PgnnController as fmu_export::Variables>::VARIABLES
            .iter()
            .find(|v| v.name == name)
            .unwrap();
        match v.kind {
            fmu_export::VarKind::Enumeration { declared_type, .. } => declared_type.items.len(),
            _ => panic!("{name}"),
        }
    };
    assert_eq!(ty("feedforward"), FeedforwardKind::ALL.len());
    assert_eq!(ty("trajectory"), 5);
}

fn dithered(inst: &Instance<'_>) {
    assert_eq!(
        inst.set_real(&[(vr("dither_std"), 80.0), (vr("dither_hold"), 0.01)]),
        OK
    );
    assert_eq!(inst.set_integer(&[(vr("dither_seed"), 7)]), OK);
}

#[test]
fn restoring_a_saved_state_with_dither_reproduces_the_outputs_bit_for_bit() {
    let dir = resources();
    let inst = instance_in("state", dir.path());
    dithered(&inst);
    inst.initialize(0.0);
    let mut plant = nominal_plant();
    // Mid-way through a dither hold period (100 samples), so the hold counter and the
    // generator state both matter.
    closed_loop(&inst, &mut plant, 0, 3050);
    let saved = inst.get_fmu_state();
    let saved_plant = plant.clone();
    let first = closed_loop(&inst, &mut plant, 3050, 3000);
    assert!(
        first.iter().any(|s| f64::from_bits(s[5]) != 0.0),
        "dither is on"
    );
    let dithers: std::collections::BTreeSet<u64> = first.iter().map(|s| s[5]).collect();
    assert!(dithers.len() >= 30, "the dither changes every hold period");

    assert_eq!(inst.set_fmu_state(&saved), OK);
    assert_eq!(
        closed_loop(&inst, &mut saved_plant.clone(), 3050, 3000),
        first
    );

    // Serialized, and restored into another instance configured differently.
    let bytes = inst.serialize(&saved).unwrap();
    let other = initialized("other", dir.path());
    closed_loop(&other, &mut nominal_plant(), 0, 10);
    let restored = other.deserialize(&bytes).unwrap();
    assert_eq!(other.set_fmu_state(&restored), OK);
    assert_eq!(other.get_real(vr("dither_std")), 80.0);
    assert_eq!(
        closed_loop(&other, &mut saved_plant.clone(), 3050, 3000),
        first
    );
}

#[test]
fn the_c_api_loop_equals_the_in_process_closed_loop_bit_for_bit() {
    let dir = resources();
    let model = baseline("friction").clone();
    let reference = Reference::cycles(BackAndForth::preset(Preset::Nominal, TS), 1);
    let n = reference.len() + 500;
    let mut in_process = ClosedLoop::new(
        nominal_plant(),
        FeedbackController::pid(TS),
        model,
        reference,
    )
    .with_force_limit(1e6);
    let expected: Vec<Sample> = (0..n)
        .map(|_| {
            let s = in_process.step();
            let b = |x: f64| x.to_bits();
            [
                b(s.u),
                b(s.u_ff),
                b(s.u_fb),
                b(s.r),
                b(s.e),
                b(s.dither),
                b(s.y),
            ]
        })
        .collect();
    let inst = initialized("equal", dir.path());
    let got = closed_loop(&inst, &mut nominal_plant(), 0, n);
    for (k, (g, e)) in got.iter().zip(&expected).enumerate() {
        assert_eq!(g, e, "sample {k}");
    }
    let max_r = expected
        .iter()
        .map(|s| f64::from_bits(s[3]).abs())
        .fold(0.0, f64::max);
    assert!(max_r > 0.01, "the reference moves: {max_r}");
}
