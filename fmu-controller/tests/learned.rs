//! Learned feedforwards in the controller FMU: a model trained by `pgnn-training` and
//! written as a model file runs in the FMU exactly as the Rust inference runs it, bit for
//! bit, for every network kind.

mod common;

use common::{fmi, items, trained, vr};
use fmi2_testkit::{Fmi2Status, file_uri};
use pgnn_models::FeedforwardModel;
use pgnn_network::{Activation, Kind};
use pgnn_physics::closed_loop::{ClosedLoop, Reference};
use pgnn_physics::feedback::FeedbackController;
use pgnn_physics::params::{PlantParams, TS};
use pgnn_physics::plant::Plant;
use pgnn_physics::trajectory::{BackAndForth, Preset};

#[test]
fn the_fmu_runs_learned_models_bit_for_bit_like_the_rust_inference() {
    for (kind, activation) in [
        (Kind::Pgnn2, Activation::Tanh),
        (Kind::Pgnn1, Activation::Relu),
        (Kind::Nnarx, Activation::Tanh),
    ] {
        let model = trained(kind, activation);
        let dir = tempfile::tempdir().unwrap();
        // The file goes through its text form, as it would from `pgnn train`.
        let path = dir.path().join(format!("{}.json", kind.name()));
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
            assert_eq!(
                u_ff.to_bits(),
                expected.u_ff.to_bits(),
                "{kind:?} sample {k}"
            );
            assert_eq!(u.to_bits(), expected.u.to_bits(), "{kind:?} sample {k}");
            assert_eq!(inst.step(k as f64 * TS, TS), Fmi2Status::OK);
            plant.step(u);
            max_ff = max_ff.max(u_ff.abs());
        }
        assert!(max_ff > 10.0, "{kind:?}: the feedforward acts ({max_ff} N)");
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
