//! What encoder quantization and position noise do to the friction compensator and
//! PGNN-II, with and without the zero-phase prefilter of the training data
//! (docs/measurement.md). In process: the paper's identification experiment with the
//! measurement on the position the feedback sees and the data record, the least-squares
//! friction compensator and PGNN-II (2 tanh neurons, `--restarts` restarts) trained on the
//! data as they are and on the data filtered, and their tracking MAE on the nominal, fast
//! and slow references in the loop with the exact position (and, with `--measured-loop`,
//! in the loop with the same encoder, MAE of the true position).
//!
//! ```text
//! cargo run --release -p pgnn-study --example measurement -- [--seeds K] [--restarts R]
//!     [--cutoff HZ] [--sweep] [--measured-loop] [--json FILE]
//! ```
//!
//! `--sweep` fits the friction compensator only, at cutoffs 25 .. 2000 Hz, to choose one
//! (negative cutoffs: `y` filtered alone, to compare). `--only TEXT` keeps the data
//! conditions whose name contains TEXT.

use pgnn_models::FeedforwardModel;
use pgnn_network::{Activation, Kind};
use pgnn_physics::closed_loop::{ClosedLoop, Reference};
use pgnn_physics::feedback::{FeedbackController, FeedbackSettings};
use pgnn_physics::identification::{
    ExperimentConfig, IoData, Split, run_experiment, try_fit_friction,
};
use pgnn_physics::measurement::{Encoder, Measurement};
use pgnn_physics::params::{PlantParams, TS};
use pgnn_physics::plant::Plant;
use pgnn_physics::trajectory::{BackAndForth, Preset};
use pgnn_plant_loop::{Evaluator, InProcess};
use pgnn_training::prefilter::{DEFAULT_ORDER, ZeroPhaseLowPass, position_noise};
use pgnn_training::train::{TrainConfig, train};

const PRESETS: [Preset; 3] = [Preset::Nominal, Preset::Fast, Preset::Slow];

fn conditions() -> Vec<(String, Option<Measurement>)> {
    let q = |q: f64| Some(Measurement::quantized(q));
    let s = |s: f64| Some(Measurement::noisy(s, 0));
    vec![
        ("clean".into(), None),
        ("1 nm counts".into(), q(1e-9)),
        ("10 nm counts".into(), q(1e-8)),
        ("100 nm counts".into(), q(1e-7)),
        ("1 nm noise".into(), s(1e-9)),
        ("10 nm noise".into(), s(1e-8)),
        (
            "10 nm counts + 3 nm noise".into(),
            Some(Measurement {
                quantization: 1e-8,
                noise_std: 3e-9,
                seed: 0,
            }),
        ),
    ]
}

struct Args {
    seeds: u64,
    restarts: usize,
    cutoff: f64,
    sweep: bool,
    measured_loop: bool,
    json: Option<String>,
    only: Option<String>,
}

fn args() -> Args {
    let mut a = Args {
        seeds: 1,
        restarts: 5,
        cutoff: 100.0,
        sweep: false,
        measured_loop: false,
        json: None,
        only: None,
    };
    let mut it = std::env::args().skip(1);
    while let Some(flag) = it.next() {
        let mut value = || it.next().expect("a value after the flag");
        match flag.as_str() {
            "--seeds" => a.seeds = value().parse().expect("a number of seeds"),
            "--restarts" => a.restarts = value().parse().expect("a number of restarts"),
            "--cutoff" => a.cutoff = value().parse().expect("a cutoff in Hz"),
            "--sweep" => a.sweep = true,
            "--measured-loop" => a.measured_loop = true,
            "--json" => a.json = Some(value()),
            "--only" => a.only = Some(value()),
            other => panic!("unknown option {other}"),
        }
    }
    a
}

fn with_measurement(m: Option<Measurement>, seed: u64) -> Option<Measurement> {
    m.map(|m| Measurement { seed, ..m })
}

/// Tracking MAE [um] of the true position in the loop with `encoder` measuring it.
fn measured_mae(model: &FeedforwardModel, preset: Preset, m: Measurement) -> f64 {
    let cycle = BackAndForth::preset(preset, TS);
    let reference = Reference::new(cycle.positions(1));
    let n = reference.len();
    let plant = Plant::nominal(PlantParams::default()).unwrap();
    let feedback = FeedbackController::new(&FeedbackSettings::PAPER, TS).unwrap();
    let mut lp = ClosedLoop::new(plant, feedback, model.clone(), reference)
        .with_encoder(Encoder::new(m).unwrap());
    let mut sum = 0.0;
    for _ in 0..n {
        let y = lp.plant().y();
        let s = lp.step();
        sum += (s.r - y).abs();
    }
    sum / n as f64 * 1e6
}

fn maes(
    eval: &InProcess,
    model: &FeedforwardModel,
    m: Option<Measurement>,
    measured: bool,
) -> Vec<f64> {
    PRESETS
        .iter()
        .map(|&p| match (measured, m) {
            (true, Some(m)) => measured_mae(model, p, m),
            _ => eval.track("m", model, p).unwrap().mae_um(),
        })
        .collect()
}

