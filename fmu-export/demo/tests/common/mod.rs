//! Loads the FirstOrder cdylib that cargo built and drives its exported C functions, with a
//! logger that captures every message.
//!
//! Logger choice: Rust cannot define a variadic function on stable, so the capturing logger
//! is a non-variadic `extern "C" fn(env, name, status, category, message)` transmuted to the
//! variadic callback type. The FMU passes no variadic arguments, and on the SysV x86_64 and
//! AArch64 Linux ABIs the fixed arguments of a variadic call travel exactly like those of a
//! non-variadic one, so reading them is sound there (no C compiler needed for the tests).
#![allow(dead_code)]

use std::ffi::{CStr, CString, c_char, c_int, c_void};
use std::path::{Path, PathBuf};
use std::sync::{Mutex, OnceLock};

use fmu_export::ffi_types::*;
use libloading::Library;

#[allow(unused_imports)]
pub use fmu_demo::{PANIC_TRIGGER_GAIN, VR_K, VR_RESOURCES, VR_T, VR_U, VR_X, VR_X0};

/// The directory cargo put the test executable in (`target/<profile>/deps`).
fn deps_dir() -> PathBuf {
    std::env::current_exe()
        .unwrap()
        .parent()
        .unwrap()
        .to_path_buf()
}

/// The cdylib: cargo compiles the lib target with both crate types for the test's rlib
/// dependency, so it sits next to the test executable, fresh. If a future cargo stops doing
/// that, build it with the same profile and target dir.
fn library_path() -> PathBuf {
    let name = format!(
        "{}fmu_demo{}",
        std::env::consts::DLL_PREFIX,
        std::env::consts::DLL_SUFFIX
    );
    let deps = deps_dir();
    let profile_dir = deps.parent().unwrap();
    for candidate in [deps.join(&name), profile_dir.join(&name)] {
        if candidate.exists() {
            return candidate;
        }
    }
    let target_dir = profile_dir.parent().unwrap();
    let mut cmd =
        std::process::Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()));
    cmd.args(["build", "-p", "fmu-demo"])
        .env("CARGO_TARGET_DIR", target_dir);
    if profile_dir.file_name().is_some_and(|p| p == "release") {
        cmd.arg("--release");
    }
    assert!(
        cmd.status().unwrap().success(),
        "cargo build -p fmu-demo failed"
    );
    profile_dir.join(name)
}

type Logger =
    unsafe extern "C" fn(*mut c_void, Fmi2String, Fmi2Status, Fmi2String, Fmi2String, ...);

/// The exported functions, resolved once.
pub struct Fmi {
    _lib: Library,
    pub get_version: unsafe extern "C" fn() -> *const c_char,
    pub get_types_platform: unsafe extern "C" fn() -> *const c_char,
    pub instantiate: unsafe extern "C" fn(
        Fmi2String,
        Fmi2Type,
        Fmi2String,
        Fmi2String,
        *const Fmi2CallbackFunctions,
        Fmi2Boolean,
        Fmi2Boolean,
    ) -> Fmi2Component,
    pub free_instance: unsafe extern "C" fn(Fmi2Component),
    pub set_debug_logging:
        unsafe extern "C" fn(Fmi2Component, Fmi2Boolean, usize, *const Fmi2String) -> Fmi2Status,
    pub setup_experiment:
        unsafe extern "C" fn(Fmi2Component, Fmi2Boolean, f64, f64, Fmi2Boolean, f64) -> Fmi2Status,
    pub enter_initialization_mode: unsafe extern "C" fn(Fmi2Component) -> Fmi2Status,
    pub exit_initialization_mode: unsafe extern "C" fn(Fmi2Component) -> Fmi2Status,
    pub terminate: unsafe extern "C" fn(Fmi2Component) -> Fmi2Status,
    pub reset: unsafe extern "C" fn(Fmi2Component) -> Fmi2Status,
    pub get_real: unsafe extern "C" fn(Fmi2Component, *const u32, usize, *mut f64) -> Fmi2Status,
    pub set_real: unsafe extern "C" fn(Fmi2Component, *const u32, usize, *const f64) -> Fmi2Status,
    pub get_string:
        unsafe extern "C" fn(Fmi2Component, *const u32, usize, *mut Fmi2String) -> Fmi2Status,
    pub get_integer:
        unsafe extern "C" fn(Fmi2Component, *const u32, usize, *mut c_int) -> Fmi2Status,
    pub set_boolean:
        unsafe extern "C" fn(Fmi2Component, *const u32, usize, *const c_int) -> Fmi2Status,
    pub get_fmu_state: unsafe extern "C" fn(Fmi2Component, *mut Fmi2FmuState) -> Fmi2Status,
    pub set_fmu_state: unsafe extern "C" fn(Fmi2Component, Fmi2FmuState) -> Fmi2Status,
    pub free_fmu_state: unsafe extern "C" fn(Fmi2Component, *mut Fmi2FmuState) -> Fmi2Status,
    pub serialized_size:
        unsafe extern "C" fn(Fmi2Component, Fmi2FmuState, *mut usize) -> Fmi2Status,
    pub serialize:
        unsafe extern "C" fn(Fmi2Component, Fmi2FmuState, *mut Fmi2Byte, usize) -> Fmi2Status,
    pub deserialize: unsafe extern "C" fn(
        Fmi2Component,
        *const Fmi2Byte,
        usize,
        *mut Fmi2FmuState,
    ) -> Fmi2Status,
    pub get_directional_derivative: unsafe extern "C" fn(
        Fmi2Component,
        *const u32,
        usize,
        *const u32,
        usize,
        *const f64,
        *mut f64,
    ) -> Fmi2Status,
    pub do_step: unsafe extern "C" fn(Fmi2Component, f64, f64, Fmi2Boolean) -> Fmi2Status,
    pub cancel_step: unsafe extern "C" fn(Fmi2Component) -> Fmi2Status,
    pub get_real_status:
        unsafe extern "C" fn(Fmi2Component, Fmi2StatusKind, *mut f64) -> Fmi2Status,
    pub get_boolean_status:
        unsafe extern "C" fn(Fmi2Component, Fmi2StatusKind, *mut c_int) -> Fmi2Status,
}

