//! Serialized FMU states as the plant and controller FMUs take them through
//! `fmi2DeSerializeFMUstate`: the bytes go through the exported functions' Rust side
//! (`fmu_export::api`, what the cdylib's `fmi2*` symbols forward to) with an importer's
//! logger; a state that is accepted is restored with `fmi2SetFMUstate`, stepped, read and
//! serialized again. The layer turns panics into `fmi2Error` with a logged `panic:`
//! message, so the target looks for that message: a caught panic is still a bug.

use std::ffi::CString;
use std::sync::Mutex;

use fmi2_testkit::{
    FMI2_TRUE, Fmi2FmuState, Fmi2Status, Fmi2StatusKind, Fmi2Type, Message, callbacks,
};
use fmu_controller::PgnnController;
use fmu_export::{Model, VarKind, api};
use fmu_plant::ClmPlant;

/// Steps run on an accepted state, each of the restored sample time (so that no state
/// can make one step long).
const STEPS: usize = 3;

/// Restores the input as a ClmPlant state.
pub fn plant_state(data: &[u8]) {
    restore::<ClmPlant>(data);
}

/// Restores the input as a PgnnController state.
pub fn controller_state(data: &[u8]) {
    restore::<PgnnController>(data);
}

/// What the state seeds hold where the FMU's GUID goes.
pub const GUID_PLACEHOLDER: &str = "{fuzz-guid}";

/// The input with [`GUID_PLACEHOLDER`] replaced by the GUID of this build.
fn with_guid<M: Model>(data: &[u8]) -> Vec<u8> {
    let placeholder = GUID_PLACEHOLDER.as_bytes();
    let guid = fmu_export::guid::<M>();
    match data
        .windows(placeholder.len())
        .position(|w| w == placeholder)
    {
        Some(i) => [&data[..i], guid.as_bytes(), &data[i + placeholder.len()..]].concat(),
        None => data.to_vec(),
    }
}

/// An instance of `M` with a logger capturing its messages, freed on drop.
struct Fuzzed<M: Model> {
    c: fmi2_testkit::Fmi2Component,
    _functions: fmi2_testkit::ShimCallbacks,
    messages: Box<Mutex<Vec<Message>>>,
    _model: std::marker::PhantomData<M>,
}

impl<M: Model> Fuzzed<M> {
    fn new(resources: Option<&str>) -> Self {
        let messages = Box::new(Mutex::new(Vec::<Message>::new()));
        let functions = callbacks(&messages);
        let guid = CString::new(fmu_export::guid::<M>()).unwrap();
        let resources = resources.map(|r| CString::new(r).unwrap());
        // SAFETY: valid strings, and callbacks that live as long as the instance.
        let c = unsafe {
            api::instantiate::<M>(
                c"fuzz".as_ptr(),
                Fmi2Type::CO_SIMULATION,
                guid.as_ptr(),
                resources.as_ref().map_or(std::ptr::null(), |r| r.as_ptr()),
                functions.functions(),
                0,
                FMI2_TRUE,
            )
        };
        assert!(
            !c.is_null(),
            "fmi2Instantiate failed: {:?}",
            messages.lock()
        );
        Fuzzed {
            c,
            _functions: functions,
            messages,
            _model: std::marker::PhantomData,
        }
    }

    /// Panics if the layer caught a panic (and logged it as such).
    fn assert_no_caught_panic(&self) {
        let messages = self.messages.lock().unwrap();
        if let Some(m) = messages.iter().find(|m| m.text.contains(": panic: ")) {
            panic!("the FMU caught a panic: {}", m.text);
        }
    }
}

impl<M: Model> Drop for Fuzzed<M> {
    fn drop(&mut self) {
        // SAFETY: a live instance, not used afterwards.
        unsafe { api::free_instance::<M>(self.c) };
    }
}

/// Deserializes `data` (after `with_guid`) into a fresh instance of `M`; whether it was
/// accepted. An accepted state is restored and exercised.
pub fn accepts<M: Model>(data: &[u8]) -> bool {
    let data = with_guid::<M>(data);
    let inst = Fuzzed::<M>::new(None);
    let c = inst.c;
    let mut state: Fmi2FmuState = std::ptr::null_mut();
    // SAFETY: a live instance used by this thread only; `data` holds its length; the
    // state is freed before the instance.
    let accepted = unsafe {
        let status =
            api::deserialize_fmu_state::<M>(c, data.as_ptr().cast(), data.len(), &mut state);
        if status == Fmi2Status::OK {
            if api::set_fmu_state::<M>(c, state) == Fmi2Status::OK {
                exercise::<M>(c);
            }
            api::free_fmu_state::<M>(c, &mut state);
            true
        } else {
            assert!(state.is_null(), "a refused state was allocated");
            false
        }
    };
    inst.assert_no_caught_panic();
    accepted
}

fn restore<M: Model>(data: &[u8]) {
    accepts::<M>(data);
}

