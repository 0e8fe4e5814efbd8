//! Algorithms, execution and recording with mock slaves (no FMU).

mod common;

use std::sync::{Arc, Mutex};

use common::mock::{self, Log};
use pgnn_cosim::algorithm::{Algorithm, GaussSeidel, Jacobi, exchange_order};
use pgnn_cosim::execution::{Execution, Experiment, ProgressHook};
use pgnn_cosim::import::Status;
use pgnn_cosim::observer::{CsvObserver, MemoryObserver, RealColumns};
use pgnn_cosim::system::System;
use pgnn_cosim::{Error, Value};

/// source.y -> gain.u, gain.z -> sink.u, declared downstream first so the order has to
/// come from the dependencies, not from the declaration.
fn chain(log: &Log) -> System {
    let mut s = System::new();
    s.add_slave(Box::new(mock::sink("sink", log))).unwrap();
    s.add_slave(Box::new(mock::gain("gain", log))).unwrap();
    s.add_slave(Box::new(mock::source("source", log))).unwrap();
    s.connect("gain.z", "sink.u").unwrap();
    s.connect("source.y", "gain.u").unwrap();
    s
}

fn run_memory(
    system: &mut System,
    algorithm: &mut dyn Algorithm,
    experiment: Experiment,
    columns: &[&str],
) -> MemoryObserver {
    let columns = columns.iter().map(|c| system.resolve(c).unwrap()).collect();
    let mut memory = MemoryObserver::new(columns, 1);
    let mut exec = Execution::new(system, algorithm, experiment);
    exec.observers.push(&mut memory);
    exec.run().unwrap();
    memory
}

#[test]
fn real_columns_record_what_the_memory_observer_records() {
    let log = Log::default();
    let mut system = chain(&log);
    let names = ["sink.u", "source.y", "gain.z", "source.y"];
    let vars: Vec<_> = names.iter().map(|c| system.resolve(c).unwrap()).collect();
    let mut memory = MemoryObserver::new(vars.clone(), 1);
    // Room for fewer points than the run has: the columns grow.
    let mut columns = RealColumns::new(&vars, 3);
    let mut gs = GaussSeidel::new();
    let mut exec = Execution::new(&mut system, &mut gs, TEN_STEPS);
    exec.observers.push(&mut memory);
    exec.observers.push(&mut columns);
    exec.run().unwrap();
    assert_eq!(columns.column(0).len(), 11);
    let data = columns.into_columns();
    for (i, column) in data.iter().enumerate() {
        assert_eq!(*column, memory.real_column(i), "{}", names[i]);
    }
    assert_eq!(data[2][10], 2.0, "gain.z at t = 1");
}

const TEN_STEPS: Experiment = Experiment {
    start: 0.0,
    stop: 1.0,
    step: 0.1,
};

#[test]
fn gauss_seidel_orders_connections_by_declared_feedthrough() {
    let log = Log::default();
    let system = chain(&log);
    assert_eq!(exchange_order(&system).unwrap(), [1, 0]);

    let mut system = chain(&log);
    let mut gs = GaussSeidel::new();
    gs.prepare(&system).unwrap();
    log.lock().unwrap().clear();
    gs.exchange(&mut system).unwrap();
    assert_eq!(
        *log.lock().unwrap(),
        ["get source.y", "set gain.u", "get gain.z", "set sink.u"]
    );
}

#[test]
fn gauss_seidel_passes_values_of_the_same_communication_point() {
    let log = Log::default();
    let mut system = chain(&log);
    let m = run_memory(
        &mut system,
        &mut GaussSeidel::new(),
        TEN_STEPS,
        &["source.y", "sink.u"],
    );
    assert_eq!(m.times.len(), 11);
    for (n, (y, u)) in m.real_column(0).iter().zip(m.real_column(1)).enumerate() {
        let t = n as f64 * 0.1;
        assert_eq!(*y, t, "source.y at step {n}");
        assert_eq!(u, 2.0 * t, "sink.u at step {n}: gain.z of the same point");
    }
}

#[test]
fn jacobi_delays_a_feedthrough_path_by_one_step() {
    let log = Log::default();
    let mut system = chain(&log);
    let m = run_memory(
        &mut system,
        &mut Jacobi::new(),
        TEN_STEPS,
        &["source.y", "gain.u", "sink.u"],
    );
    let (y, gu, su) = (m.real_column(0), m.real_column(1), m.real_column(2));
    for n in 0..y.len() {
        let t = n as f64 * 0.1;
        assert_eq!(y[n], t);
        // gain.u is set from source.y read at the same point (no feedthrough on that path) ...
        assert_eq!(gu[n], t);
        // ... but gain.z was read before gain.u was set: sink.u lags one step.
        let expected = if n == 0 {
            0.0
        } else {
            2.0 * (n - 1) as f64 * 0.1
        };
        assert_eq!(su[n], expected, "sink.u at step {n}");
    }
}

