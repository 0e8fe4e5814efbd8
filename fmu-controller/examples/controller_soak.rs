//! Soak of PgnnController through the C API, for valgrind (`tests/valgrind.rs`): load the
//! cdylib, instantiate, set parameters, initialize (reading a friction model file from a
//! temporary resources folder), step (with FMU states and a rejected call halfway),
//! terminate, free, unload.
//!
//! `controller_soak [steps]` (default 10,000); the cdylib is found next to this executable.

use fmi2_testkit::soak::{check, soak};
use fmi2_testkit::{Fmi, cdylib, file_uri};
use fmu_controller::PgnnController;

use pgnn_models::FeedforwardModel;
use pgnn_physics::feedforward::FrictionCompensator;
use pgnn_physics::params::TS;

fn vr(name: &str) -> u32 {
    <PgnnController as fmu_export::Variables>::VARIABLES
        .iter()
        .find(|v| v.name == name)
        .unwrap_or_else(|| panic!("no variable {name}"))
        .value_reference
}

fn trajectory_item(name: &str) -> i32 {
    name.parse::<fmu_controller::Trajectory>()
        .expect("a trajectory")
        .value()
}

fn main() {
    let steps: usize = std::env::args()
        .nth(1)
        .map_or(10_000, |s| s.parse().expect("steps"));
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
        fmu_export::guid::<PgnnController>(),
    )
    .unwrap()
    .with_resources(file_uri(dir.path()));
    let inst = fmi.instantiate("soak-controller");
    check(
        &inst,
        inst.set_integer(&[(vr("trajectory"), trajectory_item("fast"))]),
        "fmi2SetInteger",
    );
    check(
        &inst,
        inst.set_real(&[(vr("dither_std"), 10.0)]),
        "fmi2SetReal",
    );
    inst.initialize(0.0);
    let (y, u) = (vr("y"), vr("u"));
    let mut last = 0.0;
    soak(&inst, steps, |k| {
        // A crude plant stand-in: the controller only needs some y.
        check(&inst, inst.set_real(&[(y, last * 1e-6)]), "fmi2SetReal");
        last = inst.get_real(u);
        check(&inst, inst.step(k as f64 * TS, TS), "fmi2DoStep");
    });
    println!("PgnnController: {steps} steps, u = {last}");
}
