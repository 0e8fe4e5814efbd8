//! Bounds on what a user value may size (docs/hostile_input.md, "Bounds": no panics,
//! wrapping arithmetic or hangs): out-of-range arguments are the argument parser's
//! errors (exit 2) before any work, and training data no solver can converge on is an
//! error (exit 1), not a hang.

use std::path::Path;
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

/// `pgnn args`, killed (and failed) if it takes more than `limit`.
fn pgnn_within(args: &[&str], limit: Duration) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_pgnn"))
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let start = Instant::now();
    while child.try_wait().unwrap().is_none() {
        if start.elapsed() > limit {
            child.kill().unwrap();
            panic!("pgnn {args:?} still running after {limit:?}");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    child.wait_with_output().unwrap()
}

fn refused(args: &[&str], code: i32, message: &str) {
    let o = pgnn_within(args, Duration::from_secs(60));
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(code), "{args:?}: {stderr}");
    assert!(
        stderr.contains(message),
        "{args:?}: {message:?} not in {stderr}"
    );
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn sizes_out_of_range_are_argument_errors() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("x.csv");
    for cycles in ["0", "100000"] {
        refused(
            &["identify", "--cycles", cycles, "--out", s(&out)],
            2,
            &format!("{cycles} is not in 1..=100"),
        );
    }
    assert!(!out.exists());
    let data = dir.path().join("none.csv");
    let model = dir.path().join("m.json");
    let train = |flag: &str, value: &str, message: &str| {
        refused(
            &[
                "train",
                "--kind",
                "pgnn2",
                flag,
                value,
                "--data",
                s(&data),
                "--out",
                s(&model),
            ],
            2,
            message,
        );
    };
    train("--neurons", "100000", "100000 is not in 1..=64");
    train("--neurons", "0", "0 is not in 1..=64");
    train("--restarts", "0", "0 is not in 1..=10000");
    train("--threads", "0", "0 is not in 1..=1024");
}

/// `time,u,y` rows.
fn data_file(dir: &Path, name: &str, rows: impl Iterator<Item = (f64, f64, f64)>) -> String {
    let mut text = String::from("time,u,y\n");
    for (t, u, y) in rows {
        text += &format!("{t:e},{u:e},{y:e}\n");
    }
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.to_str().unwrap().to_owned()
}

fn train_on(data: &str, model: &Path) -> Output {
    pgnn_within(
        &[
            "train",
            "--kind",
            "pgnn2",
            "--restarts",
            "1",
            "--data",
            data,
            "--out",
            s(model),
        ],
        Duration::from_secs(60),
    )
}

#[test]
fn data_no_solver_converges_on_is_an_error_not_a_hang() {
    let dir = tempfile::tempdir().unwrap();
    let model = dir.path().join("m.json");
    // A time step of 1e-12 s rounds to 0 at the file's 1 ns resolution.
    let tiny = data_file(
        dir.path(),
        "tiny.csv",
        (0..200).map(|k| (k as f64 * 1e-12, (k % 7) as f64, (k as f64).sin())),
    );
    let o = train_on(&tiny, &model);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("the sample time is 0 s: derivatives of y cannot be formed"),
        "{stderr}"
    );
    // Positions alternating around 1e300: their differences would overflow.
    let huge = data_file(
        dir.path(),
        "huge.csv",
        (0..200).map(|k| {
            let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
            (k as f64 * 1e-4, 1.0, sign * 1e300)
        }),
    );
    let o = train_on(&huge, &model);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{stderr}");
    // Refused by the data file's unit check (positions beyond 10 m are not metres), before
    // training's own bound of 1e100.
    assert!(
        stderr.contains("column `y`, row 2: 1e300 is beyond ±10 m"),
        "{stderr}"
    );
    assert!(!model.exists(), "no model written");
}