fn main() {
    let a = args();
    let eval = InProcess {
        plant: PlantParams::default(),
        feedback: FeedbackSettings::PAPER,
    };
    let mut rows = Vec::new();
    if a.sweep {
        println!(
            "| data | cutoff [Hz] | m [kg] | fv [Ns/m] | fc [N] | MAE nominal / fast / slow [um] |"
        );
        println!("|---|---|---|---|---|---|");
    }
    for (name, m) in conditions() {
        if a.only.as_ref().is_some_and(|o| !name.contains(o.as_str())) {
            continue;
        }
        for s in 0..a.seeds {
            let config = ExperimentConfig {
                measurement: with_measurement(m, s),
                ..ExperimentConfig::paper(s)
            };
            let raw = run_experiment(&PlantParams::default(), &config).unwrap();
            let noise = position_noise(&raw.y);
            let cutoffs: Vec<Option<f64>> = if a.sweep {
                vec![
                    None,
                    Some(25.0),
                    Some(50.0),
                    Some(100.0),
                    Some(200.0),
                    Some(500.0),
                    Some(1000.0),
                    Some(2000.0),
                    Some(-200.0),
                    Some(-500.0),
                    Some(-1000.0),
                    Some(-2000.0),
                ]
            } else {
                vec![None, Some(a.cutoff)]
            };
            for cutoff in cutoffs {
                let data: IoData = match cutoff {
                    None => raw.clone(),
                    // The remedy filters u and y; a negative cutoff (in the sweep) filters y
                    // alone, to compare.
                    Some(c) => {
                        let f =
                            ZeroPhaseLowPass::butterworth(DEFAULT_ORDER, c.abs(), raw.ts).unwrap();
                        let mut d = f.apply(&raw);
                        if c < 0.0 {
                            d.u = raw.u.clone();
                        }
                        d
                    }
                };
                let split = Split::paper(data.usable());
                let friction = try_fit_friction(&data, split.train.clone()).unwrap();
                let fmodel = FeedforwardModel::Friction(friction);
                let f_mae = maes(&eval, &fmodel, m, false);
                if a.sweep {
                    println!(
                        "| {name} (seed {s}) | {} | {:.3} | {:.3} | {:.3} | {:.2} / {:.2} / {:.2} |",
                        cutoff.map_or("none".into(), |c| c.to_string()),
                        friction.m,
                        friction.fv,
                        friction.fc,
                        f_mae[0],
                        f_mae[1],
                        f_mae[2]
                    );
                    continue;
                }
                let cfg = TrainConfig {
                    restarts: a.restarts,
                    ..TrainConfig::paper(Kind::Pgnn2, Activation::Tanh, 2, s + 1)
                };
                let training = train(&data, &split, &cfg, &friction, &|| {});
                let best = training.best();
                let pmodel = training.model_file(&cfg);
                let p_mae = maes(&eval, &pmodel, m, false);
                let (f_meas, p_meas) = if a.measured_loop && m.is_some() {
                    (maes(&eval, &fmodel, m, true), maes(&eval, &pmodel, m, true))
                } else {
                    (Vec::new(), Vec::new())
                };
                let w = best.network.physical_weights().unwrap();
                let row = serde_json::json!({
                    "data": name,
                    "seed": s,
                    "noise_estimate_m": noise,
                    "prefilter_hz": cutoff,
                    "friction": {"m": friction.m, "fv": friction.fv, "fc": friction.fc, "mae_um": f_mae, "mae_measured_loop_um": f_meas},
                    "pgnn2": {
                        "test_mse": best.test_mse, "validation_mse": best.validation_mse,
                        "epochs": best.epochs, "guard_passed": best.guard.passed(),
                        "w_ddr": w[0], "w_u1": w[1], "w_dr": w[4], "w_sign": w[6],
                        "mae_um": p_mae, "mae_measured_loop_um": p_meas,
                    },
                });
                println!(
                    "{name:>26} s{s} filter {:>5}: noise est {:.2e} m | friction m {:.3} fv {:.2} fc {:.3} MAE {:.2}/{:.2}/{:.2} | pgnn2 test {:.4} ep {} w_ddr {:.3} w_u1 {:.3} MAE {:.2}/{:.2}/{:.2}{}",
                    cutoff.map_or("none".into(), |c| format!("{c}")),
                    noise,
                    friction.m,
                    friction.fv,
                    friction.fc,
                    f_mae[0],
                    f_mae[1],
                    f_mae[2],
                    best.test_mse,
                    best.epochs,
                    w[0],
                    w[1],
                    p_mae[0],
                    p_mae[1],
                    p_mae[2],
                    if f_meas.is_empty() {
                        String::new()
                    } else {
                        format!(
                            " | measured loop: friction {:.2}/{:.2}/{:.2} pgnn2 {:.2}/{:.2}/{:.2}",
                            f_meas[0], f_meas[1], f_meas[2], p_meas[0], p_meas[1], p_meas[2]
                        )
                    }
                );
                rows.push(row);
            }
        }
    }
    if let Some(path) = a.json {
        std::fs::write(&path, serde_json::to_string_pretty(&rows).unwrap()).unwrap();
    }
}
