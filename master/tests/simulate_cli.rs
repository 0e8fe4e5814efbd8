//! `pgnn simulate` and `pgnn batch` end to end, on an SSP of the cosim crate's C test FMU
//! (a first-order lag with an exact step solution).

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use pgnn_cosim::ValueType;
use pgnn_cosim::ssp::model::{Component, Connectors, DefaultExperiment};
use pgnn_cosim::ssp::{ConnectorKind, SspConnection, SspConnector, SystemStructure, write_ssp};

fn c_fmu(dir: &Path) -> PathBuf {
    let c_dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../cosim/tests/c_fmu");
    let so = dir.join("first_order.so");
    let status = Command::new("cc")
        .args(["-shared", "-fPIC", "-O2", "-fvisibility=hidden", "-o"])
        .arg(&so)
        .arg(c_dir.join("first_order.c"))
        .arg("-lm")
        .status()
        .expect("a C compiler `cc` on PATH");
    assert!(status.success());
    let fmu = dir.join("FirstOrder.fmu");
    let mut zip = zip::ZipWriter::new(std::fs::File::create(&fmu).unwrap());
    let options = zip::write::SimpleFileOptions::default();
    zip.start_file("modelDescription.xml", options).unwrap();
    zip.write_all(&std::fs::read(c_dir.join("modelDescription.xml")).unwrap())
        .unwrap();
    zip.start_file("binaries/linux64/first_order.so", options)
        .unwrap();
    zip.write_all(&std::fs::read(&so).unwrap()).unwrap();
    zip.finish().unwrap();
    fmu
}

/// src.y -> dst.u, both lags; stop time 1 s.
fn chain_ssp(dir: &Path) -> PathBuf {
    let fmu = c_fmu(dir);
    let mut ssd = SystemStructure::new("Chain");
    let lag = |name: &str| Component {
        name: name.into(),
        source: "resources/FirstOrder.fmu".into(),
        connectors: Connectors {
            connectors: vec![
                SspConnector::new("u", ConnectorKind::Input, ValueType::Real),
                SspConnector::new("y", ConnectorKind::Output, ValueType::Real),
            ],
        },
        ..Default::default()
    };
    ssd.system.elements.components = vec![lag("src"), lag("dst")];
    ssd.system.connections.connections = vec![SspConnection::new(("src", "y"), ("dst", "u"))];
    ssd.default_experiment = Some(DefaultExperiment {
        start_time: Some(0.0),
        stop_time: Some(1.0),
    });
    let ssp = dir.join("Chain.ssp");
    write_ssp(&ssp, &ssd, &[("resources/FirstOrder.fmu", &fmu)]).unwrap();
    ssp
}

