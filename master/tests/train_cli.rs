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
        assert_eq!(m.kind(), kind);
        // The stability certificate (SPEC 6c) of the model written, as stored in it.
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
