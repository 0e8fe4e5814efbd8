//! What the controller's test files share: the loaded library and value references by name.
#![allow(dead_code)]

use std::sync::OnceLock;

use fmi2_testkit::{Fmi, cdylib};
use fmu_controller::PgnnController;
use fmu_export::Model;

pub fn guid() -> String {
    fmu_export::guid::<PgnnController>()
}

/// The PgnnController cdylib cargo built next to the test.
pub fn load() -> Fmi {
    Fmi::load(&cdylib("fmu_controller", "fmu-controller"), guid()).unwrap()
}

/// [`load`], once per test binary.
pub fn fmi() -> &'static Fmi {
    static FMI: OnceLock<Fmi> = OnceLock::new();
    FMI.get_or_init(load)
}

/// The value reference of a variable, from the table the description is generated from.
pub fn vr(name: &str) -> u32 {
    PgnnController::INFO
        .variables
        .iter()
        .find(|v| v.name == name)
        .unwrap_or_else(|| panic!("no variable {name}"))
        .value_reference
}
