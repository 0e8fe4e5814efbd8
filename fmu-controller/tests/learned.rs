//! Learned feedforwards in the controller FMU: a model trained by `pgnn-training` and
//! written as a model file runs in the FMU exactly as the Rust inference runs it, bit for
//! bit, for every network kind.

mod common;

use common::{assert_runs_bit_for_bit, fmi, items, trained};
use fmi2_testkit::{Fmi2Status, file_uri};
use pgnn_network::{Activation, Kind};

#[test]
fn the_fmu_runs_learned_models_bit_for_bit_like_the_rust_inference() {
    for (kind, activation) in [
        (Kind::Pgnn2, Activation::Tanh),
        (Kind::Pgnn1, Activation::Relu),
        (Kind::Nnarx, Activation::Tanh),
    ] {
        assert_runs_bit_for_bit(trained(kind, activation));
    }
}

#[test]
fn a_model_file_of_another_kind_or_a_broken_network_is_refused() {
    let model = trained(Kind::Pgnn1, Activation::Tanh);
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("pgnn2.json"), model.to_json()).unwrap();
    let mut text = model.to_json();
    text = text.replacen("\"hidden\": 2", "\"hidden\": 3", 1);
    std::fs::write(dir.path().join("pgnn1.json"), text).unwrap();
    for (kind, reason) in [
        ("pgnn2", "holds a `pgnn1` feedforward"),
        ("pgnn1", "needs 31 parameters"),
    ] {
        let inst = fmi().instantiate_in("refuse", &file_uri(dir.path()));
        assert_eq!(
            inst.set_integer(&items(&[("feedforward", kind)])),
            Fmi2Status::OK
        );
        assert_eq!(inst.setup(0.0), Fmi2Status::OK);
        assert_eq!(inst.enter_initialization_mode(), Fmi2Status::OK);
        assert_eq!(inst.exit_initialization_mode(), Fmi2Status::ERROR);
        assert!(inst.last_error().contains(reason), "{}", inst.last_error());
    }
}
