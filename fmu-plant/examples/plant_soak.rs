//! Soak of ClmPlant through the C API, for valgrind (`tests/valgrind.rs`): load the cdylib,
//! instantiate, set a parameter, initialize, step (with FMU states and a rejected call
//! halfway), terminate, free, unload.
//!
//! `plant_soak [steps]` (default 10,000); the cdylib is found next to this executable.

use fmi2_testkit::soak::{check, soak};
use fmi2_testkit::{Fmi, cdylib};

use fmu_plant::ClmPlant;
use pgnn_physics::params::TS;

fn vr(name: &str) -> u32 {
    <ClmPlant as fmu_export::Variables>::VARIABLES
        .iter()
        .find(|v| v.name == name)
        .unwrap_or_else(|| panic!("no variable {name}"))
        .value_reference
}

fn main() {
    let steps: usize = std::env::args()
        .nth(1)
        .map_or(10_000, |s| s.parse().expect("steps"));
    let fmi = Fmi::load(
        &cdylib("fmu_plant", "fmu-plant"),
        fmu_export::guid::<ClmPlant>(),
    )
    .unwrap();
    let inst = fmi.instantiate("soak-plant");
    check(&inst, inst.set_real(&[(vr("m"), 20.0)]), "fmi2SetReal");
    inst.initialize(0.0);
    let u = vr("u");
    soak(&inst, steps, |k| {
        let force = 40.0 * (k as f64 * 1e-3).sin();
        check(&inst, inst.set_real(&[(u, force)]), "fmi2SetReal");
        check(&inst, inst.step(k as f64 * TS, TS), "fmi2DoStep");
    });
    println!("ClmPlant: {steps} steps, y = {}", inst.get_real(vr("y")));
}
