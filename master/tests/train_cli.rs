//! `pgnn identify` and `pgnn train` end to end: a model file for every kind, and the same
//! file from the same seed on one or two threads.

use std::process::Command;

fn pgnn(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_pgnn"))
        .args(args)
        .output()
        .expect("pgnn runs")
}

#[test]
fn identify_then_train_every_kind() {
    let dir = tempfile::tempdir().unwrap();
    let data = dir.path().join("ident.csv");
    let out = pgnn(&["identify", "--out", data.to_str().unwrap()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&data).unwrap();
    assert!(text.starts_with("time,u,y\n"));
    assert_eq!(text.lines().count(), 1 + 4 * 39_340);
    for (kind, activation) in [("nnarx", "tanh"), ("pgnn1", "relu"), ("pgnn2", "tanh")] {
        let model = dir.path().join(format!("{kind}.json"));
        let out = pgnn(&[
            "train",
            "--kind",
            kind,
            "--neurons",
            "2",
            "--activation",
            activation,
            "--restarts",
            "2",
            "--data",
            data.to_str().unwrap(),
            "--out",
            model.to_str().unwrap(),
            "--verbose",
        ]);
        let stdout = String::from_utf8_lossy(&out.stdout);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        assert!(
            stdout.contains("2 restarts") && stdout.contains("selected restart"),
            "{stdout}"
        );
        let m = pgnn_models::FeedforwardModel::read(&model).unwrap();
        assert_eq!(m.kind().name(), kind);
        // The stability certificate of the model written, as stored in it.
        let c = m.certificate();
        assert!(
            stdout.contains(&format!("certificate: L = {:.4}", c.lipschitz_u_prev)),
            "{stdout}"
        );
        let net = m.network().unwrap();
        assert_eq!((net.hidden, net.activation.name()), (2, activation));
    }
    let one = dir.path().join("one.json");
    let two = dir.path().join("two.json");
    for (path, threads) in [(&one, "1"), (&two, "2")] {
        let out = pgnn(&[
            "train",
            "--kind",
            "pgnn2",
            "--restarts",
            "2",
            "--threads",
            threads,
            "--data",
            data.to_str().unwrap(),
            "--out",
            path.to_str().unwrap(),
        ]);
        assert!(out.status.success());
    }
    assert_eq!(std::fs::read(&one).unwrap(), std::fs::read(&two).unwrap());
}

#[test]
fn bad_train_arguments_are_refused_clearly() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("missing.csv");
    let out = pgnn(&[
        "train",
        "--kind",
        "pgnn3",
        "--data",
        missing.to_str().unwrap(),
        "--out",
        "x.json",
    ]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("unknown --kind `pgnn3`"));
    let out = pgnn(&[
        "train",
        "--kind",
        "pgnn2",
        "--data",
        missing.to_str().unwrap(),
        "--out",
        "x.json",
    ]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("missing.csv"));
}