fn pgnn(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_pgnn"))
        .args(args)
        .output()
        .unwrap()
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn simulate_writes_the_recorded_variables_and_a_summary() {
    let dir = tempfile::tempdir().unwrap();
    let ssp = chain_ssp(dir.path());
    let out = dir.path().join("run.csv");
    let o = pgnn(&[
        "simulate",
        s(&ssp),
        "--step",
        "1e-3",
        "--set",
        "src.u=2",
        "--set",
        "src.T=0.05",
        "--record",
        "src.y",
        "--record",
        "dst.u",
        "--decimation",
        "100",
        "--out",
        s(&out),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(stdout.contains("1000 steps to t = 1 in"), "{stdout}");
    assert!(
        stdout.contains("steps/s") && stdout.contains("gauss-seidel"),
        "{stdout}"
    );
    let text = std::fs::read_to_string(&out).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines[0], "time,src.y,dst.u");
    assert_eq!(lines.len(), 1 + 11);
    for line in &lines[1..] {
        let f: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        let exact = 2.0 * (1.0 - (-f[0] / 0.05).exp());
        assert!((f[1] - exact).abs() < 1e-12, "{line}");
        // Gauss-Seidel: dst.u is src.y of the same point.
        assert_eq!(f[2], f[1], "{line}");
    }
}

#[test]
fn simulate_records_every_output_by_default_and_runs_jacobi() {
    let dir = tempfile::tempdir().unwrap();
    let ssp = chain_ssp(dir.path());
    let out = dir.path().join("run.csv");
    let o = pgnn(&[
        "simulate",
        s(&ssp),
        "--step",
        "0.01",
        "--algorithm",
        "jacobi",
        "--quiet",
        "--out",
        s(&out),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(o.stdout.is_empty());
    let text = std::fs::read_to_string(&out).unwrap();
    assert_eq!(
        text.lines().next().unwrap(),
        "time,src.y,src.z,src.steps,dst.y,dst.z,dst.steps"
    );
    assert_eq!(text.lines().count(), 1 + 101);
}

#[test]
fn a_failing_fmu_exits_non_zero_naming_fmu_time_and_status_and_keeps_the_csv() {
    let dir = tempfile::tempdir().unwrap();
    let ssp = chain_ssp(dir.path());
    let out = dir.path().join("run.csv");
    let o = pgnn(&[
        "simulate",
        s(&ssp),
        "--step",
        "0.01",
        "--set",
        "dst.fail_at=0.5",
        "--record",
        "src.y",
        "--out",
        s(&out),
    ]);
    assert!(!o.status.success());
    let stderr = String::from_utf8_lossy(&o.stderr);
    for part in [
        "pgnn: error: at t = 0.5 (step 50)",
        "'dst'",
        "fmi2DoStep",
        "fmi2Error",
        "failure requested by fail_at = 0.5",
    ] {
        assert!(stderr.contains(part), "{part:?} missing in {stderr}");
    }
    let text = std::fs::read_to_string(&out).unwrap();
    assert_eq!(text.lines().count(), 1 + 51, "rows of steps 0..=50");
}

#[test]
fn bad_arguments_are_clear_errors() {
    let dir = tempfile::tempdir().unwrap();
    let ssp = chain_ssp(dir.path());
    let out = dir.path().join("run.csv");
    let o = pgnn(&["simulate", s(&ssp), "--set", "src.nope=1", "--out", s(&out)]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("src has no variable \"nope\""));
    let o = pgnn(&["simulate", s(&ssp), "--set", "src.u=abc", "--out", s(&out)]);
    assert!(
        String::from_utf8_lossy(&o.stderr)
            .contains("invalid value \"abc\" for src.u: expected a real number")
    );
    let o = pgnn(&[
        "simulate",
        s(&ssp),
        "--algorithm",
        "euler",
        "--out",
        s(&out),
    ]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("unknown algorithm \"euler\""));
    let missing = dir.path().join("Missing.ssp");
    let o = pgnn(&["simulate", s(&missing), "--out", s(&out)]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("Missing.ssp"));
}

#[test]
fn batch_runs_one_csv_per_parameter_set() {
    let dir = tempfile::tempdir().unwrap();
    let ssp = chain_ssp(dir.path());
    let sets = dir.path().join("sets.csv");
    std::fs::write(&sets, "name,src.u,src.k\nlow,1,1\nhigh,2,3\n").unwrap();
    let out_dir = dir.path().join("results");
    let o = pgnn(&[
        "batch",
        s(&ssp),
        "--sets",
        s(&sets),
        "--out-dir",
        s(&out_dir),
        "--step",
        "0.01",
        "--record",
        "src.y",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stdout).contains("2 runs (0 failed)"));
    let last = |name: &str| -> f64 {
        let text = std::fs::read_to_string(out_dir.join(name)).unwrap();
        text.lines()
            .last()
            .unwrap()
            .split(',')
            .nth(1)
            .unwrap()
            .parse()
            .unwrap()
    };
    let decay = (-1.0f64 / 0.1).exp();
    assert!((last("low.csv") - (1.0 - decay)).abs() < 1e-12);
    assert!((last("high.csv") - 6.0 * (1.0 - decay)).abs() < 1e-12);
}
