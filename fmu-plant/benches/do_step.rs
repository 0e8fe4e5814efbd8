//! `fmi2DoStep` of ClmPlant through its C interface, in steps per second, beside the same
//! plant stepped in process in the same run: `cargo bench -p fmu-plant --bench do_step`.
//!
//! Each figure is the best of several runs of `N` steps on a fresh instance. "C API" is a
//! full communication step as an importer does it (set the input, fmi2DoStep, get the
//! output, one value per call); "in process" is `Plant::step` with the same inputs.

use std::hint::black_box;

use fmi2_testkit::timing::{best, report};
use fmi2_testkit::{FMI2_TRUE, Fmi, Fmi2Status, cdylib};

use fmu_plant::ClmPlant;
use pgnn_physics::params::{PlantParams, TS};
use pgnn_physics::plant::Plant;

const N: usize = 200_000;
const RUNS: usize = 7;

fn vr(name: &str) -> u32 {
    <ClmPlant as fmu_export::Variables>::VARIABLES
        .iter()
        .find(|v| v.name == name)
        .unwrap()
        .value_reference
}

/// A force sequence: slow sine plus steps.
fn force(k: usize) -> f64 {
    60.0 * (k as f64 * 1e-3).sin() + if (k / 700) % 2 == 0 { 15.0 } else { -15.0 }
}

fn main() {
    // `cargo bench` passes `--bench`; `cargo test --benches` passes nothing to run.
    if std::env::args().any(|a| a == "--list") {
        return;
    }
    println!(
        "fmi2DoStep through the C API vs in process, {N} steps of ts = {TS} s, best of {RUNS}"
    );
    let fmi = Fmi::load(
        &cdylib("fmu_plant", "fmu-plant"),
        fmu_export::guid::<ClmPlant>(),
    )
    .unwrap();
    let (u, y) = (vr("u"), vr("y"));
    let forces: Vec<f64> = (0..N).map(force).collect();
    let c_api = best(
        RUNS,
        || {
            let inst = fmi.instantiate("bench");
            inst.initialize(0.0);
            inst
        },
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
        RUNS,
        || Plant::nominal(PlantParams::default()).unwrap(),
        |mut p| {
            for f in &forces {
                p.step(*f);
                black_box(p.y());
            }
        },
    );
    report("ClmPlant", N, c_api, in_process);
}
