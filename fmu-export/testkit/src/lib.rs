//! A dev-only harness for FMI 2.0 co-simulation cdylibs: loads the library with
//! `libloading`, resolves every `fmi2*` symbol, and drives instances through the C API with a
//! logger that captures every message. Parameterized by the library path and the GUID, so
//! one harness serves every FMU of the workspace (the fmu-export demo, ClmPlant,
//! PgnnController).
//!
//! ```ignore
//! static FMI: OnceLock<Fmi> = OnceLock::new();
//! let fmi = FMI.get_or_init(|| Fmi::load(&cdylib("fmu_plant", "fmu-plant"), guid).unwrap());
//! let inst = fmi.instantiate("plant");
//! inst.initialize(0.0);
//! assert_eq!(inst.step(0.0, 1e-4), Fmi2Status::Ok);
//! ```
//!
//! Logger choice: Rust cannot define a variadic function on stable, so the capturing logger
//! is a non-variadic `extern "C" fn(env, name, status, category, message)` transmuted to the
//! variadic callback type. The FMUs pass no variadic arguments (they log preformatted text
//! with `%` escaped), and on the SysV x86_64 and AArch64 Linux ABIs the fixed arguments of a
//! variadic call travel exactly like those of a non-variadic one, so reading them is sound
//! there (no C compiler needed for the tests).

use std::ffi::{CStr, CString, c_char, c_int, c_void};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

pub use fmu_export::ffi_types::*;
use libloading::Library;

pub mod conformance;
pub mod soak;
pub mod timing;

/// Every symbol of the FMI 2.0 co-simulation interface (fmpy binds them all, so a missing
/// one fails its load).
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

/// Finds the cdylib `lib<lib_name>.so` of workspace package `package` built with the
/// profile of the running executable.
///
/// When a test, example or bench depends on a crate whose crate types are
/// `["cdylib", "rlib"]`, cargo compiles both, so the cdylib sits in `target/<profile>/deps`
/// next to test and bench executables (examples live in `target/<profile>/examples`) and is
/// as fresh as they are. If it is not there, it is built with `cargo build -p <package>` in
/// the same profile and target directory.
pub fn cdylib(lib_name: &str, package: &str) -> PathBuf {
    let name = format!(
        "{}{lib_name}{}",
        std::env::consts::DLL_PREFIX,
        std::env::consts::DLL_SUFFIX
    );
    let exe = std::env::current_exe().expect("current executable");
    let exe_dir = exe.parent().expect("executable directory").to_path_buf();
    // target/<profile>/deps or target/<profile>/examples
    let profile_dir = exe_dir.parent().expect("profile directory").to_path_buf();
    for candidate in [
        exe_dir.join(&name),
        profile_dir.join("deps").join(&name),
        profile_dir.join(&name),
    ] {
        if candidate.exists() {
            return candidate;
        }
    }
    let target_dir = profile_dir.parent().expect("target directory");
    let mut cmd =
        std::process::Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()));
    cmd.args(["build", "-p", package])
        .env("CARGO_TARGET_DIR", target_dir);
    if profile_dir.file_name().is_some_and(|p| p == "release") {
        cmd.arg("--release");
    }
    let status = cmd.status().expect("running cargo");
    assert!(status.success(), "cargo build -p {package} failed");
    profile_dir.join(name)
}

/// A `file://` URI of a local directory, percent-encoding what a URI path cannot hold.
pub fn file_uri(dir: &Path) -> String {
    let path = dir.to_str().expect("UTF-8 path");
    let mut uri = String::from("file://");
    for b in path.bytes() {
        match b {
            b'A'..=b'Z' | b'a'..=b'z' | b'0'..=b'9' | b'/' | b'-' | b'_' | b'.' | b'~' => {
                uri.push(b as char)
            }
            _ => uri.push_str(&format!("%{b:02X}")),
        }
    }
    uri
}

type Logger =
    unsafe extern "C" fn(*mut c_void, Fmi2String, Fmi2Status, Fmi2String, Fmi2String, ...);
type GetFn<T> = unsafe extern "C" fn(Fmi2Component, *const u32, usize, *mut T) -> Fmi2Status;
type SetFn<T> = unsafe extern "C" fn(Fmi2Component, *const u32, usize, *const T) -> Fmi2Status;
type StatusFn<T> = unsafe extern "C" fn(Fmi2Component, Fmi2StatusKind, *mut T) -> Fmi2Status;

