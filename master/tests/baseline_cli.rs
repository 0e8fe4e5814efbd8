//! `pgnn baseline` end to end: the binary, its JSON and its error path.

use std::process::Command;

fn pgnn(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_pgnn"))
        .args(args)
        .output()
        .expect("pgnn runs")
}

#[test]
fn json_report_has_the_documented_shape_and_sane_values() {
    let out = pgnn(&["baseline", "--json"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("one JSON object");
    let mae = |ff: &str, r: &str| {
        v["mae_um"][ff][r]
            .as_f64()
            .unwrap_or_else(|| panic!("mae_um.{ff}.{r}"))
    };
    for r in ["nominal", "fast", "slow"] {
        // Each feedforward improves on the one before it; the ideal one beats them all.
        assert!(mae("mass", r) < mae("none", r), "{r}");
        assert!(mae("friction", r) < mae("mass", r), "{r}");
        assert!(mae("ideal", r) < mae("friction", r), "{r}");
        assert!(mae("ideal", r) > 0.0);
    }
    let mse = |m: &str| v["mse_n2"][m].as_f64().unwrap();
    assert!(mse("friction") < mse("mass") && mse("mass") < mse("none"));
    let m = v["params"]["friction"]["m"].as_f64().unwrap();
    assert!((m - 19.96).abs() < 0.2, "identified mass {m}");
    assert!(v["params"]["mass"]["m"].as_f64().is_some());
}

#[test]
fn ripple_amplitude_changes_the_result() {
    let run = |a: &str| {
        let out = pgnn(&["baseline", "--json", "--ripple-amplitude", a]);
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        v["mae_um"]["ideal"]["nominal"].as_f64().unwrap()
    };
    let (none, some) = (run("0"), run("0.2"));
    assert!(none < 0.1, "ideal feedforward without ripple: {none} um");
    assert!(some > 10.0 * none, "ripple 0.2 N: {some} um");
}

#[test]
fn table_output_and_bad_input() {
    let out = pgnn(&["baseline"]);
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("Tracking MAE") && text.contains("friction compensator"));
    let out = pgnn(&["baseline", "--ripple-amplitude", "inf"]);
    assert!(!out.status.success());
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(err.contains("ripple_amplitude"), "{err}");
}
