//! Bad input to the own-motor commands that needs no FMU: identification data too poor
//! for the least-squares fits (the regressor named), a time column that is not uniform,
//! feedback settings the controller refuses, and plant options without a plant. Each is a clear message and a non-zero exit. (The
//! FMU cases, on the C test plant Motor8, and a model of another sample time are in
//! tests/test_own_motor.py and tests/test_sample_time.py.) And the least-squares baselines
//! as model files at other sample times than 1e-4 s.

use std::path::Path;
use std::process::{Command, Output};

fn pgnn(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_pgnn"))
        .args(args)
        .output()
        .expect("pgnn runs")
}

/// Runs `pgnn args`, expects exit code `code` and `expected` in stderr; returns stderr.
fn refused_with(code: i32, args: &[&str], expected: &str) -> String {
    let out = pgnn(args);
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(out.status.code(), Some(code), "{args:?}: {stderr}");
    assert!(stderr.contains(expected), "{args:?}:\n{stderr}");
    stderr
}

/// A refusal by `pgnn` itself (exit code 1; the argument parser's are 2).
fn refused(args: &[&str], expected: &str) -> String {
    refused_with(1, args, expected)
}

/// A `time,u,y,r` file of `y(k)` at 1e-4 s (the time column as `pgnn identify` writes it).
fn csv(path: &Path, y: impl Fn(usize) -> f64, n: usize) {
    let mut text = String::from("time,u,y,r\n");
    for k in 0..n {
        let u = (k as f64 * 0.37).sin() * 10.0;
        text += &format!("{},{u},{},0\n", k as f64 * 1e-4, y(k));
    }
    std::fs::write(path, text).unwrap();
}

fn train(data: &Path, out: &Path) -> Vec<String> {
    [
        "train",
        "--kind",
        "pgnn2",
        "--restarts",
        "1",
        "--data",
        data.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]
    .map(String::from)
    .to_vec()
}

fn args(v: &[String]) -> Vec<&str> {
    v.iter().map(String::as_str).collect()
}

#[test]
fn data_too_poor_for_the_least_squares_fit_names_the_regressor() {
    let dir = tempfile::tempdir().unwrap();
    let model = dir.path().join("m.json");
    // A motion that never reverses: constant velocity, 20 mm/s.
    let ramp = dir.path().join("ramp.csv");
    csv(&ramp, |k| 0.02 * 1e-4 * k as f64, 4000);
    let err = refused(
        &args(&train(&ramp, &model)),
        "the identification data are too poor for the friction compensator: the regressor \
         sign(dy(t)) + sign(dy(t-1)) is (nearly) a linear combination of dy(t) + dy(t-1) on the training samples",
    );
    assert!(
        err.contains("ramp.csv")
            && err.contains("its parameter fc cannot be told apart")
            && err.contains("never reverses"),
        "{err}"
    );
    // A mover that never moves.
    let stuck = dir.path().join("stuck.csv");
    csv(&stuck, |_| 0.0, 4000);
    refused(
        &args(&train(&stuck, &model)),
        "the regressor ddy(t) is zero on every training sample, so its parameter m cannot be identified \
         (the mover must accelerate and decelerate)",
    );
    assert!(!model.exists(), "no model file is written");
}

#[test]
fn a_time_column_that_is_not_uniform_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let gap = dir.path().join("gap.csv");
    let mut text = String::from("time,u,y\n");
    for k in (0..100).filter(|&k| k != 50) {
        text += &format!("{},{},{}\n", k as f64 * 1e-4, k, k);
    }
    std::fs::write(&gap, text).unwrap();
    refused(
        &args(&train(&gap, &dir.path().join("m.json"))),
        "the time column is not uniformly sampled: row 52 steps 0.0002 s after row 51, but row 3 steps 0.0001 s after row 2",
    );
}

#[test]
fn feedback_settings_the_controller_refuses_and_plant_options_without_a_plant() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("x.csv");
    let out = out.to_str().unwrap();
    let model = dir.path().join("m.json");
    std::fs::write(&model, "{\"kind\": \"none\"}").unwrap();
    let model = model.to_str().unwrap();
    let c = dir.path().join("C.fmu");
    let c = c.to_str().unwrap();
    refused(
        &["export", "--model", model, "--mass=-8", "--out", c],
        "invalid parameter `mass` = -8: must be finite and > 0",
    );
    refused(
        &[
            "export",
            "--model",
            model,
            "--fb-bandwidth",
            "200",
            "--out",
            c,
        ],
        "invalid parameter `fb_bandwidth` = 200: must be at most 83.33 Hz",
    );
    refused_with(
        2,
        &[
            "export",
            "--model",
            model,
            "--mass",
            "8",
            "--fb-gain",
            "100",
            "--out",
            c,
        ],
        "cannot be used with",
    );
    refused_with(
        2,
        &["identify", "--dither-std", "10", "--out", out],
        "--plant",
    );
    refused(
        &["identify", "--mass", "8", "--out", out],
        "--mass, --fb-gain and --fb-bandwidth set the controller FMU's feedback: they need --plant",
    );
    refused(
        &["identify", "--input", "F", "--out", out],
        "--input and --output name the plant FMU's variables: they need --plant",
    );
}

/// The least-squares baselines as model files, on data at 4 kHz, 8 kHz (not a whole number
/// of 1e-4 s samples) and 20 kHz from the built-in plant in process: the model records the
/// data's sample time and the fit finds the plant's mass at each.
#[test]
fn the_baselines_are_model_files_at_the_data_s_sample_time() {
    use pgnn_models::FeedforwardModel;
    use pgnn_physics::dither::DitherConfig;
    use pgnn_physics::identification::{ExperimentConfig, run_experiment};
    use pgnn_physics::params::{PlantParams, Ripple};

    let dir = tempfile::tempdir().unwrap();
    let plant = PlantParams::with_ripple_amplitude(Ripple::DEFAULT_AMPLITUDE);
    for ts in [2.5e-4, 1.25e-4, 5e-5] {
        let paper = ExperimentConfig::paper(0);
        let config = ExperimentConfig {
            ts,
            cycles: 1,
            dither: DitherConfig {
                hold_samples: (paper.dither_hold_time() / ts).round() as u32,
                ..paper.dither
            },
            ..paper
        };
        let data = run_experiment(&plant, &config).unwrap();
        let ident = dir.path().join(format!("ident-{ts}.csv"));
        pgnn_plant_loop::io_csv::write(&ident, &data).unwrap();
        for kind in ["mass", "friction"] {
            let out = dir.path().join(format!("{kind}-{ts}.json"));
            let run = pgnn(&[
                "train",
                "--kind",
                kind,
                "--data",
                ident.to_str().unwrap(),
                "--out",
                out.to_str().unwrap(),
            ]);
            let stdout = String::from_utf8_lossy(&run.stdout);
            assert!(
                run.status.success(),
                "{}",
                String::from_utf8_lossy(&run.stderr)
            );
            assert!(
                stdout.contains(&format!("training samples of {ts} s")),
                "{stdout}"
            );
            let model = FeedforwardModel::read(&out).unwrap();
            assert_eq!(model.ts(), Some(ts));
            let m = match &model {
                FeedforwardModel::Mass(m) if kind == "mass" => m.m,
                FeedforwardModel::Friction(f) if kind == "friction" => f.m,
                other => panic!("{kind}: {other:?}"),
            };
            assert!(
                (m - plant.mass).abs() < 0.05 * plant.mass,
                "{kind} at {ts}: m = {m}"
            );
        }
    }
}