/// A loaded FMU library: every exported function, resolved once, and the GUID to
/// instantiate with. `Send + Sync`: instances may live in any thread.
pub struct Fmi {
    lib: Library,
    pub path: PathBuf,
    pub guid: String,
    /// Passed as `fmuResourceLocation` by [`Fmi::instantiate`] (`None`: NULL).
    pub resources: Option<String>,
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
    pub get_real: GetFn<f64>,
    pub get_integer: GetFn<c_int>,
    pub get_boolean: GetFn<Fmi2Boolean>,
    pub get_string: GetFn<Fmi2String>,
    pub set_real: SetFn<f64>,
    pub set_integer: SetFn<c_int>,
    pub set_boolean: SetFn<Fmi2Boolean>,
    pub set_string: SetFn<Fmi2String>,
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
    pub get_status: StatusFn<Fmi2Status>,
    pub get_real_status: StatusFn<f64>,
    pub get_integer_status: StatusFn<c_int>,
    pub get_boolean_status: StatusFn<Fmi2Boolean>,
    pub get_string_status: StatusFn<Fmi2String>,
}

impl std::fmt::Debug for Fmi {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Fmi")
            .field("path", &self.path)
            .field("guid", &self.guid)
            .field("resources", &self.resources)
            .finish_non_exhaustive()
    }
}

impl Fmi {
    /// Loads the library at `path` and resolves every function of [`ALL_SYMBOLS`] the
    /// harness calls; instances are created with `guid`.
    pub fn load(path: &Path, guid: impl Into<String>) -> Result<Fmi, libloading::Error> {
        // SAFETY: loading an FMU runs no initializers beyond Rust's; the symbols are the
        // FMI 2.0 functions with the C signatures declared by the fields.
        unsafe {
            let lib = Library::new(path)?;
            macro_rules! sym {
                ($name:literal) => {
                    *lib.get(concat!($name, "\0").as_bytes())?
                };
            }
            Ok(Fmi {
                path: path.to_path_buf(),
                guid: guid.into(),
                resources: None,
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
                get_integer: sym!("fmi2GetInteger"),
                get_boolean: sym!("fmi2GetBoolean"),
                get_string: sym!("fmi2GetString"),
                set_real: sym!("fmi2SetReal"),
                set_integer: sym!("fmi2SetInteger"),
                set_boolean: sym!("fmi2SetBoolean"),
                set_string: sym!("fmi2SetString"),
                get_fmu_state: sym!("fmi2GetFMUstate"),
                set_fmu_state: sym!("fmi2SetFMUstate"),
                free_fmu_state: sym!("fmi2FreeFMUstate"),
                serialized_size: sym!("fmi2SerializedFMUstateSize"),
                serialize: sym!("fmi2SerializeFMUstate"),
                deserialize: sym!("fmi2DeSerializeFMUstate"),
                get_directional_derivative: sym!("fmi2GetDirectionalDerivative"),
                do_step: sym!("fmi2DoStep"),
                cancel_step: sym!("fmi2CancelStep"),
                get_status: sym!("fmi2GetStatus"),
                get_real_status: sym!("fmi2GetRealStatus"),
                get_integer_status: sym!("fmi2GetIntegerStatus"),
                get_boolean_status: sym!("fmi2GetBooleanStatus"),
                get_string_status: sym!("fmi2GetStringStatus"),
                lib,
            })
        }
    }

    /// The same FMU with `uri` as the default `fmuResourceLocation`.
    pub fn with_resources(mut self, uri: impl Into<String>) -> Fmi {
        self.resources = Some(uri.into());
        self
    }

    /// Whether the library exports `name`.
    pub fn has_symbol(&self, name: &str) -> bool {
        // SAFETY: only the address is looked up, nothing is called.
        unsafe {
            self.lib
                .get::<*const c_void>(format!("{name}\0").as_bytes())
        }
        .is_ok()
    }

    /// `fmi2GetVersion`.
    pub fn version(&self) -> String {
        // SAFETY: a static NUL-terminated string.
        unsafe { text((self.get_version)()) }
    }

    /// `fmi2GetTypesPlatform`.
    pub fn types_platform(&self) -> String {
        // SAFETY: a static NUL-terminated string.
        unsafe { text((self.get_types_platform)()) }
    }

