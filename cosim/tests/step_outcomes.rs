//! What the execution does with a slave's step outcome (mock slaves, no FMU): a slave that
//! terminates ends the run cleanly at the last completed communication point with every
//! row up to there; one that discards without terminating is an error naming it and the
//! time, with the rows up to there kept.

mod common;

use common::mock::{self, Log, Mock};
use pgnn_cosim::algorithm::{Algorithm, GaussSeidel, Jacobi};
use pgnn_cosim::execution::{EndedBy, Execution, Experiment, Summary};
use pgnn_cosim::import::Status;
use pgnn_cosim::observer::{CsvObserver, MemoryObserver, Observer, SystemView};
use pgnn_cosim::system::System;
use pgnn_cosim::{Result, Value};

const TEN_STEPS: Experiment = Experiment {
    start: 0.0,
    stop: 1.0,
    step: 0.1,
};

/// source.y -> middle.u, middle.z (= 2 middle.u) -> sink.u; the middle slave configured by
/// `configure`.
fn system(log: &Log, configure: impl FnOnce(&mut Mock)) -> System {
    let mut middle = mock::gain("middle", log);
    configure(&mut middle);
    let mut s = System::new();
    s.add_slave(Box::new(mock::source("source", log))).unwrap();
    s.add_slave(Box::new(middle)).unwrap();
    s.add_slave(Box::new(mock::sink("sink", log))).unwrap();
    s.connect("source.y", "middle.u").unwrap();
    s.connect("middle.z", "sink.u").unwrap();
    s
}

/// Runs with a memory and a CSV observer; the result, the memory and the CSV text as it is
/// on disk when the run returns.
fn run(
    system: &mut System,
    algorithm: &mut dyn Algorithm,
) -> (Result<Summary>, MemoryObserver, String) {
    let columns: Vec<_> = ["source.y", "middle.z"]
        .iter()
        .map(|c| system.resolve(c).unwrap())
        .collect();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("out.csv");
    let mut memory = MemoryObserver::new(columns.clone(), 1);
    let mut csv = CsvObserver::create(&path, columns, 1).unwrap();
    let mut exec = Execution::new(system, algorithm, TEN_STEPS);
    exec.observers.push(&mut memory);
    exec.observers.push(&mut csv);
    let result = exec.run();
    // `csv` is alive here: what is on disk was flushed by the run.
    let text = std::fs::read_to_string(&path).unwrap();
    drop(csv);
    (result, memory, text)
}

/// The rows t = 0, 0.1, ..., 0.5 of the chain: source.y = t, middle.z = 2t.
fn assert_rows_up_to_half(memory: &MemoryObserver, csv: &str) {
    let times: Vec<f64> = (0..=5).map(|n| TEN_STEPS.time(n)).collect();
    assert_eq!(memory.times, times);
    assert_eq!(memory.real_column(0), times);
    let doubled: Vec<f64> = times.iter().map(|t| 2.0 * t).collect();
    assert_eq!(memory.real_column(1), doubled);
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 1 + 6, "{csv}");
    assert_eq!(lines[0], "time,source.y,middle.z");
    assert_eq!(lines[6], "0.5,0.5,1.0");
}

#[test]
fn a_slave_that_terminates_ends_the_run_at_the_last_completed_point_with_every_row() {
    let algorithms: [(&str, Box<dyn Algorithm>); 3] = [
        ("gauss-seidel", Box::new(GaussSeidel::new())),
        ("jacobi", Box::new(Jacobi::new())),
        ("parallel jacobi", Box::new(Jacobi::parallel())),
    ];
    for (name, mut algorithm) in algorithms {
        let log = Log::default();
        let mut s = system(&log, |m| m.terminate_at = Some(0.5));
        let (result, memory, csv) = run(&mut s, algorithm.as_mut());
        let summary = result.unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(summary.steps, 5, "{name}");
        assert_eq!(summary.end_time, 0.5, "{name}");
        assert_eq!(
            summary.ended_by,
            Some(EndedBy {
                slave: "middle".into(),
                time: 0.5,
                reason: "mock ends at t = 0.5".into(),
            }),
            "{name}"
        );
        assert!(
            summary.to_string().ends_with(
                "; ended at t = 0.5 by 'middle', which terminated (mock ends at t = 0.5)"
            ),
            "{summary}"
        );
        assert_rows_up_to_half(&memory, &csv);
        // Every slave is terminated, the one that ended the run too.
        let log = log.lock().unwrap();
        for slave in ["source", "middle", "sink"] {
            let terminate = format!("terminate {slave}");
            assert_eq!(
                log.iter().filter(|l| **l == terminate).count(),
                1,
                "{name}: {log:?}"
            );
        }
        // Gauss-Seidel and sequential Jacobi step the slaves in order and stop at the one
        // that ended: the sink is not stepped from 0.5.
        let sink_steps = log.iter().filter(|l| *l == "step sink").count();
        let expected = if name == "parallel jacobi" { 6 } else { 5 };
        assert_eq!(sink_steps, expected, "{name}");
    }
}

