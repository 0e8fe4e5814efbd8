//! The stability certificate at initialization (after Bolderman et al. 2023): a learned model whose recursion
//! is not certified (Lipschitz bound in `u(t-1)` not below 1) is run, but logged as an
//! fmi2Warning under `logStatusWarning` with its bound; a certified one and the physics
//! baselines (the exact `-u(t-1)` of eq. (7)) are not.

mod common;

use common::{fmi, items};
use fmi2_testkit::{Fmi2Status, Message, file_uri};
use pgnn_models::{FeedforwardModel, LearnedModel, TrainingRecord};
use pgnn_network::{Activation, Kind, Network};
use pgnn_physics::feedforward::FrictionCompensator;
use pgnn_physics::params::TS;

/// A PGNN-II set by hand in physical units: the friction compensator's physics layer with
/// `theta_u` on `u(t-1)` and one neuron that adds at most `c` through it, so
/// `L = max(|theta_u|, |theta_u + c|)`.
fn pgnn2(theta_u: f64, c: f64) -> FeedforwardModel {
    let l = Kind::Pgnn2.layout(1);
    let map = Kind::Pgnn2.feature_map();
    let mut params = vec![0.0; l.len()];
    let w = map.friction_compensator_weights(20.0, 40.0, 9.0).unwrap();
    for (i, wi) in w.iter().enumerate() {
        params[l.wp(i)] = *wi;
    }
    let k = map.u_prev_index();
    (params[l.wp(k)], params[l.w1(0, k)], params[l.w2(0)]) = (theta_u, c, 1.0);
    let network = Network::unnormalized(Kind::Pgnn2, Activation::Tanh, 1, TS, params);
    FeedforwardModel::learned(LearnedModel::new(network, TrainingRecord::set_by_hand()))
}

/// The warnings an instance logs through initialization with `model` (written as
/// `resources/<kind>.json`), with `logStatusWarning` on.
fn warnings(model: &FeedforwardModel) -> Vec<Message> {
    let dir = tempfile::tempdir().unwrap();
    model
        .write(&dir.path().join(format!("{}.json", model.kind())))
        .unwrap();
    let inst = fmi().instantiate_in("certificate", &file_uri(dir.path()));
    assert_eq!(
        inst.set_debug_logging(true, &["logStatusWarning"]),
        Fmi2Status::OK
    );
    assert_eq!(
        inst.set_integer(&items(&[("feedforward", model.kind().name())])),
        Fmi2Status::OK
    );
    inst.initialize(0.0);
    // It runs all the same.
    assert_eq!(inst.step(0.0, TS), Fmi2Status::OK);
    inst.messages()
        .into_iter()
        .filter(|m| m.status == Fmi2Status::WARNING)
        .collect()
}

#[test]
fn an_uncertified_model_is_warned_about_with_its_bound() {
    let model = pgnn2(-1.0, -0.25);
    assert!(!model.certificate().certified);
    let w = warnings(&model);
    assert_eq!(w.len(), 1, "{w:?}");
    assert_eq!(w[0].category, "logStatusWarning");
    assert!(
        w[0].text
            .contains("pgnn2 feedforward is not certified stable")
            && w[0].text.contains("L = 1.2500 >= 1 in u(t-1)")
            && w[0].text.contains("not proven to be a contraction"),
        "{}",
        w[0].text
    );
}

#[test]
fn a_certified_model_and_the_physics_baselines_are_not() {
    let model = pgnn2(-0.5, 0.25);
    assert!(model.certificate().certified);
    assert_eq!(warnings(&model), vec![]);
    let friction = FeedforwardModel::Friction(FrictionCompensator {
        m: 20.0,
        fv: 40.0,
        fc: 9.0,
        ts: TS,
    });
    assert!(!friction.certificate().certified);
    assert_eq!(warnings(&friction), vec![]);
}

#[test]
fn the_warning_obeys_the_category_filter() {
    let dir = tempfile::tempdir().unwrap();
    let model = pgnn2(-1.0, -0.25);
    model.write(&dir.path().join("pgnn2.json")).unwrap();
    let inst = fmi().instantiate_in("quiet", &file_uri(dir.path()));
    assert_eq!(
        inst.set_integer(&items(&[("feedforward", "pgnn2")])),
        Fmi2Status::OK
    );
    inst.initialize(0.0);
    assert!(inst.messages().is_empty(), "{:?}", inst.messages());
}