    /// Instantiates (co-simulation, logging off) with this FMU's GUID and default
    /// resources; panics with the logged messages if the FMU returns NULL.
    pub fn instantiate(&self, name: &str) -> Instance<'_> {
        self.try_instantiate(name, &self.guid, self.resources.as_deref())
            .unwrap_or_else(|msgs| panic!("fmi2Instantiate({name}) returned NULL: {msgs:?}"))
    }

    /// [`Fmi::instantiate`] with another resource URI.
    pub fn instantiate_in(&self, name: &str, resources: &str) -> Instance<'_> {
        self.try_instantiate(name, &self.guid, Some(resources))
            .unwrap_or_else(|msgs| panic!("fmi2Instantiate({name}) returned NULL: {msgs:?}"))
    }

    /// Instantiates with the given GUID and resource URI; `Err` carries the messages when the
    /// FMU returned NULL.
    pub fn try_instantiate(
        &self,
        name: &str,
        guid: &str,
        resources: Option<&str>,
    ) -> Result<Instance<'_>, Vec<Message>> {
        self.try_instantiate_logging(name, guid, resources, false)
    }

    /// [`Fmi::try_instantiate`] with `loggingOn` chosen.
    pub fn try_instantiate_logging(
        &self,
        name: &str,
        guid: &str,
        resources: Option<&str>,
        logging_on: bool,
    ) -> Result<Instance<'_>, Vec<Message>> {
        let logging_on = if logging_on { FMI2_TRUE } else { FMI2_FALSE };
        let messages = Box::new(Mutex::new(Vec::new()));
        let functions = callbacks(&messages);
        let name = CString::new(name).unwrap();
        let guid = CString::new(guid).unwrap();
        let res = resources.map(|r| CString::new(r).unwrap());
        // SAFETY: valid strings and callbacks; the callbacks and their environment are
        // boxed and live as long as the instance.
        let c = unsafe {
            (self.instantiate)(
                name.as_ptr(),
                FMI2_CO_SIMULATION,
                guid.as_ptr(),
                res.as_ref().map_or(std::ptr::null(), |r| r.as_ptr()),
                &*functions,
                FMI2_FALSE,
                logging_on,
            )
        };
        if c.is_null() {
            return Err(messages.lock().unwrap().clone());
        }
        Ok(Instance {
            fmi: self,
            c,
            messages,
            _functions: functions,
        })
    }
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

/// # Safety
/// `p` is a valid NUL-terminated string.
unsafe fn text(p: *const c_char) -> String {
    // SAFETY: per the contract.
    unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
}

extern "C" fn capture(
    env: *mut c_void,
    name: Fmi2String,
    status: Fmi2Status,
    category: Fmi2String,
    message: Fmi2String,
) {
    // SAFETY: `env` is the `Mutex<Vec<Message>>` given to `callbacks`, alive while the
    // instance is; the FMU passes valid NUL-terminated strings.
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

/// Callback functions whose logger appends to `messages` (which must outlive every
/// instance created with them).
pub fn callbacks(messages: &Mutex<Vec<Message>>) -> Box<Fmi2CallbackFunctions> {
    // SAFETY: see the module docs on the non-variadic logger.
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

/// An instance with its captured messages; freed on drop.
pub struct Instance<'a> {
    pub fmi: &'a Fmi,
    pub c: Fmi2Component,
    // Boxed so the address handed to the FMU as componentEnvironment stays put.
    messages: Box<Mutex<Vec<Message>>>,
    _functions: Box<Fmi2CallbackFunctions>,
}

// SAFETY: the component is only used by the thread owning the Instance (FMI's rule), and
// the FMU keeps all its state in the instance.
unsafe impl Send for Instance<'_> {}

impl std::fmt::Debug for Instance<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Instance")
            .field("c", &self.c)
            .field("messages", &self.messages())
            .finish_non_exhaustive()
    }
}

/// A typed status check: `Ok` passes, anything else panics with the instance's messages.
macro_rules! ok {
    ($self:ident, $call:expr, $what:expr) => {{
        let status = $call;
        assert_eq!(
            status,
            Fmi2Status::Ok,
            "{} failed; messages: {:?}",
            $what,
            $self.messages()
        );
    }};
}

impl<'a> Instance<'a> {
    /// `fmi2SetupExperiment` at `start`, no tolerance, no stop time.
    pub fn setup(&self, start: f64) -> Fmi2Status {
        self.setup_experiment(None, start, None)
    }