/// `pgnn train --kind pgnn2 --restarts 1` on `data` into `model` with `extra` arguments;
/// asserts success and returns what it printed.
/// A temporary folder with `pgnn identify`'s data in `ident.csv`.
fn identified() -> (tempfile::TempDir, std::path::PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let data = dir.path().join("ident.csv");
    let out = pgnn(&["identify", "--out", data.to_str().unwrap()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    (dir, data)
}

fn train_pgnn2(data: &std::path::Path, model: &std::path::Path, extra: &[&str]) -> String {
    let mut args = vec!["train", "--kind", "pgnn2", "--restarts", "1"];
    args.extend_from_slice(extra);
    args.extend_from_slice(&[
        "--data",
        data.to_str().unwrap(),
        "--out",
        model.to_str().unwrap(),
    ]);
    let out = pgnn(&args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

#[test]
fn regularized_pgnn2_trains_and_prints_the_l_curve() {
    let (dir, data) = identified();
    let model = dir.path().join("r.json");
    let curve = dir.path().join("lcurve.csv");
    let stdout = train_pgnn2(
        &data,
        &model,
        &[
            "--regularization",
            "physics",
            "--lambda",
            "auto",
            "--lcurve",
            curve.to_str().unwrap(),
        ],
    );
    assert!(
        stdout.contains("regularization: physics, lambda from the L-curve"),
        "{stdout}"
    );
    assert!(
        stdout.contains("chosen lambda") && stdout.contains("->"),
        "{stdout}"
    );
    assert!(
        stdout.contains("physics layer (physical units): ddr(t) "),
        "{stdout}"
    );
    let csv = std::fs::read_to_string(&curve).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines[0], "lambda,data_fit,penalty,chosen");
    assert_eq!(lines.len(), 21);
    assert_eq!(lines.iter().filter(|l| l.ends_with(",1")).count(), 1);
    assert!(lines[1].starts_with("1e-5,"), "{}", lines[1]);
    let m = pgnn_models::FeedforwardModel::read(&model).unwrap();
    let pgnn_models::FeedforwardModel::Pgnn2(learned) = m else {
        panic!("a PGNN-II model")
    };
    let Some(pgnn_models::RegularizationRecord::Physics { lambda, l_curve }) =
        learned.training.regularization
    else {
        panic!("recorded: {:?}", learned.training.regularization)
    };
    assert!(l_curve);
    let chosen = lines.iter().find(|l| l.ends_with(",1")).unwrap();
    let csv_lambda: f64 = chosen.split(',').next().unwrap().parse().unwrap();
    assert_eq!(lambda, csv_lambda);

    let stdout = train_pgnn2(
        &data,
        &model,
        &["--regularization", "orthogonal", "--beta", "2"],
    );
    assert!(
        stdout.contains("regularization: orthogonal, beta 2e0"),
        "{stdout}"
    );
    let text = std::fs::read_to_string(&model).unwrap();
    assert!(
        text.contains("\"method\": \"orthogonal\"") && text.contains("\"beta\": 2.0"),
        "{text}"
    );
}

#[test]
fn bad_regularization_arguments_are_refused_clearly() {
    let dir = tempfile::tempdir().unwrap();
    let data = dir.path().join("never-read.csv");
    for (args, message) in [
        (
            &["--kind", "pgnn1", "--regularization", "physics"][..],
            "--regularization physics needs the physics layer of PGNN-II (--kind pgnn2), not pgnn1",
        ),
        (
            &["--kind", "nnarx", "--regularization", "orthogonal"][..],
            "needs the physics layer of PGNN-II (--kind pgnn2), not nnarx",
        ),
        (
            &["--kind", "pgnn2", "--regularization", "ridge"][..],
            "unknown --regularization `ridge`; expected none, physics or orthogonal",
        ),
        (
            &[
                "--kind",
                "pgnn2",
                "--regularization",
                "physics",
                "--lambda",
                "big",
            ][..],
            "invalid --lambda `big`: expected a number >= 0 or `auto`",
        ),
        (
            &[
                "--kind",
                "pgnn2",
                "--regularization",
                "physics",
                "--lambda",
                "-1",
            ][..],
            "lambda must be a finite number >= 0, got -1",
        ),
        (
            &["--kind", "pgnn2", "--beta", "1"][..],
            "--beta needs --regularization orthogonal",
        ),
        (
            &[
                "--kind",
                "pgnn2",
                "--regularization",
                "orthogonal",
                "--lambda",
                "1",
            ][..],
            "--lambda needs --regularization physics",
        ),
        (
            &[
                "--kind",
                "pgnn2",
                "--regularization",
                "physics",
                "--lambda",
                "0.1",
                "--lcurve",
                "c.csv",
            ][..],
            "--lcurve needs --regularization physics with --lambda auto",
        ),
    ] {
        let mut all = vec!["train"];
        all.extend_from_slice(args);
        all.extend_from_slice(&["--data", data.to_str().unwrap(), "--out", "x.json"]);
        let out = pgnn(&all);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{args:?}");
        assert!(stderr.contains(message), "{args:?}: {stderr}");
        assert!(!stderr.contains("panicked"), "{stderr}");
    }
}

#[test]
fn compliance_trains_on_the_declared_envelope_and_the_model_file_records_it() {
    let (dir, data) = identified();
    let model = dir.path().join("x.json");
    let stdout = train_pgnn2(
        &data,
        &model,
        &[
            "--compliance-envelope",
            "0.1",
            "--envelope-velocity",
            "0.25",
            "--envelope-acceleration",
            "20",
        ],
    );
    assert!(
        stdout.contains(
            "compliance: gamma_ZE 1e-1 on the envelope (|v| <= 0.25 m/s, |a| <= 20 m/s^2"
        ),
        "{stdout}"
    );
    let m = pgnn_models::FeedforwardModel::read(&model).unwrap();
    let pgnn_models::FeedforwardModel::Pgnn2(learned) = m else {
        panic!("a PGNN-II model")
    };
    let c = learned
        .training
        .compliance
        .expect("the compliance is recorded");
    assert_eq!((c.gamma_envelope, c.gamma_data), (0.1, 0.0));
    assert_eq!((c.envelope_velocity, c.envelope_acceleration), (0.25, 20.0));
    // The stroke defaults to the positions the data cover: min and max of y (the nominal
    // 0 .. 0.05 m move, widened by the dither's excursions).
    let ys: Vec<f64> = std::fs::read_to_string(&data)
        .unwrap()
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(2).unwrap().parse().unwrap())
        .collect();
    let min = ys.iter().copied().fold(f64::INFINITY, f64::min);
    let max = ys.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    assert_eq!(c.envelope_position, [min, max]);
    assert!(min < 0.0 && max > 0.05, "{min} .. {max}");

    // Errors name what is missing or wrong.
    let refused = |extra: &[&str], needle: &str| {
        let mut args = vec!["train", "--kind", "pgnn2", "--restarts", "1", "--data"];
        args.push(data.to_str().unwrap());
        args.extend_from_slice(&["--out", model.to_str().unwrap()]);
        args.extend_from_slice(extra);
        let out = pgnn(&args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(
            !out.status.success() && stderr.contains(needle),
            "{extra:?}: {stderr}"
        );
    };
    // The pair penalty, alone: printed and recorded; PGNN-II only.
    let stdout = train_pgnn2(&data, &model, &["--pair-penalty", "1000"]);
    assert!(stdout.contains("pair penalty: kappa 1e3"), "{stdout}");
    assert!(
        std::fs::read_to_string(&model)
            .unwrap()
            .contains("\"pair_penalty\": 1000.0")
    );
    let out = pgnn(&[
        "train",
        "--kind",
        "pgnn1",
        "--restarts",
        "1",
        "--pair-penalty",
        "1",
        "--data",
        data.to_str().unwrap(),
        "--out",
        model.to_str().unwrap(),
    ]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success() && stderr.contains("needs the physics layer of PGNN-II"),
        "{stderr}"
    );
    refused(
        &["--pair-penalty", "-1"],
        "--pair-penalty must be a finite number >= 0",
    );
    refused(&["--compliance-envelope", "1"], "--envelope-velocity V");
    refused(
        &["--envelope-velocity", "1"],
        "--envelope-* declare the envelope of --compliance-envelope / --compliance-data, which is not given",
    );
    refused(
        &[
            "--compliance-envelope",
            "-1",
            "--envelope-velocity",
            "1",
            "--envelope-acceleration",
            "2",
        ],
        "gamma_ZE must be a finite number >= 0",
    );
    refused(
        &[
            "--compliance-envelope",
            "1",
            "--envelope-velocity",
            "0",
            "--envelope-acceleration",
            "2",
        ],
        "envelope velocity",
    );
    refused(
        &[
            "--compliance-data",
            "1",
            "--envelope-velocity",
            "1",
            "--envelope-acceleration",
            "2",
            "--regularization",
            "orthogonal",
        ],
        "not with --regularization",
    );
}
