//! The isolating proxy against the real host ([`pgnn_cosim::isolate::serve_stdio`]): this
//! test binary is its own host (started with [`SERVE`], it serves one FMU instance on its
//! stdin and stdout), so the crate's own tests see the whole protocol, not only hosts that
//! are no hosts (tests/isolate.rs). Without the libtest harness, whose output on stdout
//! would corrupt the frames; `main` runs the checks and prints their tally.
//!
//! - A loop of two C FMUs (`src.y -> dst.u`, `dst.z -> src.u`, `z` feeding `u` through as
//!   the controller's output feeds its input through) gives the in-process results bit for
//!   bit with Gauss-Seidel and Jacobi, and the exchange costs the frames counted below.
//! - Call by call, sets between steps, values read back, an output read after a set of the
//!   input it depends on, a tunable parameter, Strings, a failing get and a failing set
//!   answer as the in-process instance does.

mod common;

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::Path;
use std::sync::Arc;

use pgnn_cosim::algorithm::{Algorithm, GaussSeidel, Jacobi};
use pgnn_cosim::execution::{Execution, Experiment};
use pgnn_cosim::import::{Fmu, InstantiateOptions, OpenOptions};
use pgnn_cosim::isolate::{HostCommand, IsolatedSlave, Traffic, UnpackedFmu};
use pgnn_cosim::observer::MemoryObserver;
use pgnn_cosim::simulate::all_outputs;
use pgnn_cosim::system::System;
use pgnn_cosim::{Slave, Value, ValueType};

/// The argument that makes this binary a host.
const SERVE: &str = "--serve-fmu-host";

fn host() -> HostCommand {
    HostCommand::current_exe(&[SERVE]).unwrap()
}

fn isolated(fmu: &Path, name: &str) -> IsolatedSlave {
    let unpacked = Arc::new(UnpackedFmu::open_with(fmu, &OpenOptions::default()).unwrap());
    IsolatedSlave::start(unpacked, name, InstantiateOptions::default(), &host()).unwrap()
}

/// The loop's system, its slaves in process or isolated; the isolated slaves' traffic.
fn loop_system(fmu: &Path, isolate: bool) -> (System, Vec<Arc<Traffic>>) {
    let mut system = System::new();
    let mut traffic = Vec::new();
    for name in ["src", "dst"] {
        let slave: Box<dyn Slave> = if isolate {
            let s = isolated(fmu, name);
            traffic.push(s.traffic());
            Box::new(s)
        } else {
            Box::new(Fmu::open(fmu).unwrap().instantiate(name).unwrap())
        };
        system.add_slave(slave).unwrap();
    }
    system.connect("src.y", "dst.u").unwrap();
    system.connect("dst.z", "src.u").unwrap();
    (system, traffic)
}

const STEPS: u64 = 200;

/// Every output of the loop at every point, and the frames per step when isolated.
fn run_loop(fmu: &Path, isolate: bool, algorithm: &mut dyn Algorithm) -> (Vec<Vec<Value>>, f64) {
    let (mut system, traffic) = loop_system(fmu, isolate);
    // Every output but the String one, the unpacked folder's (another one each run).
    let columns = all_outputs(&system)
        .into_iter()
        .filter(|c| c.value_type != ValueType::String)
        .collect();
    let mut observer = MemoryObserver::new(columns, 1);
    let experiment = Experiment {
        start: 0.0,
        stop: STEPS as f64 * 1e-3,
        step: 1e-3,
    };
    let start_values = vec![
        (system.resolve("src.x0").unwrap(), Value::Real(0.5)),
        (system.resolve("dst.k").unwrap(), Value::Real(-0.7)),
        (system.resolve("src.T").unwrap(), Value::Real(0.05)),
    ];
    let before: u64 = traffic.iter().map(|t| t.messages()).sum();
    let mut exec = Execution::new(&mut system, algorithm, experiment);
    exec.start_values = start_values;
    exec.observers.push(&mut observer);
    let summary = exec.run().unwrap();
    assert_eq!(summary.steps, STEPS);
    let frames: u64 = traffic.iter().map(|t| t.messages()).sum::<u64>() - before;
    (observer.rows, frames as f64 / STEPS as f64)
}

/// Bit for bit, NaN and signed zeros included.
fn bits(rows: &[Vec<Value>]) -> Vec<Vec<String>> {
    rows.iter()
        .map(|r| {
            r.iter()
                .map(|v| match v {
                    Value::Real(x) => format!("{:016x}", x.to_bits()),
                    other => format!("{other:?}"),
                })
                .collect()
        })
        .collect()
}

