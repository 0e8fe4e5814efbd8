//! `pgnn simulate` and `pgnn batch` end to end, on an SSP of the cosim crate's C test FMU
//! (a first-order lag with an exact step solution).

mod common;

use common::{chain_ssp, pgnn, s};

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
        "time,src.y,src.z,src.steps,src.resources,dst.y,dst.z,dst.steps,dst.resources"
    );
    assert_eq!(text.lines().count(), 1 + 101);
    // The Integer output counts the steps; the String output echoes the FMU's resources
    // location (a file: URI of the unpacked archive).
    let last: Vec<&str> = text.lines().last().unwrap().split(',').collect();
    assert_eq!(last[3], "100");
    assert!(last[4].starts_with("file:/"), "{}", last[4]);
}

#[test]
fn a_failing_fmu_exits_non_zero_naming_fmu_time_and_status_and_keeps_the_csv() {
    let dir = tempfile::tempdir().unwrap();
    let ssp = chain_ssp(dir.path());
    let out = dir.path().join("run.csv");
    std::fs::write(&out, "the previous results\n").unwrap();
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
    // The rows up to the failure are kept beside the previous results, which stay.
    let partial = dir.path().join("run.csv.partial");
    assert!(
        stderr.contains(&format!(
            "the rows recorded before that are in {} ({} is unchanged)",
            partial.display(),
            out.display()
        )),
        "{stderr}"
    );
    let text = std::fs::read_to_string(&partial).unwrap();
    assert_eq!(text.lines().count(), 1 + 51, "rows of steps 0..=50");
    assert_eq!(
        std::fs::read_to_string(&out).unwrap(),
        "the previous results\n"
    );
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
        "run",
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
