//! FirstOrder through the shared C-API harness `fmi2-testkit`: the loaded library, the
//! demo's value references and resource URI, and the exact solution to compare with.
#![allow(dead_code)]

use std::sync::OnceLock;

pub use fmi2_testkit::{Fmi, Message};

#[allow(unused_imports)]
pub use fmu_demo::{PANIC_TRIGGER_GAIN, VR_B, VR_K, VR_RESOURCES, VR_T, VR_U, VR_X, VR_X0};

pub type Instance = fmi2_testkit::Instance<'static>;

pub fn guid() -> String {
    fmu_export::guid::<fmu_demo::FirstOrder>()
}

pub const RESOURCES_URI: &str = "file:///tmp/first%20order/resources";

/// The FirstOrder cdylib cargo built next to the test, with [`RESOURCES_URI`].
pub fn load() -> Fmi {
    Fmi::load(&fmi2_testkit::cdylib("fmu_demo", "fmu-demo"), guid())
        .unwrap()
        .with_resources(RESOURCES_URI)
}

/// [`load`], once per test binary.
pub fn fmi() -> &'static Fmi {
    static FMI: OnceLock<Fmi> = OnceLock::new();
    FMI.get_or_init(load)
}

/// Instantiated with the demo's GUID and resource URI.
pub fn instance(name: &str) -> Instance {
    fmi().instantiate(name)
}

/// Instantiated, set up at `start`, parameters set, initialized.
pub fn initialized(name: &str, start: f64, params: &[(u32, f64)]) -> Instance {
    let inst = instance(name);
    assert_eq!(inst.setup(start), fmu_export::abi::Fmi2Status::OK);
    assert_eq!(inst.set_real(params), fmu_export::abi::Fmi2Status::OK);
    assert_eq!(
        inst.enter_initialization_mode(),
        fmu_export::abi::Fmi2Status::OK
    );
    assert_eq!(
        inst.exit_initialization_mode(),
        fmu_export::abi::Fmi2Status::OK
    );
    inst
}

/// Instantiates with the given GUID and resource URI; `Err` carries the messages when the
/// FMU returned NULL.
pub fn try_instantiate(name: &str, guid: &str, resources: &str) -> Result<Instance, Vec<Message>> {
    fmi().try_instantiate(name, guid, Some(resources))
}

/// The exact solution of dx/dt = (k*u - x)/T over `h` from `x`.
pub fn exact(x: f64, k: f64, t_const: f64, u: f64, h: f64) -> f64 {
    k * u + (x - k * u) * (-h / t_const).exp()
}
