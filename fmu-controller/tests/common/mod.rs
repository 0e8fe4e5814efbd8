//! What the controller's test files share: the loaded library and value references by name.
#![allow(dead_code)]

use std::sync::OnceLock;

use fmi2_testkit::{Fmi, Fmi2Status, cdylib, file_uri};
use fmu_controller::PgnnController;

use pgnn_models::FeedforwardModel;
use pgnn_network::{Activation, Kind};
use pgnn_physics::closed_loop::{ClosedLoop, Reference};
use pgnn_physics::feedback::FeedbackController;
use pgnn_physics::identification::{ExperimentConfig, Split, fit_friction, run_experiment};
use pgnn_physics::params::{PlantParams, TS};
use pgnn_physics::plant::Plant;
use pgnn_physics::trajectory::{BackAndForth, Preset};
use pgnn_training::Regularization;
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
    <PgnnController as fmu_export::Variables>::VARIABLES
        .iter()
        .find(|v| v.name == name)
        .unwrap_or_else(|| panic!("no variable {name}"))
        .value_reference
}

/// The value of item `item` of the Enumeration variable `name` (`feedforward`, `trajectory`).
pub fn item(name: &str, item: &str) -> i32 {
    let v = <PgnnController as fmu_export::Variables>::VARIABLES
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
    trained_with(kind, activation, Regularization::None)
}

/// [`trained`] with a regularization (PGNN-II).
pub fn trained_with(
    kind: Kind,
    activation: Activation,
    regularization: Regularization,
) -> FeedforwardModel {
    let data = run_experiment(&PlantParams::default(), &ExperimentConfig::paper(0)).unwrap();
    let split = Split::paper(data.usable());
    let friction = fit_friction(&data, split.train.clone());
    let config = TrainConfig {
        restarts: 2,
        regularization,
        ..TrainConfig::paper(kind, activation, 2, 5)
    };
    train(&data, &split, &config, &friction, &|| {}).model_file(&config)
}

/// Writes `model` as a model file (its text form, as `pgnn train` writes it), runs it in the
/// FMU on the nominal reference (12,000 samples, the in-process plant feeding `y`) and
/// asserts that `u` and `u_ff` equal the in-process closed loop's bit for bit.
pub fn assert_runs_bit_for_bit(model: FeedforwardModel) {
    let kind = model.kind();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join(format!("{kind}.json"));
    model.write(&path).unwrap();
    let model = FeedforwardModel::read(&path).unwrap();

    let reference = Reference::cycles(BackAndForth::preset(Preset::Nominal, TS), 1);
    let n = 12_000;
    let mut in_process = ClosedLoop::new(
        Plant::nominal(PlantParams::default()).unwrap(),
        FeedbackController::pid(TS),
        model,
        reference,
    )
    .with_force_limit(1e6);

    let inst = fmi().instantiate_in("learned", &file_uri(dir.path()));
    assert_eq!(
        inst.set_integer(&items(&[("feedforward", kind.name())])),
        Fmi2Status::OK
    );
    inst.initialize(0.0);
    let mut plant = Plant::nominal(PlantParams::default()).unwrap();
    let mut max_ff: f64 = 0.0;
    for k in 0..n {
        let expected = in_process.step();
        assert_eq!(inst.set_real(&[(vr("y"), plant.y())]), Fmi2Status::OK);
        let [u, u_ff] = [vr("u"), vr("u_ff")].map(|v| inst.get_reals(&[v])[0]);
        assert_eq!(u_ff.to_bits(), expected.u_ff.to_bits(), "{kind} sample {k}");
        assert_eq!(u.to_bits(), expected.u.to_bits(), "{kind} sample {k}");
        assert_eq!(inst.step(k as f64 * TS, TS), Fmi2Status::OK);
        plant.step(u);
        max_ff = max_ff.max(u_ff.abs());
    }
    assert!(max_ff > 10.0, "{kind}: the feedforward acts ({max_ff} N)");
}
