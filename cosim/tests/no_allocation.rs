//! A communication step of the master allocates nothing once the run is set up: the
//! exchange (Gauss-Seidel and Jacobi, connected outputs read in one call per slave), the
//! steps and the CSV recording, with fmu-export's demo FMU loaded from its cdylib and
//! with plain in-process slaves.
//!
//! The allocations are counted by the `#[global_allocator]` below, per thread (the harness
//! runs other tests on other threads). A cdylib loaded with `dlopen` has its own
//! allocator, so what is counted is the master's side of every call, which is what this
//! crate controls. An observer after the CSV notes the count at every communication
//! point; from the second point on it must not move. The values are checked too, so a
//! loop that allocates nothing but exchanges the wrong values fails, and the last test shows
//! that the probe does count a slave that allocates.

mod common;

use fmi2_testkit::counting_alloc::{Counting, allocations};
use pgnn_cosim::algorithm::{Algorithm, GaussSeidel, Jacobi};
use pgnn_cosim::execution::{Execution, Experiment};
use pgnn_cosim::import::Fmu;
use pgnn_cosim::observer::{CsvObserver, Observer, SystemView};
use pgnn_cosim::system::{System, VarRef};
use pgnn_cosim::{Causality, Result, Slave, StepOutcome, Value, ValueType, VariableInfo};

/// Counts this thread's allocations (see the testkit's module).
#[global_allocator]
static ALLOCATOR: Counting = Counting;

/// Notes the allocation count at every point, into room reserved up front.
struct Probe {
    counts: Vec<u64>,
}

impl Probe {
    fn new(points: usize) -> Probe {
        Probe {
            counts: Vec::with_capacity(points),
        }
    }

    /// Allocations made between the second point and the last.
    fn allocations_after_setup(&self) -> u64 {
        assert!(self.counts.len() > 10, "{} points", self.counts.len());
        self.counts[self.counts.len() - 1] - self.counts[1]
    }
}

impl Observer for Probe {
    fn observe(&mut self, _: &mut SystemView<'_>) -> Result<()> {
        assert!(self.counts.len() < self.counts.capacity());
        self.counts.push(allocations());
        Ok(())
    }
    fn flush(&mut self) -> Result<()> {
        Ok(())
    }
}

/// Runs `system` for `steps` steps of 1e-3 s with a CSV of `columns` (to nowhere) and
/// the probe; the allocations after setup.
fn run(system: &mut System, algorithm: &mut dyn Algorithm, columns: &[&str], steps: u64) -> u64 {
    let columns: Vec<VarRef> = columns.iter().map(|c| system.resolve(c).unwrap()).collect();
    let mut csv = CsvObserver::new(std::io::sink(), columns, 1).unwrap();
    let mut probe = Probe::new(steps as usize + 1);
    let experiment = Experiment {
        start: 0.0,
        stop: steps as f64 * 1e-3,
        step: 1e-3,
    };
    let mut exec = Execution::new(system, algorithm, experiment);
    exec.observers.push(&mut csv);
    exec.observers.push(&mut probe);
    assert_eq!(exec.run().unwrap().steps, steps);
    csv.into_inner().unwrap();
    probe.allocations_after_setup()
}

/// Two demo lags in a loop, a.x -> b.u, b.x -> a.u; a starts at x0 = 1.
fn demo_loop(fmu: &Fmu) -> System {
    let mut system = System::new();
    for name in ["a", "b"] {
        let slave = fmu.instantiate(name).unwrap();
        system.add_slave(Box::new(slave)).unwrap();
    }
    system.connect("a.x", "b.u").unwrap();
    system.connect("b.x", "a.u").unwrap();
    system
}

#[test]
fn stepping_demo_fmus_allocates_nothing_after_setup() {
    let dir = tempfile::tempdir().unwrap();
    let fmu = Fmu::open(common::demo_fmu(dir.path())).unwrap();
    // Reals only: a String column is copied out of the FMU at every point.
    let columns = ["a.x", "b.x", "a.u", "b.u"];
    for jacobi in [false, true] {
        let mut system = demo_loop(&fmu);
        let x0 = system.resolve("a.x0").unwrap();
        system.slaves_mut()[0]
            .set_value(x0.value_reference, &Value::Real(1.0))
            .unwrap();
        let mut gs = GaussSeidel::new();
        let mut jac = Jacobi::new();
        let algorithm: &mut dyn Algorithm = if jacobi { &mut jac } else { &mut gs };
        assert_eq!(
            run(&mut system, algorithm, &columns, 2000),
            0,
            "jacobi {jacobi}"
        );
        // The loop ran: b followed a away from 0.
        let bx = system.resolve("b.x").unwrap();
        let value = system.slaves_mut()[1]
            .get_value(bx.value_reference, ValueType::Real)
            .unwrap();
        let Value::Real(bx) = value else { panic!() };
        assert!(bx > 0.1 && bx < 1.0, "b.x = {bx}");
    }
}