    /// `fmi2SetupExperiment`.
    pub fn setup_experiment(
        &self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Fmi2Status {
        let flag = |o: Option<f64>| if o.is_some() { FMI2_TRUE } else { FMI2_FALSE };
        // SAFETY: a live component.
        unsafe {
            (self.fmi.setup_experiment)(
                self.c,
                flag(tolerance),
                tolerance.unwrap_or(0.0),
                start,
                flag(stop),
                stop.unwrap_or(0.0),
            )
        }
    }

    pub fn enter_initialization_mode(&self) -> Fmi2Status {
        // SAFETY: a live component.
        unsafe { (self.fmi.enter_initialization_mode)(self.c) }
    }

    pub fn exit_initialization_mode(&self) -> Fmi2Status {
        // SAFETY: a live component.
        unsafe { (self.fmi.exit_initialization_mode)(self.c) }
    }

    pub fn terminate(&self) -> Fmi2Status {
        // SAFETY: a live component.
        unsafe { (self.fmi.terminate)(self.c) }
    }

    pub fn reset(&self) -> Fmi2Status {
        // SAFETY: a live component.
        unsafe { (self.fmi.reset)(self.c) }
    }

    /// Setup at `start`, enter and exit initialization mode, each asserted `Ok`.
    pub fn initialize(&self, start: f64) {
        ok!(self, self.setup(start), "fmi2SetupExperiment");
        ok!(
            self,
            self.enter_initialization_mode(),
            "fmi2EnterInitializationMode"
        );
        ok!(
            self,
            self.exit_initialization_mode(),
            "fmi2ExitInitializationMode"
        );
    }

    /// `fmi2DoStep(t, h, noSetFMUStatePriorToCurrentPoint = true)`.
    pub fn step(&self, t: f64, h: f64) -> Fmi2Status {
        // SAFETY: a live component.
        unsafe { (self.fmi.do_step)(self.c, t, h, FMI2_TRUE) }
    }

    /// `fmi2SetDebugLogging`.
    pub fn set_debug_logging(&self, on: bool, categories: &[&str]) -> Fmi2Status {
        let owned: Vec<CString> = categories
            .iter()
            .map(|c| CString::new(*c).unwrap())
            .collect();
        let ptrs: Vec<Fmi2String> = owned.iter().map(|c| c.as_ptr()).collect();
        let on = if on { FMI2_TRUE } else { FMI2_FALSE };
        // SAFETY: a live component; `ptrs` holds `len` valid strings.
        unsafe { (self.fmi.set_debug_logging)(self.c, on, ptrs.len(), ptrs.as_ptr()) }
    }

    fn set_raw<T>(&self, f: SetFn<T>, vr: &[u32], values: &[T]) -> Fmi2Status {
        assert_eq!(vr.len(), values.len());
        // SAFETY: a live component, arrays of `len` elements.
        unsafe { f(self.c, vr.as_ptr(), vr.len(), values.as_ptr()) }
    }

    fn try_get_raw<T: Copy>(&self, f: GetFn<T>, vr: u32, init: T) -> Result<T, Fmi2Status> {
        let mut v = init;
        // SAFETY: a live component, one value reference, one slot.
        match unsafe { f(self.c, &vr, 1, &mut v) } {
            Fmi2Status::Ok => Ok(v),
            status => Err(status),
        }
    }

    fn get_raw<T: Copy>(&self, f: GetFn<T>, what: &str, vr: u32, init: T) -> T {
        self.try_get_raw(f, vr, init).unwrap_or_else(|status| {
            panic!(
                "{what}({vr}) returned {status:?}; messages: {:?}",
                self.messages()
            )
        })
    }

    /// `fmi2SetReal` of `(value reference, value)` pairs in one call.
    pub fn set_real(&self, values: &[(u32, f64)]) -> Fmi2Status {
        let (vr, v): (Vec<u32>, Vec<f64>) = values.iter().copied().unzip();
        self.set_raw(self.fmi.set_real, &vr, &v)
    }

    /// `fmi2GetReal` of one variable; panics unless `Ok`.
    pub fn get_real(&self, vr: u32) -> f64 {
        self.get_raw(self.fmi.get_real, "fmi2GetReal", vr, f64::NAN)
    }

    /// `fmi2GetReal` of one variable, with the status on failure.
    pub fn try_get_real(&self, vr: u32) -> Result<f64, Fmi2Status> {
        self.try_get_raw(self.fmi.get_real, vr, f64::NAN)
    }

    /// `fmi2GetReal` of several variables in one call; panics unless `Ok`.
    pub fn get_reals(&self, vr: &[u32]) -> Vec<f64> {
        let mut v = vec![f64::NAN; vr.len()];
        // SAFETY: a live component, arrays of `len` elements.
        let status = unsafe { (self.fmi.get_real)(self.c, vr.as_ptr(), vr.len(), v.as_mut_ptr()) };
        ok!(self, status, format!("fmi2GetReal({vr:?})"));
        v
    }

    pub fn set_integer(&self, values: &[(u32, i32)]) -> Fmi2Status {
        let (vr, v): (Vec<u32>, Vec<c_int>) = values.iter().copied().unzip();
        self.set_raw(self.fmi.set_integer, &vr, &v)
    }

    pub fn get_integer(&self, vr: u32) -> i32 {
        self.get_raw(self.fmi.get_integer, "fmi2GetInteger", vr, 0)
    }

    pub fn try_get_integer(&self, vr: u32) -> Result<i32, Fmi2Status> {
        self.try_get_raw(self.fmi.get_integer, vr, 0)
    }

    pub fn set_boolean(&self, values: &[(u32, bool)]) -> Fmi2Status {
        let (vr, v): (Vec<u32>, Vec<Fmi2Boolean>) = values
            .iter()
            .map(|&(r, b)| (r, if b { FMI2_TRUE } else { FMI2_FALSE }))
            .unzip();
        self.set_raw(self.fmi.set_boolean, &vr, &v)
    }

    pub fn get_boolean(&self, vr: u32) -> bool {
        self.get_raw(self.fmi.get_boolean, "fmi2GetBoolean", vr, FMI2_FALSE) != FMI2_FALSE
    }

    pub fn try_get_boolean(&self, vr: u32) -> Result<bool, Fmi2Status> {
        self.try_get_raw(self.fmi.get_boolean, vr, FMI2_FALSE)
            .map(|b| b != FMI2_FALSE)
    }

    pub fn set_string(&self, values: &[(u32, &str)]) -> Fmi2Status {
        let owned: Vec<CString> = values
            .iter()
            .map(|(_, s)| CString::new(*s).unwrap())
            .collect();
        let vr: Vec<u32> = values.iter().map(|(r, _)| *r).collect();
        let ptrs: Vec<Fmi2String> = owned.iter().map(|c| c.as_ptr()).collect();
        self.set_raw(self.fmi.set_string, &vr, &ptrs)
    }

    /// `fmi2GetString` of one variable, copied out; panics unless `Ok`.
    pub fn get_string(&self, vr: u32) -> String {
        self.try_get_string(vr).unwrap_or_else(|status| {
            panic!(
                "fmi2GetString({vr}) returned {status:?}; messages: {:?}",
                self.messages()
            )
        })
    }

    pub fn try_get_string(&self, vr: u32) -> Result<String, Fmi2Status> {
        let p = self.try_get_raw(self.fmi.get_string, vr, std::ptr::null())?;
        assert!(!p.is_null(), "fmi2GetString({vr}) returned Ok and NULL");
        // SAFETY: the FMU returns a NUL-terminated string valid until its next call.
        Ok(unsafe { text(p) })
    }

    /// `fmi2GetRealStatus(kind)`; panics unless `Ok`.
    pub fn real_status(&self, kind: Fmi2StatusKind) -> f64 {
        let mut v = f64::NAN;
        // SAFETY: a live component, one slot.
        let status = unsafe { (self.fmi.get_real_status)(self.c, kind, &mut v) };
        ok!(self, status, "fmi2GetRealStatus");
        v
    }

    /// `fmi2GetBooleanStatus(kind)`; panics unless `Ok`.
    pub fn boolean_status(&self, kind: Fmi2StatusKind) -> bool {
        let mut v = FMI2_FALSE;
        // SAFETY: a live component, one slot.
        let status = unsafe { (self.fmi.get_boolean_status)(self.c, kind, &mut v) };
        ok!(self, status, "fmi2GetBooleanStatus");
        v != FMI2_FALSE
    }

    /// `fmi2GetFMUstate` into a new state; panics unless `Ok`.
    pub fn get_fmu_state(&self) -> FmuState<'_, 'a> {
        let mut s: Fmi2FmuState = std::ptr::null_mut();
        // SAFETY: a live component, a NULL state slot.
        let status = unsafe { (self.fmi.get_fmu_state)(self.c, &mut s) };
        ok!(self, status, "fmi2GetFMUstate");
        assert!(!s.is_null(), "fmi2GetFMUstate returned Ok and NULL");
        FmuState { inst: self, s }
    }

    /// `fmi2GetFMUstate` overwriting `state` in place.
    pub fn update_fmu_state(&self, state: &mut FmuState<'_, '_>) -> Fmi2Status {
        // SAFETY: a live component; `state` is one of this FMU's states.
        unsafe { (self.fmi.get_fmu_state)(self.c, &mut state.s) }
    }

    /// `fmi2SetFMUstate`.
    pub fn set_fmu_state(&self, state: &FmuState<'_, '_>) -> Fmi2Status {
        // SAFETY: a live component; `state` is one of this FMU's states, not freed.
        unsafe { (self.fmi.set_fmu_state)(self.c, state.s) }
    }

    /// `fmi2SerializedFMUstateSize` and `fmi2SerializeFMUstate`.
    pub fn serialize(&self, state: &FmuState<'_, '_>) -> Result<Vec<u8>, Fmi2Status> {
        let mut size = 0;
        // SAFETY: a live component and state; `bytes` has room for `size` bytes.
        unsafe {
            match (self.fmi.serialized_size)(self.c, state.s, &mut size) {
                Fmi2Status::Ok => {}
                status => return Err(status),
            }
            let mut bytes = vec![0u8; size];
            match (self.fmi.serialize)(self.c, state.s, bytes.as_mut_ptr().cast(), size) {
                Fmi2Status::Ok => Ok(bytes),
                status => Err(status),
            }
        }
    }

    /// `fmi2DeSerializeFMUstate` into a new state.
    pub fn deserialize(&self, bytes: &[u8]) -> Result<FmuState<'_, 'a>, Fmi2Status> {
        let mut s: Fmi2FmuState = std::ptr::null_mut();
        // SAFETY: a live component; `bytes` holds `len` bytes.
        match unsafe { (self.fmi.deserialize)(self.c, bytes.as_ptr().cast(), bytes.len(), &mut s) }
        {
            Fmi2Status::Ok => Ok(FmuState { inst: self, s }),
            status => {
                assert!(
                    s.is_null(),
                    "a failed fmi2DeSerializeFMUstate allocated a state"
                );
                Err(status)
            }
        }
    }

    /// Every message logged so far.
    pub fn messages(&self) -> Vec<Message> {
        self.messages.lock().unwrap().clone()
    }

    /// Forgets the messages logged so far.
    pub fn clear_messages(&self) {
        self.messages.lock().unwrap().clear();
    }

    /// The text of the last message with status Error, which must exist.
    pub fn last_error(&self) -> String {
        let msgs = self.messages();
        let e = msgs.iter().rev().find(|m| m.status == Fmi2Status::Error);
        e.unwrap_or_else(|| panic!("no error logged; messages: {msgs:?}"))
            .text
            .clone()
    }
}

impl Drop for Instance<'_> {
    fn drop(&mut self) {
        // SAFETY: the component is live and not used afterwards.
        unsafe { (self.fmi.free_instance)(self.c) };
    }
}

/// An `fmi2FMUstate` of an instance; freed with `fmi2FreeFMUstate` on drop.
pub struct FmuState<'i, 'a> {
    inst: &'i Instance<'a>,
    /// The raw state (for calls the helpers do not cover).
    pub s: Fmi2FmuState,
}

impl std::fmt::Debug for FmuState<'_, '_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("FmuState").field("s", &self.s).finish()
    }
}

impl Drop for FmuState<'_, '_> {
    fn drop(&mut self) {
        if !self.s.is_null() {
            // SAFETY: a live state of the live instance it was made by.
            let status = unsafe { (self.inst.fmi.free_fmu_state)(self.inst.c, &mut self.s) };
            if !std::thread::panicking() {
                assert_eq!(status, Fmi2Status::Ok, "fmi2FreeFMUstate");
                assert!(self.s.is_null(), "fmi2FreeFMUstate left the pointer set");
            }
        }
    }
}
