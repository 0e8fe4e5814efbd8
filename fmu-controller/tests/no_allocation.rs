//! The controller's real-time path allocates nothing: after `fmi2ExitInitializationMode`,
//! a sample as a hardware-in-the-loop host runs it (`fmi2SetReal y`, `fmi2GetReal u`,
//! `fmi2DoStep`) makes no call to the allocator, with the friction compensator and with a
//! trained PGNN-II, with every logging category on and with logging off.
//!
//! A cdylib loaded with `dlopen` has its own allocator, so this test links the controller
//! in process: it calls the export layer's generic `fmi2*` functions for `PgnnController`,
//! which are what the cdylib's symbols forward to, and counts the calls that reach the
//! `#[global_allocator]` below on this thread. The outputs are checked bit for bit against
//! the in-process closed loop, so a path that allocates nothing but computes something
//! else fails too.

mod common;

use std::ffi::CString;
use std::sync::Mutex;

use common::{guid, trained, vr};
use fmi2_testkit::counting_alloc::{Counting, allocations};
use fmi2_testkit::{FMI2_FALSE, FMI2_TRUE, Message, ShimCallbacks, callbacks, file_uri};
use fmu_controller::PgnnController;
use fmu_export::abi::{Fmi2Component, Fmi2Status, Fmi2Type};
use fmu_export::api;
use pgnn_models::FeedforwardModel;
use pgnn_network::{Activation, Kind};
use pgnn_physics::closed_loop::{ClosedLoop, Reference};
use pgnn_physics::feedback::FeedbackController;
use pgnn_physics::feedforward::FrictionCompensator;
use pgnn_physics::params::{PlantParams, TS};
use pgnn_physics::plant::Plant;
use pgnn_physics::trajectory::{BackAndForth, Preset};

/// Counts this thread's allocations (see the testkit's module).
#[global_allocator]
static ALLOCATOR: Counting = Counting;

type M = PgnnController;

/// A controller instance driven through the export layer's C functions, in process.
struct InProcess {
    c: Fmi2Component,
    messages: Box<Mutex<Vec<Message>>>,
    _callbacks: ShimCallbacks,
}

impl InProcess {
    /// Instantiated with `resources`, `feedforward` set, initialized at t = 0 with enough
    /// nominal cycles for `samples` (or `trajectory = "external"` starting at `r0` when
    /// `external` is given); every logging category on or logging off.
    fn new(
        resources: &str,
        feedforward: &str,
        samples: usize,
        external: Option<f64>,
        logging: bool,
    ) -> InProcess {
        let messages = Box::new(Mutex::new(Vec::new()));
        let callbacks = callbacks(&messages);
        let name = CString::new("rt").unwrap();
        let guid = CString::new(guid()).unwrap();
        let res = CString::new(resources).unwrap();
        let on = if logging { FMI2_TRUE } else { FMI2_FALSE };
        // SAFETY: valid strings and callbacks, which outlive the instance (kept in it).
        let c = unsafe {
            api::instantiate::<M>(
                name.as_ptr(),
                Fmi2Type::CO_SIMULATION,
                guid.as_ptr(),
                res.as_ptr(),
                callbacks.functions(),
                FMI2_FALSE,
                on,
            )
        };
        assert!(!c.is_null(), "{:?}", messages.lock().unwrap());
        let inst = InProcess {
            c,
            messages,
            _callbacks: callbacks,
        };
        let ff = common::item("feedforward", feedforward);
        let cycles =
            (samples as f64 * TS / pgnn_physics::trajectory::NOMINAL_CYCLE_DURATION).ceil() as i32;
        // SAFETY: a live component, one value each.
        unsafe {
            inst.ok(api::set_debug_logging::<M>(c, on, 0, std::ptr::null()));
            inst.ok(api::set_integer::<M>(c, &vr("feedforward"), 1, &ff));
            inst.ok(api::set_integer::<M>(c, &vr("cycles"), 1, &cycles));
            if let Some(r0) = external {
                let ext = common::item("trajectory", "external");
                inst.ok(api::set_integer::<M>(c, &vr("trajectory"), 1, &ext));
                inst.ok(api::set_real::<M>(c, &vr("r0"), 1, &r0));
            }
            inst.ok(api::setup_experiment::<M>(
                c, FMI2_FALSE, 0.0, 0.0, FMI2_FALSE, 0.0,
            ));
            inst.ok(api::enter_initialization_mode::<M>(c));
            inst.ok(api::exit_initialization_mode::<M>(c));
        }
        inst
    }

    fn ok(&self, status: Fmi2Status) {
        assert_eq!(status, Fmi2Status::OK, "{:?}", self.messages());
    }

