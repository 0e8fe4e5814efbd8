//! What the controller's test files share: the loaded library and value references by name.
#![allow(dead_code)]

use std::sync::OnceLock;

use fmi2_testkit::{Fmi, cdylib};
use fmu_controller::PgnnController;
use fmu_export::Model;
use pgnn_models::FeedforwardModel;
use pgnn_network::{Activation, Kind};
use pgnn_physics::identification::{ExperimentConfig, Split, fit_friction, run_experiment};
use pgnn_physics::params::PlantParams;
use pgnn_training::train::{TrainConfig, train};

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

/// The value of item `item` of the Enumeration variable `name` (`feedforward`, `trajectory`).
pub fn item(name: &str, item: &str) -> i32 {
    let v = PgnnController::INFO
        .variables
        .iter()
        .find(|v| v.name == name)
        .unwrap_or_else(|| panic!("no variable {name}"));
    let fmu_export::VarKind::Enumeration { declared_type, .. } = v.kind else {
        panic!("{name} is no Enumeration")
    };
    declared_type
        .value_of(item)
        .unwrap_or_else(|| panic!("{item} is no item of {name}"))
}

/// `(value reference, item value)` pairs for `fmi2SetInteger` of Enumeration variables.
pub fn items(pairs: &[(&str, &str)]) -> Vec<(u32, i32)> {
    pairs.iter().map(|(n, i)| (vr(n), item(n, i))).collect()
}

/// A network of `kind` with 2 hidden neurons trained as the study trains it (the paper's
/// identification experiment and trainlm), with 2 restarts instead of 50.
pub fn trained(kind: Kind, activation: Activation) -> FeedforwardModel {
    let data = run_experiment(&PlantParams::default(), &ExperimentConfig::paper(0)).unwrap();
    let split = Split::paper(data.usable());
    let friction = fit_friction(&data, split.train.clone());
    let config = TrainConfig {
        restarts: 2,
        ..TrainConfig::paper(kind, activation, 2, 5)
    };
    train(&data, &split, &config, &friction, &|| {}).model_file(&config)
}
