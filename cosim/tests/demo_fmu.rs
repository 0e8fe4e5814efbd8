//! The master on fmu-export's demo FMU (`FirstOrder`, built by helper code this crate did
//! not write): alone, against its analytic solution, and in a loop with the C test FMU
//! from an SSP file.

mod common;
use pgnn_cosim::algorithm::GaussSeidel;
use pgnn_cosim::execution::{Execution, Experiment};
use pgnn_cosim::import::Fmu;
use pgnn_cosim::observer::MemoryObserver;
use pgnn_cosim::simulate::{SimulateOptions, simulate_ssp};
use pgnn_cosim::ssp::model::{Component, Connectors, DefaultExperiment};
use pgnn_cosim::ssp::{ConnectorKind, SspConnection, SspConnector, SystemStructure, write_ssp};
use pgnn_cosim::system::System;
use pgnn_cosim::{Value, ValueType};

#[test]
fn the_demo_fmu_alone_follows_its_analytic_solution() {
    let dir = tempfile::tempdir().unwrap();
    let fmu = Fmu::open(common::demo_fmu(dir.path())).unwrap();
    assert_eq!(
        fmu.model_description().guid,
        fmu_export::guid::<fmu_demo::FirstOrder>()
    );
    let mut system = System::new();
    system
        .add_slave(Box::new(fmu.instantiate("demo").unwrap()))
        .unwrap();
    let x = system.resolve("demo.x").unwrap();
    let starts = vec![
        (system.resolve("demo.k").unwrap(), Value::Real(2.0)),
        (system.resolve("demo.T").unwrap(), Value::Real(0.5)),
        (system.resolve("demo.u").unwrap(), Value::Real(1.0)),
    ];
    let mut memory = MemoryObserver::new(vec![x], 1);
    let mut gs = GaussSeidel::new();
    let mut exec = Execution::new(
        &mut system,
        &mut gs,
        Experiment {
            start: 0.0,
            stop: 2.0,
            step: 1e-3,
        },
    );
    exec.start_values = starts;
    exec.observers.push(&mut memory);
    assert_eq!(exec.run().unwrap().steps, 2000);
    for (t, x) in memory.times.iter().zip(memory.real_column(0)) {
        let exact = 2.0 * (1.0 - (-t / 0.5).exp());
        assert!((x - exact).abs() < 1e-12, "t = {t}: {x} vs {exact}");
    }
}

#[test]
fn the_demo_and_the_c_fmu_run_in_a_loop_from_an_ssp() {
    let dir = tempfile::tempdir().unwrap();
    let demo = common::demo_fmu(dir.path());
    let c = common::first_order_fmu_named(dir.path(), "C.fmu");
    let component = |name: &str, source: &str, connectors: Vec<SspConnector>| Component {
        name: name.into(),
        source: source.into(),
        connectors: Connectors { connectors },
        ..Default::default()
    };
    let mut ssd = SystemStructure::new("Mixed");
    ssd.system.elements.components = vec![
        component(
            "demo",
            "resources/Demo.fmu",
            vec![
                SspConnector::new("u", ConnectorKind::Input, ValueType::Real),
                SspConnector::new("x", ConnectorKind::Output, ValueType::Real),
            ],
        ),
        component(
            "c",
            "resources/C.fmu",
            vec![
                SspConnector::new("u", ConnectorKind::Input, ValueType::Real),
                SspConnector::new("y", ConnectorKind::Output, ValueType::Real),
            ],
        ),
    ];
    // A feedback loop demo.x -> c.u, c.y -> demo.u (c's gain -0.5), started by demo.x0 = 1.
    ssd.system.connections.connections = vec![
        SspConnection::new(("demo", "x"), ("c", "u")),
        SspConnection::new(("c", "y"), ("demo", "u")),
    ];
    ssd.default_experiment = Some(DefaultExperiment {
        start_time: Some(0.0),
        stop_time: Some(1.0),
    });
    let ssp = dir.path().join("Mixed.ssp");
    write_ssp(
        &ssp,
        &ssd,
        &[("resources/Demo.fmu", &demo), ("resources/C.fmu", &c)],
    )
    .unwrap();
    let out = dir.path().join("mixed.csv");
    let options = SimulateOptions {
        step: Some(1e-2),
        sets: vec![
            ("demo.x0".into(), "1".into()),
            ("demo.T".into(), "0.2".into()),
            ("c.k".into(), "-0.5".into()),
            ("c.T".into(), "0.1".into()),
        ],
        record: vec!["demo.x".into(), "c.y".into()],
        ..Default::default()
    };
    let summary = simulate_ssp(&ssp, &out, &options, None).unwrap();
    assert_eq!(summary.steps, 100);
    let text = std::fs::read_to_string(&out).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next().unwrap(), "time,demo.x,c.y");
    // Exact sampled-data recurrence of the two lags (no feedthrough on either side).
    let (ed, ec) = ((-0.01f64 / 0.2).exp(), (-0.01f64 / 0.1).exp());
    let (mut d, mut cy) = (1.0f64, 0.0f64);
    let mut n = 0;
    for line in lines {
        let f: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        assert!(
            (f[1] - d).abs() < 1e-12 && (f[2] - cy).abs() < 1e-12,
            "step {n}: {line} vs {d}, {cy}"
        );
        let (ud, uc) = (cy, d);
        d = ud + (d - ud) * ed;
        cy = -0.5 * uc + (cy + 0.5 * uc) * ec;
        n += 1;
    }
    assert_eq!(n, 101);
}

