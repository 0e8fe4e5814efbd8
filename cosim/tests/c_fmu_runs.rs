//! The master on the C test FMU: alone, in loops, with both algorithms, and failing
//! mid-run, checked against the exact discrete solution.

mod common;

use pgnn_cosim::algorithm::{GaussSeidel, Jacobi};
use pgnn_cosim::execution::{Execution, Experiment};
use pgnn_cosim::import::{Fmu, Status};
use pgnn_cosim::observer::{CsvObserver, MemoryObserver};
use pgnn_cosim::system::System;
use pgnn_cosim::{Error, Value};

fn system_of(fmu: &Fmu, names: &[&str]) -> System {
    let mut s = System::new();
    for n in names {
        s.add_slave(Box::new(fmu.instantiate(n).unwrap())).unwrap();
    }
    s
}

fn set(system: &System, name: &str, x: f64) -> (pgnn_cosim::system::VarRef, Value) {
    (system.resolve(name).unwrap(), Value::Real(x))
}

const H: f64 = 1e-3;
const RUN: Experiment = Experiment {
    start: 0.0,
    stop: 0.5,
    step: H,
};

#[test]
fn one_lag_alone_follows_the_analytic_step_response() {
    let dir = tempfile::tempdir().unwrap();
    let fmu = Fmu::open(common::first_order_fmu(dir.path())).unwrap();
    let mut system = system_of(&fmu, &["lag"]);
    let y = system.resolve("lag.y").unwrap();
    let mut memory = MemoryObserver::new(vec![y], 1);
    let mut gs = GaussSeidel::new();
    let starts = vec![
        set(&system, "lag.k", 3.0),
        set(&system, "lag.T", 0.05),
        set(&system, "lag.u", 2.0),
    ];
    let mut exec = Execution::new(&mut system, &mut gs, RUN);
    exec.start_values = starts;
    exec.observers.push(&mut memory);
    let summary = exec.run().unwrap();
    assert_eq!(summary.steps, 500);
    let ys = memory.real_column(0);
    assert_eq!(ys.len(), 501);
    for (t, y) in memory.times.iter().zip(&ys) {
        let exact = common::first_order_exact(3.0, 2.0, 0.05, 0.0, *t);
        assert!((y - exact).abs() < 1e-12, "t = {t}: {y} vs {exact}");
    }
}

/// Two lags in a feedback loop, a.u = b.y and b.u = a.y: no feedthrough, so both
/// algorithms give the exact sampled-data recurrence.
fn feedback_loop(jacobi: bool) -> Vec<(f64, f64)> {
    let dir = tempfile::tempdir().unwrap();
    let fmu = Fmu::open(common::first_order_fmu(dir.path())).unwrap();
    let mut system = system_of(&fmu, &["a", "b"]);
    system.connect("b.y", "a.u").unwrap();
    system.connect("a.y", "b.u").unwrap();
    let columns = vec![
        system.resolve("a.y").unwrap(),
        system.resolve("b.y").unwrap(),
    ];
    let mut memory = MemoryObserver::new(columns, 1);
    let starts = vec![
        set(&system, "a.x0", 1.0),
        set(&system, "a.T", 0.02),
        set(&system, "b.k", -1.0),
        set(&system, "b.T", 0.03),
    ];
    let mut gs = GaussSeidel::new();
    let mut jac = Jacobi::new();
    let algorithm: &mut dyn pgnn_cosim::algorithm::Algorithm =
        if jacobi { &mut jac } else { &mut gs };
    let mut exec = Execution::new(&mut system, algorithm, RUN);
    exec.start_values = starts;
    exec.observers.push(&mut memory);
    exec.run().unwrap();
    memory
        .real_column(0)
        .into_iter()
        .zip(memory.real_column(1))
        .collect()
}

#[test]
fn a_feedback_loop_of_two_lags_matches_the_exact_recurrence() {
    let gs = feedback_loop(false);
    let (ea, eb) = ((-H / 0.02f64).exp(), (-H / 0.03f64).exp());
    let (mut a, mut b) = (1.0f64, 0.0f64);
    for (n, (ya, yb)) in gs.iter().enumerate() {
        assert!(
            (ya - a).abs() < 1e-14 && (yb - b).abs() < 1e-14,
            "step {n}: ({ya}, {yb}) vs ({a}, {b})"
        );
        let (ua, ub) = (b, a);
        a = ua + (a - ua) * ea;
        b = -ub + (b + ub) * eb;
    }
    // The loop did something: b was driven negative by a, and a was pulled down by b.
    assert!(gs.iter().any(|p| p.1 < -0.1));
    assert!(gs[100].0.abs() < 0.1, "{:?}", gs[100]);
    // Without feedthrough, Jacobi exchanges exactly the same values.
    assert_eq!(feedback_loop(true), gs);
}

