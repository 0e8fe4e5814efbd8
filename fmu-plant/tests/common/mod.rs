//! What the plant's test files share: the loaded library, value references by name, and
//! a force sequence through every friction regime.
#![allow(dead_code)]

use std::sync::OnceLock;

use fmi2_testkit::{Fmi, cdylib};

use fmu_plant::ClmPlant;
use pgnn_physics::params::TS;

pub fn guid() -> String {
    fmu_export::guid::<ClmPlant>()
}

/// The ClmPlant cdylib cargo built next to the test.
pub fn load() -> Fmi {
    Fmi::load(&cdylib("fmu_plant", "fmu-plant"), guid()).unwrap()
}

/// [`load`], once per test binary.
pub fn fmi() -> &'static Fmi {
    static FMI: OnceLock<Fmi> = OnceLock::new();
    FMI.get_or_init(load)
}

/// The value reference of a variable, from the table the description is generated from.
pub fn vr(name: &str) -> u32 {
    <ClmPlant as fmu_export::Variables>::VARIABLES
        .iter()
        .find(|v| v.name == name)
        .unwrap_or_else(|| panic!("no variable {name}"))
        .value_reference
}

/// A force sequence through stick, break-away, slip, reversals and coming to rest: 10 N
/// (below the static friction) at first, then a slow sine of 60 N with steps of +-15 N,
/// with pauses of zero force in which friction stops the mover.
pub fn force(k: usize) -> f64 {
    let t = k as f64 * TS;
    if k < 300 {
        10.0
    } else if k % 5000 >= 3500 {
        0.0
    } else {
        60.0 * (2.0 * std::f64::consts::PI * 1.5 * t).sin()
            + if (k / 700) % 2 == 0 { 15.0 } else { -15.0 }
    }
}