#[test]
fn parallel_jacobi_matches_sequential_jacobi() {
    let log = Log::default();
    let mut a = chain(&log);
    let mut b = chain(&log);
    let ma = run_memory(&mut a, &mut Jacobi::new(), TEN_STEPS, &["sink.u"]);
    let mb = run_memory(&mut b, &mut Jacobi::parallel(), TEN_STEPS, &["sink.u"]);
    assert_eq!(ma.rows, mb.rows);
}

#[test]
fn an_algebraic_loop_names_its_variables_and_jacobi_runs_it() {
    let log = Log::default();
    let build = || {
        let mut s = System::new();
        s.add_slave(Box::new(mock::gain("a", &log))).unwrap();
        s.add_slave(Box::new(mock::gain("b", &log))).unwrap();
        s.connect("a.z", "b.u").unwrap();
        s.connect("b.z", "a.u").unwrap();
        s
    };
    let mut system = build();
    let mut gs = GaussSeidel::new();
    let err = Execution::new(&mut system, &mut gs, TEN_STEPS)
        .run()
        .unwrap_err();
    let Error::AlgebraicLoop { cycle } = &err else {
        panic!("{err}")
    };
    assert_eq!(cycle.len(), 5, "{err}");
    assert_eq!(cycle.first(), cycle.last());
    for v in ["a.u", "a.z", "b.u", "b.z"] {
        assert!(cycle.iter().any(|c| c == v), "{v} missing in {err}");
    }
    let pos = |v: &str| cycle.iter().position(|c| c == v).unwrap();
    // Each input comes right before the output it feeds through.
    assert_eq!(cycle[pos("a.u") + 1], "a.z", "{err}");
    assert_eq!(cycle[pos("b.u") + 1], "b.z", "{err}");
    assert!(
        err.to_string()
            .starts_with("algebraic loop through direct feedthrough: ")
    );

    let mut system = build();
    Execution::new(&mut system, &mut Jacobi::new(), TEN_STEPS)
        .run()
        .unwrap();
}

#[test]
fn a_loop_through_a_state_is_not_algebraic() {
    let log = Log::default();
    let mut s = System::new();
    s.add_slave(Box::new(mock::gain("g", &log))).unwrap();
    s.add_slave(Box::new(mock::delay("d", &log))).unwrap();
    s.connect("g.z", "d.u").unwrap();
    s.connect("d.y", "g.u").unwrap();
    // d.y does not depend on d.u at the same point: d.y is read first.
    assert_eq!(exchange_order(&s).unwrap(), [1, 0]);
}

#[test]
fn time_is_start_plus_n_h_after_a_million_steps() {
    let log = Log::default();
    let src = mock::source("source", &log);
    let steps = Arc::clone(&src.steps);
    let mut s = System::new();
    s.add_slave(Box::new(src)).unwrap();
    let experiment = Experiment {
        start: 0.1,
        stop: 100.1,
        step: 1e-4,
    };
    assert_eq!(experiment.steps().unwrap(), 1_000_000);
    let summary = Execution::new(&mut s, &mut GaussSeidel::new(), experiment)
        .run()
        .unwrap();
    assert_eq!(summary.steps, 1_000_000);
    assert_eq!(summary.end_time, 0.1 + 1e6 * 1e-4);
    let steps = steps.lock().unwrap();
    assert_eq!(steps.len(), 1_000_000);
    let mut accumulated = 0.1;
    let mut drifted = false;
    for (n, &(t, h)) in steps.iter().enumerate() {
        let exact = 0.1 + n as f64 * 1e-4;
        assert_eq!(t, exact, "step {n}");
        assert_eq!(h, (0.1 + (n + 1) as f64 * 1e-4) - exact, "step {n}");
        drifted |= accumulated != exact;
        accumulated += 1e-4;
    }
    // The property is not vacuous: summing h would have drifted from the grid.
    assert!(drifted);
}

#[test]
fn experiment_step_count_rounds_only_near_integers() {
    let e = |start, stop, step| Experiment { start, stop, step };
    assert_eq!(e(0.0, 4.0, 1e-4).steps().unwrap(), 40_000);
    assert_eq!(e(0.0, 0.3, 0.1).steps().unwrap(), 3);
    assert_eq!(e(0.0, 1.0, 0.3).steps().unwrap(), 3);
    assert_eq!(e(1.0, 1.0, 0.1).steps().unwrap(), 0);
    assert!(e(0.0, 1.0, 0.0).steps().is_err());
    assert!(e(0.0, 1.0, -1e-3).steps().is_err());
    assert!(e(2.0, 1.0, 0.1).steps().is_err());
}

#[test]
fn csv_has_an_fmpy_header_the_values_and_decimation() {
    let log = Log::default();
    let mut system = chain(&log);
    let columns = ["source.y", "sink.u"]
        .iter()
        .map(|c| system.resolve(c).unwrap())
        .collect();
    let mut csv = CsvObserver::new(Vec::new(), columns, 3).unwrap();
    let mut gs = GaussSeidel::new();
    let experiment = Experiment {
        start: 0.0,
        stop: 1.0,
        step: 0.125,
    };
    let mut exec = Execution::new(&mut system, &mut gs, experiment);
    exec.observers.push(&mut csv);
    let summary = exec.run().unwrap();
    assert_eq!(summary.steps, 8);
    let text = String::from_utf8(csv.into_inner().unwrap()).unwrap();
    // Steps 0, 3, 6 by decimation, and the last point (8) always.
    assert_eq!(
        text,
        "time,source.y,sink.u\n0.0,0.0,0.0\n0.375,0.375,0.75\n0.75,0.75,1.5\n1.0,1.0,2.0\n"
    );
}