fn a_loop_isolated_equals_in_process_bit_for_bit() {
    let dir = tempfile::tempdir().unwrap();
    let fmu = common::first_order_fmu(dir.path());
    type Build = fn() -> Box<dyn Algorithm>;
    let algorithms: [(&str, Build, f64); 2] = [
        ("gauss-seidel", || Box::new(GaussSeidel::new()), 10.0),
        ("jacobi", || Box::new(Jacobi::new()), 10.0),
    ];
    for (name, algorithm, most) in algorithms {
        let (in_process, _) = run_loop(&fmu, false, algorithm().as_mut());
        let (isolated, per_step) = run_loop(&fmu, true, algorithm().as_mut());
        assert_eq!(in_process.len(), STEPS as usize + 1);
        // The loop moves: the comparison is not one of constants.
        let y = |rows: &[Vec<Value>], i: usize| match rows[i][0] {
            Value::Real(x) => x,
            _ => f64::NAN,
        };
        assert!((y(&in_process, 0) - y(&in_process, STEPS as usize)).abs() > 1e-3);
        assert!(
            bits(&in_process) == bits(&isolated),
            "{name}: the rows differ"
        );
        eprintln!("{name}: {per_step:.2} frames per step (requests and replies)");
        // Per step and slave: a step and its answer, a set unanswered, and a get and its
        // answer, because the set made z stale (both algorithms read z after the set of u:
        // Gauss-Seidel dst.z to set src.u, then the recording src.z; Jacobi both for the
        // recording); and the start, initialization and end, some 16 frames a slave.
        assert!(per_step <= most + 0.2, "{name}: {per_step} frames per step");
    }
}

/// The same calls on an in-process instance and an isolated one give the same answers.
fn call_by_call_as_in_process() {
    let dir = tempfile::tempdir().unwrap();
    let fmu = common::first_order_fmu(dir.path());
    let mut slaves: Vec<Box<dyn Slave>> = vec![
        Box::new(Fmu::open(&fmu).unwrap().instantiate("lag").unwrap()),
        Box::new(isolated(&fmu, "lag")),
    ];
    let mut answers: Vec<Vec<String>> = Vec::new();
    for slave in &mut slaves {
        let mut seen = Vec::new();
        let mut note = |what: &str, v: String| seen.push(format!("{what}: {v}"));
        // y, z and steps are what the run reads; u, hold and the label are read later
        // without being exposed.
        use pgnn_cosim::ValueType::{Integer, Real};
        slave
            .expose_for_getting(&[(Real, 1), (Real, 6), (Integer, 0)])
            .unwrap();
        slave.setup_experiment(0.0, Some(1.0)).unwrap();
        slave.set_real(&[2, 3], &[0.8, 0.05]).unwrap();
        slave.enter_initialization_mode().unwrap();
        slave.exit_initialization_mode().unwrap();
        let mut r = [0.0; 3];
        for k in 0..20 {
            let t = f64::from(k) * 0.01;
            slave.set_real(&[0], &[1.0 + 0.1 * f64::from(k)]).unwrap();
            // z = k u at once (direct feedthrough), y after the step.
            slave.get_real(&[6, 1], &mut r[..2]).unwrap();
            note("z y after set", format!("{:?}", &r[..2]));
            slave.get_real(&[0], &mut r[..1]).unwrap();
            note("u read back", format!("{:?}", r[0]));
            if k == 5 {
                slave.set_boolean(&[0], &[true]).unwrap();
                let mut hold = [false];
                slave.get_boolean(&[0], &mut hold).unwrap();
                note("hold", format!("{hold:?}"));
            }
            if k == 12 {
                slave.set_boolean(&[0], &[false]).unwrap();
            }
            let outcome = slave.do_step(t, 0.01).unwrap();
            note("step", format!("{outcome:?}"));
            slave.get_real(&[1, 6, 1], &mut r).unwrap();
            note("y z y", format!("{r:?}"));
            let mut steps = [0];
            slave.get_integer(&[0], &mut steps).unwrap();
            note("steps", format!("{steps:?}"));
            if k % 7 == 0 {
                note("strings", format!("{:?}", slave.get_string(&[0]).unwrap()));
            }
        }
        // A fixed parameter after initialization: the set fails; isolated, its answer
        // comes with the next call.
        let failed = slave.set_real(&[2], &[0.1]);
        let err = match failed {
            Err(e) => e,
            Ok(()) => slave.do_step(0.2, 0.01).unwrap_err(),
        };
        note("bad set", err.to_string());
        // A get the FMU refuses: its error, as in process.
        let err = slave.get_real(&[99], &mut r[..1]).unwrap_err();
        note("bad get", err.to_string());
        answers.push(seen);
    }
    assert!(answers[0].len() > 100);
    for (a, b) in answers[0].iter().zip(&answers[1]) {
        assert_eq!(a, b);
    }
    assert_eq!(answers[0].len(), answers[1].len());
    assert!(
        answers[0][answers[0].len() - 2].contains("fixed after initialization"),
        "{:?}",
        &answers[0][answers[0].len() - 2..]
    );
}

fn main() {
    if std::env::args().nth(1).as_deref() == Some(SERVE) {
        pgnn_cosim::isolate::serve_stdio().expect("the host's pipes");
        return;
    }
    let tests: [(&str, fn()); 2] = [
        (
            "a_loop_isolated_equals_in_process_bit_for_bit",
            a_loop_isolated_equals_in_process_bit_for_bit,
        ),
        ("call_by_call_as_in_process", call_by_call_as_in_process),
    ];
    let filter = std::env::args().skip(1).find(|a| !a.starts_with('-'));
    let (mut passed, mut failed) = (0, 0);
    for (name, test) in tests {
        if filter.as_deref().is_some_and(|f| !name.contains(f)) {
            continue;
        }
        match catch_unwind(AssertUnwindSafe(test)) {
            Ok(()) => {
                println!("test {name} ... ok");
                passed += 1;
            }
            Err(_) => {
                println!("test {name} ... FAILED");
                failed += 1;
            }
        }
    }
    println!("{passed} passed, {failed} failed");
    if failed > 0 {
        std::process::exit(1);
    }
}