#[test]
fn a_feedthrough_chain_separates_gauss_seidel_from_jacobi() {
    let run = |jacobi: bool| {
        let dir = tempfile::tempdir().unwrap();
        let fmu = Fmu::open(common::first_order_fmu(dir.path())).unwrap();
        let mut system = system_of(&fmu, &["src", "mid", "dst"]);
        // src.y (a lag) -> mid.u; mid.z = k*u (feedthrough) -> dst.u.
        system.connect("mid.z", "dst.u").unwrap();
        system.connect("src.y", "mid.u").unwrap();
        let columns = vec![
            system.resolve("src.y").unwrap(),
            system.resolve("dst.u").unwrap(),
        ];
        let mut memory = MemoryObserver::new(columns, 1);
        let starts = vec![set(&system, "src.u", 1.0), set(&system, "mid.k", 4.0)];
        let mut gs = GaussSeidel::new();
        let mut jac = Jacobi::new();
        let algorithm: &mut dyn pgnn_cosim::algorithm::Algorithm =
            if jacobi { &mut jac } else { &mut gs };
        let mut exec = Execution::new(&mut system, algorithm, RUN);
        exec.start_values = starts;
        exec.observers.push(&mut memory);
        exec.run().unwrap();
        (memory.real_column(0), memory.real_column(1))
    };
    let (src, dst_gs) = run(false);
    let (src_j, dst_j) = run(true);
    assert_eq!(src, src_j);
    for n in 0..src.len() {
        assert_eq!(dst_gs[n], 4.0 * src[n], "Gauss-Seidel, step {n}");
        let delayed = if n == 0 { 0.0 } else { 4.0 * src[n - 1] };
        assert_eq!(dst_j[n], delayed, "Jacobi, step {n}");
    }
    assert!(src[10] > 0.0);
}

#[test]
fn a_feedthrough_cycle_between_fmus_is_an_algebraic_loop() {
    let dir = tempfile::tempdir().unwrap();
    let fmu = Fmu::open(common::first_order_fmu(dir.path())).unwrap();
    let mut system = system_of(&fmu, &["p", "q"]);
    system.connect("p.z", "q.u").unwrap();
    system.connect("q.z", "p.u").unwrap();
    let mut gs = GaussSeidel::new();
    let err = Execution::new(&mut system, &mut gs, RUN).run().unwrap_err();
    assert_eq!(
        err.to_string(),
        "algebraic loop through direct feedthrough: p.z -> q.u -> q.z -> p.u -> p.z"
    );
}

#[test]
fn an_fmu_failing_mid_run_leaves_a_csv_of_every_earlier_step() {
    let dir = tempfile::tempdir().unwrap();
    let fmu = Fmu::open(common::first_order_fmu(dir.path())).unwrap();
    let mut system = system_of(&fmu, &["src", "bad"]);
    system.connect("src.y", "bad.u").unwrap();
    let csv_path = dir.path().join("run.csv");
    let columns = vec![
        system.resolve("src.y").unwrap(),
        system.resolve("bad.z").unwrap(),
    ];
    let mut csv = CsvObserver::create(&csv_path, columns, 1).unwrap();
    let starts = vec![
        set(&system, "src.u", 1.0),
        set(&system, "bad.fail_at", 0.25),
    ];
    let mut gs = GaussSeidel::new();
    let mut exec = Execution::new(&mut system, &mut gs, RUN);
    exec.start_values = starts;
    exec.observers.push(&mut csv);
    let err = exec.run().unwrap_err();
    assert_eq!(err.status(), Some(Status::Error));
    let Error::Run { step, time, .. } = &err else {
        panic!("{err}")
    };
    assert_eq!((*step, *time), (250, 0.25));
    let msg = err.to_string();
    for part in [
        "at t = 0.25 (step 250)",
        "'bad'",
        "fmi2DoStep(t=0.25",
        "fmi2Error",
        "failure requested by fail_at = 0.25 at t = 0.25",
    ] {
        assert!(msg.contains(part), "{part:?} missing in: {msg}");
    }
    let text = std::fs::read_to_string(&csv_path).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines[0], "time,src.y,bad.z");
    assert_eq!(lines.len(), 1 + 251, "rows for steps 0..=250");
    assert!(lines[251].starts_with("0.25,"), "{}", lines[251]);
}
