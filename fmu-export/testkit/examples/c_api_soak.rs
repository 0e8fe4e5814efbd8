//! Soak of both FMUs through the C API, for valgrind: load each cdylib, instantiate, set
//! parameters, initialize, step 10,000 times (with FMU states saved, serialized and
//! restored along the way, and a rejected call), terminate, free, unload.
//!
//! `c_api_soak [plant|controller|both] [steps]`; the cdylibs are found next to this
//! executable (cargo builds them for the dev-dependencies). The controller reads a
//! friction model file from a temporary resources folder.

use fmi2_testkit::{Fmi, Fmi2Status, Instance, cdylib, file_uri};
use fmu_export::Model;
use pgnn_models::FeedforwardModel;
use pgnn_physics::feedforward::FrictionCompensator;
use pgnn_physics::params::TS;

fn vr<M: Model>(name: &str) -> u32 {
    M::INFO
        .variables
        .iter()
        .find(|v| v.name == name)
        .unwrap_or_else(|| panic!("no variable {name}"))
        .value_reference
}

fn check(inst: &Instance<'_>, status: Fmi2Status, what: &str) {
    assert_eq!(status, Fmi2Status::OK, "{what}: {:?}", inst.messages());
}

/// The common part: states and a rejected call midway, terminate at the end.
fn soak(inst: &Instance<'_>, steps: usize, mut step: impl FnMut(usize)) {
    for k in 0..steps {
        if k == steps / 2 {
            let state = inst.get_fmu_state();
            let bytes = inst.serialize(&state).unwrap();
            let restored = inst.deserialize(&bytes).unwrap();
            check(inst, inst.set_fmu_state(&restored), "fmi2SetFMUstate");
            assert_eq!(inst.set_real(&[(9999, 1.0)]), Fmi2Status::ERROR);
            inst.clear_messages();
        }
        step(k);
    }
    check(inst, inst.terminate(), "fmi2Terminate");
}

fn plant(steps: usize) -> f64 {
    type P = fmu_plant::ClmPlant;
    let fmi = Fmi::load(&cdylib("fmu_plant", "fmu-plant"), fmu_export::guid::<P>()).unwrap();
    let inst = fmi.instantiate("soak-plant");
    check(&inst, inst.set_real(&[(vr::<P>("m"), 20.0)]), "fmi2SetReal");
    inst.initialize(0.0);
    let (u, y) = (vr::<P>("u"), vr::<P>("y"));
    soak(&inst, steps, |k| {
        let force = 40.0 * (k as f64 * 1e-3).sin();
        check(&inst, inst.set_real(&[(u, force)]), "fmi2SetReal");
        check(&inst, inst.step(k as f64 * TS, TS), "fmi2DoStep");
    });
    inst.get_real(y)
}

fn controller(steps: usize) -> f64 {
    type C = fmu_controller::PgnnController;
    let dir = tempfile::tempdir().unwrap();
    let model = FeedforwardModel::Friction(FrictionCompensator {
        m: 19.97,
        fv: 41.2,
        fc: 8.72,
        ts: TS,
    });
    std::fs::write(dir.path().join("friction.json"), model.to_json()).unwrap();
    std::fs::write(dir.path().join(pgnn_models::DEFAULT_FILE), model.to_json()).unwrap();
    let fmi = Fmi::load(
        &cdylib("fmu_controller", "fmu-controller"),
        fmu_export::guid::<C>(),
    )
    .unwrap()
    .with_resources(file_uri(dir.path()));
    let inst = fmi.instantiate("soak-controller");
    check(
        &inst,
        inst.set_string(&[(vr::<C>("trajectory"), "fast")]),
        "fmi2SetString",
    );
    check(
        &inst,
        inst.set_real(&[(vr::<C>("dither_std"), 10.0)]),
        "fmi2SetReal",
    );
    inst.initialize(0.0);
    let (y, u) = (vr::<C>("y"), vr::<C>("u"));
    let mut last = 0.0;
    soak(&inst, steps, |k| {
        // A crude plant stand-in: the controller only needs some y.
        check(&inst, inst.set_real(&[(y, last * 1e-6)]), "fmi2SetReal");
        last = inst.get_real(u);
        check(&inst, inst.step(k as f64 * TS, TS), "fmi2DoStep");
    });
    last
}

fn main() {
    let mut args = std::env::args().skip(1);
    let which = args.next().unwrap_or_else(|| "both".into());
    let steps: usize = args.next().map_or(10_000, |s| s.parse().expect("steps"));
    if matches!(which.as_str(), "plant" | "both") {
        println!("ClmPlant: {steps} steps, y = {}", plant(steps));
    }
    if matches!(which.as_str(), "controller" | "both") {
        println!("PgnnController: {steps} steps, u = {}", controller(steps));
    }
}