#[test]
fn a_slave_that_terminates_at_the_start_ends_the_run_with_the_first_row() {
    let log = Log::default();
    let mut s = system(&log, |m| m.terminate_at = Some(0.0));
    let (result, memory, csv) = run(&mut s, &mut GaussSeidel::new());
    let summary = result.unwrap();
    assert_eq!((summary.steps, summary.end_time), (0, 0.0));
    assert_eq!(summary.ended_by.unwrap().time, 0.0);
    assert_eq!(memory.times, [0.0]);
    assert_eq!(csv, "time,source.y,middle.z\n0.0,0.0,0.0\n");
}

#[test]
fn a_slave_that_discards_without_terminating_is_an_error_naming_it_and_the_time() {
    let algorithms: [(&str, Box<dyn Algorithm>); 2] = [
        ("gauss-seidel", Box::new(GaussSeidel::new())),
        ("parallel jacobi", Box::new(Jacobi::parallel())),
    ];
    for (name, mut algorithm) in algorithms {
        let log = Log::default();
        let mut s = system(&log, |m| m.discard_at = Some(0.5));
        let (result, memory, csv) = run(&mut s, algorithm.as_mut());
        let err = result.unwrap_err();
        assert_eq!(err.status(), Some(Status::Discard), "{name}");
        assert_eq!(
            err.to_string(),
            "at t = 0.5 (step 5): FMU instance 'middle' did not complete the step (fmi2Discard) and has not terminated: mock discards at t = 0.5",
            "{name}"
        );
        assert_rows_up_to_half(&memory, &csv);
    }
}

#[test]
fn an_error_beats_a_termination_and_the_first_slave_in_order_is_reported() {
    // Parallel Jacobi steps every slave; the outcome is the first error, else the first
    // slave (in system order) that did not complete.
    let log = Log::default();
    let mut s = System::new();
    let mut ender = mock::source("ender", &log);
    ender.terminate_at = Some(0.3);
    let mut discarder = mock::source("discarder", &log);
    discarder.discard_at = Some(0.3);
    s.add_slave(Box::new(ender)).unwrap();
    s.add_slave(Box::new(discarder)).unwrap();
    let summary = Execution::new(&mut s, &mut Jacobi::parallel(), TEN_STEPS)
        .run()
        .unwrap();
    assert_eq!(summary.ended_by.unwrap().slave, "ender");
    assert_eq!(summary.end_time, TEN_STEPS.time(3));

    let log = Log::default();
    let mut s = System::new();
    let mut ender = mock::source("ender", &log);
    ender.terminate_at = Some(0.3);
    let mut failing = mock::source("failing", &log);
    failing.fail_at = Some(0.3);
    s.add_slave(Box::new(ender)).unwrap();
    s.add_slave(Box::new(failing)).unwrap();
    let err = Execution::new(&mut s, &mut Jacobi::parallel(), TEN_STEPS)
        .run()
        .unwrap_err();
    assert_eq!(err.status(), Some(Status::Error));
    assert!(err.to_string().contains("'failing'"), "{err}");
}

/// Records what an observer can learn through its view.
#[derive(Default)]
struct Inspector {
    seen: Vec<(f64, bool, Vec<String>, Value)>,
}

impl Observer for Inspector {
    fn observe(&mut self, system: &mut SystemView<'_>) -> Result<()> {
        let names = system
            .slave_names()
            .iter()
            .enumerate()
            .flat_map(|(i, slave)| {
                system
                    .variables(i)
                    .iter()
                    .map(move |v| format!("{slave}.{}", v.name))
            })
            .collect();
        let z = system.resolve("middle.z")?;
        let value = system.get(&z)?;
        self.seen
            .push((system.time(), system.point().last, names, value));
        Ok(())
    }
    fn flush(&mut self) -> Result<()> {
        Ok(())
    }
}

#[test]
fn observers_read_names_values_and_time_through_the_view() {
    let log = Log::default();
    let mut s = system(&log, |_| {});
    let mut inspector = Inspector::default();
    let mut gs = GaussSeidel::new();
    let mut exec = Execution::new(&mut s, &mut gs, TEN_STEPS);
    exec.observers.push(&mut inspector);
    exec.run().unwrap();
    assert_eq!(inspector.seen.len(), 11);
    let (time, last, names, value) = &inspector.seen[10];
    assert_eq!((*time, *last), (1.0, true));
    assert_eq!(
        *names,
        ["source.y", "middle.u", "middle.z", "sink.u", "sink.p"]
    );
    assert_eq!(*value, Value::Real(2.0));
    assert!(inspector.seen[..10].iter().all(|s| !s.1));
    let times: Vec<f64> = inspector.seen.iter().map(|s| s.0).collect();
    let expected: Vec<f64> = (0..=10).map(|n| TEN_STEPS.time(n)).collect();
    assert_eq!(times, expected);
}