    fn messages(&self) -> Vec<Message> {
        self.messages.lock().unwrap().clone()
    }

    /// Sample `k` as a real-time host runs it: set `y` (and `r_next` in the same call when
    /// given), get `u`, step one sample.
    fn sample(&self, k: usize, y: f64, r_next: Option<f64>) -> f64 {
        let (inputs, vu) = ([vr("y"), vr("r_next")], vr("u"));
        let values = [y, r_next.unwrap_or(0.0)];
        let n = if r_next.is_some() { 2 } else { 1 };
        let mut u = f64::NAN;
        // SAFETY: a live component, `n` values set, one got.
        unsafe {
            self.ok(api::set_real::<M>(
                self.c,
                inputs.as_ptr(),
                n,
                values.as_ptr(),
            ));
            self.ok(api::get_real::<M>(self.c, &vu, 1, &mut u));
            self.ok(api::do_step::<M>(self.c, k as f64 * TS, TS, FMI2_TRUE));
        }
        u
    }
}

impl Drop for InProcess {
    fn drop(&mut self) {
        // SAFETY: the component is live and not used afterwards.
        unsafe { api::free_instance::<M>(self.c) };
    }
}

const SAMPLES: usize = 10_000;

/// Runs [`SAMPLES`] samples on a plant in process and returns the allocations made inside
/// the three FMI calls of each sample; asserts `u` against the in-process closed loop, bit
/// for bit, and that nothing was logged while running. `external`: the reference is given
/// as `r_next`, set with `y` in one call.
fn allocations_while_running(model: &FeedforwardModel, external: bool, logging: bool) -> u64 {
    let kind = model.kind();
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join(format!("{kind}.json")), model.to_json()).unwrap();
    let cycles = (SAMPLES as f64 * TS / pgnn_physics::trajectory::NOMINAL_CYCLE_DURATION).ceil();
    let reference = Reference::cycles(BackAndForth::preset(Preset::Nominal, TS), cycles as u64);
    let r0 = external.then(|| reference.at(0));
    let inst = InProcess::new(&file_uri(dir.path()), kind.name(), SAMPLES, r0, logging);
    let logged = inst.messages().len();
    let mut expected = ClosedLoop::new(
        Plant::nominal(PlantParams::default()).unwrap(),
        FeedbackController::pid(TS),
        model.clone(),
        reference.clone(),
    )
    .with_force_limit(1e6);
    let mut plant = Plant::nominal(PlantParams::default()).unwrap();
    let mut allocated = 0;
    for k in 0..SAMPLES {
        let y = plant.y();
        let before = allocations();
        let r_next = external.then(|| reference.at(k as i64 + 1));
        let u = inst.sample(k, y, r_next);
        allocated += allocations() - before;
        assert_eq!(
            u.to_bits(),
            expected.step().u.to_bits(),
            "{kind} sample {k}"
        );
        plant.step(u);
    }
    assert_eq!(
        inst.messages().len(),
        logged,
        "{kind}: {:?}",
        &inst.messages()[logged..]
    );
    allocated
}

fn friction() -> FeedforwardModel {
    FeedforwardModel::Friction(FrictionCompensator {
        m: 19.97,
        fv: 41.2,
        fc: 8.72,
        ts: TS,
    })
}

#[test]
fn the_counting_allocator_sees_the_allocations_of_this_thread() {
    let before = allocations();
    let v = std::hint::black_box(vec![1u8; 3]);
    assert_eq!(allocations() - before, 1);
    drop(v);
    // Initialization does allocate (model loading, messages): the count is live.
    let before = allocations();
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("friction.json"), friction().to_json()).unwrap();
    let inst = InProcess::new(&file_uri(dir.path()), "friction", SAMPLES, None, true);
    assert!(allocations() - before > 10, "{}", allocations() - before);
    drop(inst);
}

#[test]
fn a_sample_of_the_friction_compensator_allocates_nothing() {
    for logging in [false, true] {
        assert_eq!(
            allocations_while_running(&friction(), false, logging),
            0,
            "logging {logging}"
        );
    }
}

#[test]
fn a_sample_of_a_trained_pgnn2_allocates_nothing() {
    let model = trained(Kind::Pgnn2, Activation::Tanh);
    assert_eq!(model.kind(), pgnn_models::FeedforwardKind::Pgnn2);
    for logging in [false, true] {
        assert_eq!(
            allocations_while_running(&model, false, logging),
            0,
            "logging {logging}"
        );
    }
}

#[test]
fn a_sample_with_the_external_reference_set_with_y_allocates_nothing() {
    for logging in [false, true] {
        assert_eq!(
            allocations_while_running(&friction(), true, logging),
            0,
            "logging {logging}"
        );
    }
}