/// Steps a restored instance, reads every variable and takes and serializes its state.
///
/// # Safety
/// `c` is a live instance of `M`.
unsafe fn exercise<M: Model>(c: fmi2_testkit::Fmi2Component) {
    let vr_of = |name: &str| {
        <M as fmu_export::Variables>::VARIABLES
            .iter()
            .find(|v| v.name == name)
            .map(|v| v.value_reference)
    };
    // SAFETY: per the contract; every pointer is valid for one value.
    unsafe {
        let mut ts = f64::NAN;
        let mut t = f64::NAN;
        if let Some(vr) = vr_of("ts") {
            let _ = api::get_real::<M>(c, &vr, 1, &mut ts);
        }
        let _ = api::get_real_status::<M>(c, Fmi2StatusKind::LAST_SUCCESSFUL_TIME, &mut t);
        if ts > 0.0 && ts.is_finite() && t.is_finite() {
            for _ in 0..STEPS {
                if api::do_step::<M>(c, t, ts, FMI2_TRUE) != Fmi2Status::OK {
                    break;
                }
                t += ts;
            }
        }
        for v in <M as fmu_export::Variables>::VARIABLES {
            let vr = v.value_reference;
            match v.kind {
                VarKind::Real { .. } => {
                    let mut x = 0.0;
                    let _ = api::get_real::<M>(c, &vr, 1, &mut x);
                }
                VarKind::Integer { .. } => {
                    let mut x = 0;
                    let _ = api::get_integer::<M>(c, &vr, 1, &mut x);
                }
                _ => {}
            }
        }
        let mut again: Fmi2FmuState = std::ptr::null_mut();
        if api::get_fmu_state::<M>(c, &mut again) == Fmi2Status::OK {
            let mut size = 0;
            if api::serialized_fmu_state_size::<M>(c, again, &mut size) == Fmi2Status::OK {
                let mut bytes = vec![0u8; size];
                let _ = api::serialize_fmu_state::<M>(c, again, bytes.as_mut_ptr().cast(), size);
            }
            let _ = api::free_fmu_state::<M>(c, &mut again);
        }
    }
}

/// How [`take`] prepares the instance whose state becomes a seed.
#[derive(Debug, Clone, Copy)]
pub enum Setup {
    /// Start values, initialized, `steps` samples of 1e-4 s with the input `u` at 80 N (if
    /// the model has one).
    Plain { steps: usize },
    /// A controller with `feedforward` (its model file `<feedforward>.json` in the scratch
    /// folder), optionally dithered, run `steps` samples; `fraction` ends between two
    /// sample instants.
    Controller {
        feedforward: &'static str,
        dither: bool,
        steps: usize,
        fraction: bool,
    },
}

/// The serialized state of an instance of `M` prepared by `setup`, with
/// [`GUID_PLACEHOLDER`] for the GUID and no resources folder (`scratch`
/// serves as one while the state is taken).
pub fn take<M: Model>(setup: &Setup, scratch: &std::path::Path) -> Vec<u8> {
    let dir = scratch.to_str().unwrap();
    let inst = Fuzzed::<M>::new(Some(&format!("file://{dir}")));
    let c = inst.c;
    let vr = |name: &str| {
        <M as fmu_export::Variables>::VARIABLES
            .iter()
            .find(|v| v.name == name)
            .map(|v| v.value_reference)
    };
    let ok = |status: Fmi2Status, what: &str| {
        assert_eq!(
            status,
            Fmi2Status::OK,
            "{what}: {:?}",
            inst.messages.lock().unwrap()
        );
    };
    let ts = 1e-4;
    // SAFETY: a live instance used by this thread only; every pointer is valid for the
    // lengths passed.
    unsafe {
        let steps = match *setup {
            Setup::Plain { steps } => steps,
            Setup::Controller {
                feedforward,
                dither,
                steps,
                ..
            } => {
                let item = feedforward
                    .parse::<pgnn_models::FeedforwardKind>()
                    .expect("a feedforward item")
                    .value();
                ok(
                    api::set_integer::<M>(c, &vr("feedforward").unwrap(), 1, &item),
                    "feedforward",
                );
                if dither {
                    let vrs = [vr("dither_std").unwrap(), vr("dither_hold").unwrap()];
                    ok(
                        api::set_real::<M>(c, vrs.as_ptr(), 2, [80.0, 0.01].as_ptr()),
                        "dither",
                    );
                }
                steps
            }
        };
        ok(api::setup_experiment::<M>(c, 0, 0.0, 0.0, 0, 0.0), "setup");
        ok(api::enter_initialization_mode::<M>(c), "enter");
        ok(api::exit_initialization_mode::<M>(c), "exit");
        if let Some(u) = vr("u").filter(|_| matches!(setup, Setup::Plain { .. })) {
            ok(api::set_real::<M>(c, &u, 1, &80.0), "u");
        }
        let mut t = 0.0;
        for k in 0..steps {
            if let Some(y) = vr("y").filter(|_| matches!(setup, Setup::Controller { .. })) {
                ok(api::set_real::<M>(c, &y, 1, &(1e-6 * k as f64)), "y");
            }
            ok(api::do_step::<M>(c, t, ts, FMI2_TRUE), "step");
            t += ts;
        }
        if let Setup::Controller { fraction: true, .. } = setup {
            ok(api::do_step::<M>(c, t, 0.4 * ts, FMI2_TRUE), "step");
        }
        let mut state: Fmi2FmuState = std::ptr::null_mut();
        ok(api::get_fmu_state::<M>(c, &mut state), "get state");
        let mut size = 0;
        ok(
            api::serialized_fmu_state_size::<M>(c, state, &mut size),
            "size",
        );
        let mut bytes = vec![0u8; size];
        ok(
            api::serialize_fmu_state::<M>(c, state, bytes.as_mut_ptr().cast(), size),
            "serialize",
        );
        ok(api::free_fmu_state::<M>(c, &mut state), "free");
        let text = String::from_utf8(bytes).unwrap();
        let guid = fmu_export::guid::<M>();
        let dir_json = format!("\"resources\":\"{dir}\"");
        assert!(text.contains(&guid));
        text.replacen(&guid, GUID_PLACEHOLDER, 1)
            .replacen(&dir_json, "\"resources\":null", 1)
            .into_bytes()
    }
}