/// Every symbol fmpy binds; a missing one fails its load, so the tests check them all.
pub const ALL_SYMBOLS: &[&str] = &[
    "fmi2GetTypesPlatform",
    "fmi2GetVersion",
    "fmi2SetDebugLogging",
    "fmi2Instantiate",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
];

pub fn fmi() -> &'static Fmi {
    static FMI: OnceLock<Fmi> = OnceLock::new();
    FMI.get_or_init(|| unsafe {
        let lib = Library::new(library_path()).unwrap();
        macro_rules! sym {
            ($name:literal) => {
                *lib.get(concat!($name, "\0").as_bytes()).unwrap()
            };
        }
        Fmi {
            get_version: sym!("fmi2GetVersion"),
            get_types_platform: sym!("fmi2GetTypesPlatform"),
            instantiate: sym!("fmi2Instantiate"),
            free_instance: sym!("fmi2FreeInstance"),
            set_debug_logging: sym!("fmi2SetDebugLogging"),
            setup_experiment: sym!("fmi2SetupExperiment"),
            enter_initialization_mode: sym!("fmi2EnterInitializationMode"),
            exit_initialization_mode: sym!("fmi2ExitInitializationMode"),
            terminate: sym!("fmi2Terminate"),
            reset: sym!("fmi2Reset"),
            get_real: sym!("fmi2GetReal"),
            set_real: sym!("fmi2SetReal"),
            get_string: sym!("fmi2GetString"),
            get_integer: sym!("fmi2GetInteger"),
            set_boolean: sym!("fmi2SetBoolean"),
            get_fmu_state: sym!("fmi2GetFMUstate"),
            set_fmu_state: sym!("fmi2SetFMUstate"),
            free_fmu_state: sym!("fmi2FreeFMUstate"),
            serialized_size: sym!("fmi2SerializedFMUstateSize"),
            serialize: sym!("fmi2SerializeFMUstate"),
            deserialize: sym!("fmi2DeSerializeFMUstate"),
            get_directional_derivative: sym!("fmi2GetDirectionalDerivative"),
            do_step: sym!("fmi2DoStep"),
            cancel_step: sym!("fmi2CancelStep"),
            get_real_status: sym!("fmi2GetRealStatus"),
            get_boolean_status: sym!("fmi2GetBooleanStatus"),
            _lib: lib,
        }
    })
}

pub fn has_symbol(name: &str) -> bool {
    let lib = unsafe { Library::new(library_path()) }.unwrap();
    unsafe { lib.get::<*const c_void>(format!("{name}\0").as_bytes()) }.is_ok()
}

/// One captured log message.
#[derive(Debug, Clone, PartialEq)]
pub struct Message {
    pub instance: String,
    pub status: Fmi2Status,
    pub category: String,
    /// With the `%%` escapes of the printf format undone.
    pub text: String,
    /// As received: the printf format string.
    pub raw: String,
}

unsafe fn text(p: Fmi2String) -> String {
    unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
}

extern "C" fn capture(
    env: *mut c_void,
    name: Fmi2String,
    status: Fmi2Status,
    category: Fmi2String,
    message: Fmi2String,
) {
    let log = unsafe { &*env.cast::<Mutex<Vec<Message>>>() };
    let msg = unsafe {
        let raw = text(message);
        Message {
            instance: text(name),
            status,
            category: text(category),
            text: raw.replace("%%", "%"),
            raw,
        }
    };
    log.lock().unwrap().push(msg);
}