/// `fmi2GetBooleanStatus(fmi2Terminated)` through the importer: false while the demo runs,
/// true once it discarded a step (its state would overflow), and no answer (`None`) from
/// an FMU that answers fmi2Discard, as the C test FMU does.
#[test]
fn boolean_status_says_whether_the_fmu_terminated_itself() {
    use pgnn_cosim::import::{Fmi2StatusKind, InstanceState, Status};

    let dir = tempfile::tempdir().unwrap();
    let fmu = Fmu::open(common::demo_fmu(dir.path())).unwrap();
    let mut inst = fmu.instantiate("discarding").unwrap();
    let err = inst.boolean_status(Fmi2StatusKind::TERMINATED).unwrap_err();
    assert!(
        matches!(
            err,
            pgnn_cosim::Error::Instance(pgnn_cosim::InstanceError::CallSequence { .. })
        ),
        "{err}"
    );
    inst.set_real(&[fmu_demo::VR_K, fmu_demo::VR_U], &[1e300, 1e300])
        .unwrap();
    inst.setup_experiment(0.0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
    assert_eq!(
        inst.boolean_status(Fmi2StatusKind::TERMINATED).unwrap(),
        Some(false)
    );
    let discarded = inst.do_step(0.0, 0.1).unwrap_err();
    assert_eq!(discarded.status(), Some(Status::Discard));
    assert_eq!(inst.state(), InstanceState::StepMode);
    assert_eq!(
        inst.boolean_status(Fmi2StatusKind::TERMINATED).unwrap(),
        Some(true)
    );
    // The demo answers fmi2LastSuccessfulTime only through fmi2GetRealStatus.
    assert_eq!(
        inst.boolean_status(Fmi2StatusKind::LAST_SUCCESSFUL_TIME)
            .unwrap(),
        None
    );

    let c_fmu = Fmu::open(common::first_order_fmu(dir.path())).unwrap();
    let mut lag = c_fmu.instantiate("lag").unwrap();
    lag.setup_experiment(0.0, None).unwrap();
    lag.enter_initialization_mode().unwrap();
    lag.exit_initialization_mode().unwrap();
    assert_eq!(
        lag.boolean_status(Fmi2StatusKind::TERMINATED).unwrap(),
        None
    );
}

/// After fmi2Error the importer keeps to the standard's state machine: gets still reach
/// the FMU, sets and steps are refused before they do.
#[test]
fn after_an_error_only_reads_reach_the_fmu() {
    use pgnn_cosim::import::InstanceState;

    let dir = tempfile::tempdir().unwrap();
    let fmu = Fmu::open(common::first_order_fmu(dir.path())).unwrap();
    let mut inst = fmu.instantiate("failing").unwrap();
    inst.set_real(&[5], &[0.0]).unwrap();
    inst.setup_experiment(0.0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.set_real(&[0], &[1.0]).unwrap();
    inst.exit_initialization_mode().unwrap();
    inst.do_step(0.0, 0.125).unwrap_err();
    assert_eq!(inst.state(), InstanceState::Error);
    let mut y = [f64::NAN];
    inst.get_real(&[1], &mut y).unwrap();
    assert_eq!(y, [0.0], "the output before the failed step");
    for err in [
        inst.set_real(&[0], &[2.0]).unwrap_err(),
        inst.do_step(0.0, 0.125).unwrap_err(),
        inst.terminate().unwrap_err(),
    ] {
        assert!(
            matches!(
                err,
                pgnn_cosim::Error::Instance(pgnn_cosim::InstanceError::CallSequence { .. })
            ),
            "{err}"
        );
    }
}

#[test]
fn a_demo_fmu_that_discards_and_terminates_ends_the_run_at_the_last_completed_point() {
    // FirstOrder discards a step whose state overflows and then reports fmi2Terminated:
    // with k = 1e308, the step from the point where the input passes 1.8 overflows.
    let dir = tempfile::tempdir().unwrap();
    let fmu = Fmu::open(common::demo_fmu(dir.path())).unwrap();
    let log = common::mock::Log::default();
    let mut system = System::new();
    system
        .add_slave(Box::new(common::mock::source("ramp", &log)))
        .unwrap();
    system
        .add_slave(Box::new(fmu.instantiate("demo").unwrap()))
        .unwrap();
    system.connect("ramp.y", "demo.u").unwrap();
    let columns = vec![
        system.resolve("ramp.y").unwrap(),
        system.resolve("demo.x").unwrap(),
    ];
    let k = system.resolve("demo.k").unwrap();
    let mut memory = MemoryObserver::new(columns, 1);
    let mut gs = GaussSeidel::new();
    let experiment = Experiment {
        start: 0.0,
        stop: 3.0,
        step: 0.1,
    };
    let mut exec = Execution::new(&mut system, &mut gs, experiment);
    exec.start_values = vec![(k, Value::Real(1e308))];
    exec.observers.push(&mut memory);
    let summary = exec.run().unwrap();
    let end = experiment.time(18);
    assert_eq!((summary.steps, summary.end_time), (18, end));
    let ended = summary.ended_by.unwrap();
    assert_eq!((ended.slave.as_str(), ended.time), ("demo", end));
    assert!(
        ended.reason.starts_with(&format!(
            "fmi2DoStep(t={end}, h={}) returned fmi2Discard: fmi2DoStep: state overflows",
            experiment.time(19) - end
        )),
        "{}",
        ended.reason
    );
    // Every row up to the end, the state finite in each.
    let times: Vec<f64> = (0..=18).map(|n| experiment.time(n)).collect();
    assert_eq!(memory.times, times);
    assert_eq!(memory.real_column(0), times);
    assert!(memory.real_column(1).iter().all(|x| x.is_finite()));
    assert!(memory.real_column(1)[18] > 1e307, "the state was growing");
}