#[test]
fn a_failure_mid_run_keeps_earlier_rows_and_names_fmu_time_and_status() {
    let log = Log::default();
    let mut system = System::new();
    let mut failing = mock::gain("failing", &log);
    failing.fail_at = Some(0.5);
    system
        .add_slave(Box::new(mock::source("source", &log)))
        .unwrap();
    system.add_slave(Box::new(failing)).unwrap();
    system.connect("source.y", "failing.u").unwrap();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("out.csv");
    let columns = vec![system.resolve("failing.z").unwrap()];
    let mut csv = CsvObserver::create(&path, columns, 1).unwrap();
    let mut gs = GaussSeidel::new();
    let mut exec = Execution::new(&mut system, &mut gs, TEN_STEPS);
    exec.observers.push(&mut csv);
    let err = exec.run().unwrap_err();
    assert_eq!(err.status(), Some(Status::Error));
    assert_eq!(
        err.to_string(),
        "at t = 0.5 (step 5): FMU instance 'failing': fmi2DoStep(t=0.5, h=0.10000000000000009) returned fmi2Error"
    );
    // csv is still alive here; the rows must be on disk already.
    let text = std::fs::read_to_string(&path).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 1 + 6, "{text}");
    assert_eq!(lines[0], "time,failing.z");
    assert_eq!(lines[6], "0.5,1.0");
    drop(csv);
}

#[test]
fn start_values_are_set_before_initialization_and_converted() {
    let log = Log::default();
    let mut system = chain(&log);
    let p = system.resolve("sink.p").unwrap();
    let mut gs = GaussSeidel::new();
    let mut exec = Execution::new(
        &mut system,
        &mut gs,
        Experiment {
            start: 0.0,
            stop: 0.0,
            step: 0.1,
        },
    );
    exec.start_values.push((p.clone(), Value::Integer(3)));
    exec.start_values.push((p, Value::Real(4.5)));
    exec.run().unwrap();
    let sets = log
        .lock()
        .unwrap()
        .iter()
        .filter(|l| l.starts_with("set sink.p"))
        .count();
    assert_eq!(sets, 2);
    let mut v = [0.0];
    system.slaves_mut()[0].get_real(&[1], &mut v).unwrap();
    assert_eq!(v[0], 4.5);
}

#[test]
fn progress_is_reported_every_k_steps() {
    let log = Log::default();
    let mut system = chain(&log);
    let seen = Mutex::new(Vec::new());
    let mut record =
        |p: &pgnn_cosim::execution::Progress| seen.lock().unwrap().push((p.step, p.steps, p.time));
    let mut gs = GaussSeidel::new();
    let mut exec = Execution::new(&mut system, &mut gs, TEN_STEPS);
    exec.progress = Some(ProgressHook {
        every: 4,
        callback: &mut record,
    });
    exec.run().unwrap();
    assert_eq!(*seen.lock().unwrap(), [(4, 10, 0.4), (8, 10, 0.8)]);
}

#[test]
fn connections_are_checked_against_the_slaves() {
    let log = Log::default();
    let mut s = System::new();
    s.add_slave(Box::new(mock::source("src", &log))).unwrap();
    s.add_slave(Box::new(mock::gain("g", &log))).unwrap();
    s.add_slave(Box::new(mock::sink("k", &log))).unwrap();
    let err = |s: &mut System, a, b| s.connect(a, b).unwrap_err().to_string();
    assert_eq!(
        err(&mut s, "src.y", "g.z"),
        "connection src.y -> g.z: connects two outputs (src.y and g.z are both outputs)"
    );
    assert_eq!(
        err(&mut s, "g.u", "k.u"),
        "connection g.u -> k.u: connects two inputs (g.u and k.u are both inputs)"
    );
    assert_eq!(
        err(&mut s, "src.x", "g.u"),
        "connection src.x -> g.u: src has no variable \"x\""
    );
    assert_eq!(
        err(&mut s, "nope.y", "g.u"),
        "connection nope.y -> g.u: no component named \"nope\""
    );
    assert_eq!(
        err(&mut s, "src.y", "k.p"),
        "connection src.y -> k.p: the target k.p is parameter, not an input"
    );
    s.connect("src.y", "g.u").unwrap();
    assert_eq!(
        err(&mut s, "g.z", "g.u"),
        "connection g.z -> g.u: g.u is already driven by src.y; an input takes one source"
    );
    assert!(matches!(
        s.add_slave(Box::new(mock::sink("k", &log))),
        Err(Error::Usage { .. })
    ));
}