/// An instance with its captured messages; freed on drop.
pub struct Instance {
    pub c: Fmi2Component,
    // Boxed so the address handed to the FMU as componentEnvironment stays put.
    messages: Box<Mutex<Vec<Message>>>,
    _functions: Box<Fmi2CallbackFunctions>,
}

// The component is only used by the thread owning the Instance (FMI's rule).
unsafe impl Send for Instance {}

pub fn guid() -> String {
    fmu_export::guid::<fmu_demo::FirstOrder>()
}

pub fn callbacks(messages: &Mutex<Vec<Message>>) -> Box<Fmi2CallbackFunctions> {
    let logger: Logger = unsafe {
        std::mem::transmute::<
            extern "C" fn(*mut c_void, Fmi2String, Fmi2Status, Fmi2String, Fmi2String),
            Logger,
        >(capture)
    };
    Box::new(Fmi2CallbackFunctions {
        logger: Some(logger),
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: (messages as *const Mutex<Vec<Message>>).cast_mut().cast(),
    })
}

/// Instantiates with the given GUID and resource URI; `Err` carries the messages when the
/// FMU returned NULL.
pub fn try_instantiate(name: &str, guid: &str, resources: &str) -> Result<Instance, Vec<Message>> {
    try_instantiate_logging(name, guid, resources, false)
}

/// [`try_instantiate`] with `loggingOn` chosen.
pub fn try_instantiate_logging(
    name: &str,
    guid: &str,
    resources: &str,
    logging_on: bool,
) -> Result<Instance, Vec<Message>> {
    let logging_on = if logging_on { FMI2_TRUE } else { FMI2_FALSE };
    let messages = Box::new(Mutex::new(Vec::new()));
    let functions = callbacks(&messages);
    let (name, guid, res) = (
        CString::new(name).unwrap(),
        CString::new(guid).unwrap(),
        CString::new(resources).unwrap(),
    );
    let c = unsafe {
        (fmi().instantiate)(
            name.as_ptr(),
            FMI2_CO_SIMULATION,
            guid.as_ptr(),
            res.as_ptr(),
            &*functions,
            FMI2_FALSE,
            logging_on,
        )
    };
    if c.is_null() {
        return Err(messages.lock().unwrap().clone());
    }
    Ok(Instance {
        c,
        messages,
        _functions: functions,
    })
}

pub fn resources_uri() -> String {
    "file:///tmp/first%20order/resources".into()
}

impl Instance {
    pub fn new(name: &str) -> Instance {
        try_instantiate(name, &guid(), &resources_uri()).unwrap()
    }

    /// Instantiated, set up at `start`, parameters set, initialized.
    pub fn initialized(name: &str, start: f64, params: &[(u32, f64)]) -> Instance {
        let inst = Instance::new(name);
        assert_eq!(inst.setup(start), Fmi2Status::Ok);
        assert_eq!(inst.set(params), Fmi2Status::Ok);
        assert_eq!(
            unsafe { (fmi().enter_initialization_mode)(inst.c) },
            Fmi2Status::Ok
        );
        assert_eq!(
            unsafe { (fmi().exit_initialization_mode)(inst.c) },
            Fmi2Status::Ok
        );
        inst
    }

    pub fn setup(&self, start: f64) -> Fmi2Status {
        unsafe { (fmi().setup_experiment)(self.c, FMI2_FALSE, 0.0, start, FMI2_FALSE, 0.0) }
    }

    pub fn set(&self, values: &[(u32, f64)]) -> Fmi2Status {
        let (vr, v): (Vec<u32>, Vec<f64>) = values.iter().copied().unzip();
        unsafe { (fmi().set_real)(self.c, vr.as_ptr(), vr.len(), v.as_ptr()) }
    }

    pub fn get(&self, vr: u32) -> f64 {
        let mut v = f64::NAN;
        assert_eq!(
            unsafe { (fmi().get_real)(self.c, &vr, 1, &mut v) },
            Fmi2Status::Ok,
            "{:?}",
            self.messages()
        );
        v
    }

    pub fn step(&self, t: f64, h: f64) -> Fmi2Status {
        unsafe { (fmi().do_step)(self.c, t, h, FMI2_TRUE) }
    }

    pub fn messages(&self) -> Vec<Message> {
        self.messages.lock().unwrap().clone()
    }

    /// The last message with status Error, which must exist.
    pub fn last_error(&self) -> String {
        let msgs = self.messages();
        let e = msgs.iter().rev().find(|m| m.status == Fmi2Status::Error);
        e.unwrap_or_else(|| panic!("no error logged; messages: {msgs:?}"))
            .text
            .clone()
    }
}

impl Drop for Instance {
    fn drop(&mut self) {
        unsafe { (fmi().free_instance)(self.c) };
    }
}

/// The exact solution of dx/dt = (k*u - x)/T over `h` from `x`.
pub fn exact(x: f64, k: f64, t_const: f64, u: f64, h: f64) -> f64 {
    k * u + (x - k * u) * (-h / t_const).exp()
}

pub fn manifest_dir() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}
