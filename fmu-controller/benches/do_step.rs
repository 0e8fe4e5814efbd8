//! `fmi2DoStep` of PgnnController through its C interface, in steps per second, beside the
//! same controller stepped in process in the same run:
//! `cargo bench -p fmu-controller --bench do_step`.
//!
//! Each figure is the best of several runs of `N` steps on a fresh instance. "C API" is a
//! full communication step as an importer does it (set the measurement, get the force,
//! fmi2DoStep, one value per call); "in process" is `Controller::output` + `advance` with
//! the same measurements (those of the in-process closed loop).

use std::hint::black_box;

use fmi2_testkit::timing::{best, report};
use fmi2_testkit::{FMI2_TRUE, Fmi, Fmi2Status, cdylib, file_uri};
use fmu_controller::PgnnController;

use pgnn_models::FeedforwardModel;
use pgnn_physics::closed_loop::{ClosedLoop, Reference};
use pgnn_physics::controller::Controller;
use pgnn_physics::feedback::FeedbackController;
use pgnn_physics::feedforward::FrictionCompensator;
use pgnn_physics::params::{PlantParams, TS};
use pgnn_physics::plant::Plant;
use pgnn_physics::trajectory::{BackAndForth, Preset};

const N: usize = 200_000;
const RUNS: usize = 7;

fn vr(name: &str) -> u32 {
    <PgnnController as fmu_export::Variables>::VARIABLES
        .iter()
        .find(|v| v.name == name)
        .unwrap()
        .value_reference
}

fn main() {
    // `cargo bench` passes `--bench`; `cargo test --benches` passes nothing to run.
    if std::env::args().any(|a| a == "--list") {
        return;
    }
    println!(
        "fmi2DoStep through the C API vs in process, {N} steps of ts = {TS} s, best of {RUNS}"
    );
    let model = FeedforwardModel::Friction(FrictionCompensator {
        m: 19.97,
        fv: 41.2,
        fc: 8.72,
        ts: TS,
    });
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("friction.json"), model.to_json()).unwrap();
    std::fs::write(dir.path().join(pgnn_models::DEFAULT_FILE), model.to_json()).unwrap();
    let fmi = Fmi::load(
        &cdylib("fmu_controller", "fmu-controller"),
        fmu_export::guid::<PgnnController>(),
    )
    .unwrap()
    .with_resources(file_uri(dir.path()));
    let reference = || Reference::cycles(BackAndForth::preset(Preset::Nominal, TS), 1);
    // The measurements a plant would give: the in-process closed loop's.
    let mut loop_ = ClosedLoop::new(
        Plant::nominal(PlantParams::default()).unwrap(),
        FeedbackController::pid(TS),
        model.clone(),
        reference(),
    );
    let ys: Vec<f64> = (0..N).map(|_| loop_.step().y).collect();
    let (vy, vu) = (vr("y"), vr("u"));
    let c_api = best(
        RUNS,
        || {
            let inst = fmi.instantiate("bench");
            inst.initialize(0.0);
            inst
        },
        |inst| {
            for (k, y) in ys.iter().enumerate() {
                let mut out = 0.0;
                // SAFETY: a live instance, one value each.
                unsafe {
                    assert_eq!((fmi.set_real)(inst.c, &vy, 1, y), Fmi2Status::OK);
                    assert_eq!((fmi.get_real)(inst.c, &vu, 1, &mut out), Fmi2Status::OK);
                    assert_eq!(
                        (fmi.do_step)(inst.c, k as f64 * TS, TS, FMI2_TRUE),
                        Fmi2Status::OK
                    );
                }
                black_box(out);
            }
        },
    );
    let in_process = best(
        RUNS,
        || {
            let c =
                Controller::new(FeedbackController::pid(TS), model.clone()).with_force_limit(1e6);
            (c, reference())
        },
        |(mut c, r)| {
            for (k, y) in ys.iter().enumerate() {
                let w = r.window(k as i64);
                let out = c.output(&w, *y);
                c.advance(&out);
                black_box(out.u);
            }
        },
    );
    report("PgnnController", N, c_api, in_process);
}
