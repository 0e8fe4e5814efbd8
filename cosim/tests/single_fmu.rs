//! One FMU without an SSP ([`simulate_fmu`]) on the C first-order lag, its input from an
//! fmpy-style CSV: the output z = k*u shows the input the FMU got at each communication
//! point, and y follows the exact discrete solution for those held inputs.

mod common;

use pgnn_cosim::simulate::SimulateOptions;
use pgnn_cosim::single_fmu::simulate_fmu;

fn rows(csv: &std::path::Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(csv).unwrap();
    let mut lines = text.lines();
    let header = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_owned)
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    (header, rows)
}

#[test]
fn a_single_fmu_takes_bare_names_and_its_inputs_from_a_csv() {
    let dir = tempfile::tempdir().unwrap();
    let fmu = common::first_order_fmu(dir.path());
    let input = dir.path().join("input.csv");
    // A ramp 0 -> 1 over [0, 0.01], then a jump to 3 at 0.02.
    std::fs::write(&input, "time,u\n0,0\n0.01,1\n0.02,1\n0.02,3\n").unwrap();
    let out = dir.path().join("out.csv");
    let options = SimulateOptions {
        step: Some(0.001),
        stop_time: Some(0.03),
        sets: vec![("k".into(), "2".into()), ("T".into(), "0.05".into())],
        record: vec!["z".into(), "y".into()],
        ..SimulateOptions::default()
    };
    let summary = simulate_fmu(&fmu, Some(&input), &out, &options, None).unwrap();
    assert_eq!(summary.steps, 30);
    assert!(summary.ended_by.is_none());
    let (header, rows) = rows(&out);
    assert_eq!(header, ["time", "z", "y"]);
    assert_eq!(rows.len(), 31);
    let mut x = 0.0;
    for (n, row) in rows.iter().enumerate() {
        let t = n as f64 * 0.001;
        let u = if n <= 10 {
            // fmpy's interpolation weights at t between the rows 0 and 0.01.
            let w0 = (0.01 - t) / 0.01;
            w0 * 0.0 + (1.0 - w0) * 1.0
        } else if n < 20 {
            1.0
        } else {
            3.0
        };
        assert_eq!(row[0], t, "time at {n}");
        assert_eq!(row[1], 2.0 * u, "z at t = {t}");
        assert!(
            (row[2] - x).abs() < 1e-15,
            "y at t = {t}: {} vs {x}",
            row[2]
        );
        x = 2.0 * u + (x - 2.0 * u) * (-0.001f64 / 0.05).exp();
    }
}

#[test]
fn an_input_column_that_is_no_input_is_refused_before_the_output_is_written() {
    let dir = tempfile::tempdir().unwrap();
    let fmu = common::first_order_fmu(dir.path());
    let input = dir.path().join("input.csv");
    std::fs::write(&input, "time,y\n0,1\n").unwrap();
    let out = dir.path().join("out.csv");
    let options = SimulateOptions {
        stop_time: Some(0.01),
        ..SimulateOptions::default()
    };
    let err = simulate_fmu(&fmu, Some(&input), &out, &options, None).unwrap_err();
    assert!(
        err.to_string()
            .contains("input CSV: column \"y\" is not an input of the FMU"),
        "{err}"
    );
    assert!(!out.exists());
}