/// A slave with two inputs and two outputs (`y1 = x + u1`, `y2 = 2 x + u2`, x advancing
/// by h each step), which never allocates: the mock of the other tests logs every call.
struct Twin {
    name: String,
    variables: Vec<VariableInfo>,
    x: f64,
    u: [f64; 2],
}

impl Twin {
    fn new(name: &str) -> Twin {
        let v = |n: &str, vr, c| VariableInfo::new(n, vr, ValueType::Real, c);
        Twin {
            name: name.to_owned(),
            variables: vec![
                v("u1", 0, Causality::Input),
                v("u2", 1, Causality::Input),
                v("y1", 2, Causality::Output).with_feedthrough(&["u1"]),
                v("y2", 3, Causality::Output).with_feedthrough(&["u2"]),
            ],
            x: 0.0,
            u: [0.0; 2],
        }
    }
}

impl Slave for Twin {
    fn name(&self) -> &str {
        &self.name
    }
    fn variables(&self) -> &[VariableInfo] {
        &self.variables
    }
    fn setup_experiment(&mut self, _: f64, _: Option<f64>) -> Result<()> {
        Ok(())
    }
    fn enter_initialization_mode(&mut self) -> Result<()> {
        Ok(())
    }
    fn exit_initialization_mode(&mut self) -> Result<()> {
        Ok(())
    }
    fn do_step(&mut self, _: f64, h: f64) -> Result<StepOutcome> {
        self.x += h;
        Ok(StepOutcome::Completed)
    }
    fn terminate(&mut self) -> Result<()> {
        Ok(())
    }
    fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<()> {
        for (o, vr) in out.iter_mut().zip(vrs) {
            *o = match vr {
                0 | 1 => self.u[*vr as usize],
                2 => self.x + self.u[0],
                _ => 2.0 * self.x + self.u[1],
            };
        }
        Ok(())
    }
    fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<()> {
        for (vr, v) in vrs.iter().zip(values) {
            self.u[*vr as usize] = *v;
        }
        Ok(())
    }
    fn get_integer(&mut self, _: &[u32], _: &mut [i32]) -> Result<()> {
        unreachable!()
    }
    fn set_integer(&mut self, _: &[u32], _: &[i32]) -> Result<()> {
        unreachable!()
    }
    fn get_boolean(&mut self, _: &[u32], _: &mut [bool]) -> Result<()> {
        unreachable!()
    }
    fn set_boolean(&mut self, _: &[u32], _: &[bool]) -> Result<()> {
        unreachable!()
    }
    fn get_string(&mut self, _: &[u32]) -> Result<Vec<String>> {
        unreachable!()
    }
    fn set_string(&mut self, _: &[u32], _: &[&str]) -> Result<()> {
        unreachable!()
    }
}

#[test]
fn stepping_in_process_slaves_allocates_nothing_after_setup() {
    for jacobi in [false, true] {
        let mut system = System::new();
        system.add_slave(Box::new(Twin::new("p"))).unwrap();
        system.add_slave(Box::new(Twin::new("q"))).unwrap();
        // Both outputs of p into q: one stage, read in one call.
        system.connect("p.y1", "q.u1").unwrap();
        system.connect("p.y2", "q.u2").unwrap();
        let mut gs = GaussSeidel::new();
        let mut jac = Jacobi::new();
        let algorithm: &mut dyn Algorithm = if jacobi { &mut jac } else { &mut gs };
        let columns = ["p.y1", "p.y2", "q.y1", "q.y2"];
        assert_eq!(run(&mut system, algorithm, &columns, 1000), 0);
        // After 1000 steps both clocks are at 1.0 (to rounding), and q's inputs hold p's
        // outputs at the last point: y1 = 1, y2 = 2, so q.y1 = 2, q.y2 = 4.
        let mut y = [0.0; 2];
        system.slaves_mut()[1].get_real(&[2, 3], &mut y).unwrap();
        assert!(
            (y[0] - 2.0).abs() < 1e-9 && (y[1] - 4.0).abs() < 1e-9,
            "{y:?}"
        );
    }
}

/// The probe sees allocations where there are some: the mocks of the other tests note
/// every call in a shared log (a `format!` and a push per call).
#[test]
fn the_probe_counts_a_slave_that_allocates() {
    let log = common::mock::Log::default();
    let mut system = System::new();
    let source = common::mock::source("source", &log);
    system.add_slave(Box::new(source)).unwrap();
    system
        .add_slave(Box::new(common::mock::gain("gain", &log)))
        .unwrap();
    system.connect("source.y", "gain.u").unwrap();
    let allocated = run(&mut system, &mut GaussSeidel::new(), &["gain.z"], 100);
    // At least the get and the set of the exchange and the get of the CSV, per step.
    assert!(allocated >= 3 * 98, "{allocated}");
}
