//! `fmi2DoStep` through the C interface of each FMU, in steps per second, beside the same
//! model stepped in process in the same run: `cargo bench -p fmi2-testkit --bench do_step`.
//!
//! Each figure is the best of several runs of `N` steps on a fresh instance. "C API" is a
//! full communication step as an importer does it (set the input, fmi2DoStep, get the
//! output, one value per call); "in process" steps the same model with the same inputs
//! directly (`Plant::step`; `Controller::output` + `advance`).

use std::hint::black_box;
use std::time::{Duration, Instant};

use fmi2_testkit::{FMI2_TRUE, Fmi, Fmi2Status, Instance, cdylib, file_uri};
use fmu_export::Model;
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

fn vr<M: Model>(name: &str) -> u32 {
    M::INFO
        .variables
        .iter()
        .find(|v| v.name == name)
        .unwrap()
        .value_reference
}

/// Best of [`RUNS`]: `prepare` (untimed) then `run` (timed).
fn best<S>(mut prepare: impl FnMut() -> S, mut run: impl FnMut(S)) -> Duration {
    (0..RUNS)
        .map(|_| {
            let s = prepare();
            let t = Instant::now();
            run(s);
            t.elapsed()
        })
        .min()
        .unwrap()
}

fn rate(d: Duration) -> f64 {
    N as f64 / d.as_secs_f64()
}

fn report(fmu: &str, c_api: Duration, in_process: Duration) {
    let (c, p) = (rate(c_api), rate(in_process));
    println!(
        "{fmu:<15} C API {:>6.2} M steps/s | in process {:>6.2} M steps/s | ratio in process / C API {:.2} | C API overhead {:.0} ns/step",
        c / 1e6,
        p / 1e6,
        p / c,
        (1.0 / c - 1.0 / p) * 1e9
    );
}

/// A force sequence for the plant: slow sine plus steps.
fn force(k: usize) -> f64 {
    60.0 * (k as f64 * 1e-3).sin() + if (k / 700) % 2 == 0 { 15.0 } else { -15.0 }
}

fn initialized<'a>(fmi: &'a Fmi, name: &str) -> Instance<'a> {
    let inst = fmi.instantiate(name);
    inst.initialize(0.0);
    inst
}

fn plant() {
    type P = fmu_plant::ClmPlant;
    let fmi = Fmi::load(&cdylib("fmu_plant", "fmu-plant"), fmu_export::guid::<P>()).unwrap();
    let (u, y) = (vr::<P>("u"), vr::<P>("y"));
    let forces: Vec<f64> = (0..N).map(force).collect();
    let c_api = best(
        || initialized(&fmi, "bench"),
        |inst| {
            for (k, f) in forces.iter().enumerate() {
                let mut out = 0.0;
                // SAFETY: a live instance, one value each.
                unsafe {
                    assert_eq!((fmi.set_real)(inst.c, &u, 1, f), Fmi2Status::OK);
                    assert_eq!(
                        (fmi.do_step)(inst.c, k as f64 * TS, TS, FMI2_TRUE),
                        Fmi2Status::OK
                    );
                    assert_eq!((fmi.get_real)(inst.c, &y, 1, &mut out), Fmi2Status::OK);
                }
                black_box(out);
            }
        },
    );
    let in_process = best(
        || Plant::nominal(PlantParams::default()).unwrap(),
        |mut p| {
            for f in &forces {
                p.step(*f);
                black_box(p.y());
            }
        },
    );
    report("ClmPlant", c_api, in_process);
}

fn controller() {
    type C = fmu_controller::PgnnController;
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
        fmu_export::guid::<C>(),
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
    let (vy, vu) = (vr::<C>("y"), vr::<C>("u"));
    let c_api = best(
        || initialized(&fmi, "bench"),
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
    report("PgnnController", c_api, in_process);
}

fn main() {
    // `cargo bench` passes `--bench`; `cargo test --benches` passes nothing to run.
    if std::env::args().any(|a| a == "--list") {
        return;
    }
    println!(
        "fmi2DoStep through the C API vs in process, {N} steps of ts = {TS} s, best of {RUNS}"
    );
    plant();
    controller();
}
