//! The stability certificate in the model file (after Bolderman et al. 2023): every kind has one, a learned
//! model's is written beside its weights, old files without it load, and a file whose
//! claim the weights do not bear out is refused (the claim is never trusted).

use std::path::Path;

use pgnn_models::{Certificate, FeedforwardModel, LearnedModel, TrainingRecord};
use pgnn_network::{Activation, Kind, Network};
use pgnn_physics::feedforward::{FrictionCompensator, IdealFeedforward, MassFeedforward};
use pgnn_physics::params::{PlantParams, TS};

/// A PGNN-II whose physics weight on `u(t-1)` is `theta_u` and whose one neuron adds `c`
/// through `u(t-1)` (weights in physical units).
fn pgnn2(theta_u: f64, c: f64) -> FeedforwardModel {
    let l = Kind::Pgnn2.layout(1);
    let k = Kind::Pgnn2.feature_map().u_prev_index();
    let mut params = vec![0.05; l.len()];
    (params[l.wp(k)], params[l.w1(0, k)], params[l.w2(0)]) = (theta_u, c, 1.0);
    let network = Network::unnormalized(Kind::Pgnn2, Activation::Tanh, 1, TS, params);
    FeedforwardModel::learned(LearnedModel::new(network, TrainingRecord::set_by_hand()))
}

fn stored(model: &FeedforwardModel) -> Option<Certificate> {
    match model {
        FeedforwardModel::Pgnn2(m) => m.certificate,
        _ => None,
    }
}

#[test]
fn every_kind_has_a_certificate() {
    let none = FeedforwardModel::None.certificate();
    assert_eq!((none.lipschitz_u_prev, none.certified), (0.0, true));
    for physics in [
        FeedforwardModel::Mass(MassFeedforward { m: 20.0, ts: TS }),
        FeedforwardModel::Friction(FrictionCompensator {
            m: 20.0,
            fv: 40.0,
            fc: 9.0,
            ts: TS,
        }),
        FeedforwardModel::Ideal(IdealFeedforward {
            plant: PlantParams::default(),
            ts: TS,
        }),
    ] {
        let c = physics.certificate();
        assert_eq!(
            (c.lipschitz_u_prev, c.certified),
            (1.0, false),
            "{}",
            physics.kind()
        );
    }
    // -0.5 + 0.25 tanh': the slope lies in [-0.5, -0.25], so L = 0.5 (numbers exact in
    // binary, so the bounds are too).
    let c = pgnn2(-0.5, 0.25).certificate();
    assert_eq!((c.lipschitz_u_prev, c.certified), (0.5, true));
    // -1 - 0.25 tanh': in [-1.25, -1], L = 1.25.
    let c = pgnn2(-1.0, -0.25).certificate();
    assert_eq!((c.lipschitz_u_prev, c.certified), (1.25, false));
    assert!(c.describe().contains("not certified"), "{}", c.describe());
}

#[test]
fn the_file_carries_the_certificate_and_reads_back() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("m.json");
    let m = pgnn2(-0.5, 0.25);
    assert_eq!(stored(&m), Some(m.certificate()));
    m.write(&p).unwrap();
    let text = std::fs::read_to_string(&p).unwrap();
    assert!(text.contains("\"lipschitz_u_prev\": 0.5"), "{text}");
    assert!(text.contains("\"certified\": true"), "{text}");
    assert_eq!(FeedforwardModel::read(&p).unwrap(), m);
}

#[test]
fn a_file_from_before_the_certificate_loads_and_gets_it_recomputed() {
    let m = pgnn2(-1.0, -0.25);
    let mut v: serde_json::Value = serde_json::from_str(&m.to_json()).unwrap();
    v.as_object_mut().unwrap().remove("certificate").unwrap();
    let old = FeedforwardModel::from_json(&v.to_string(), Path::new("old.json")).unwrap();
    assert_eq!(stored(&old), None);
    let c = old.certificate();
    assert_eq!((c.lipschitz_u_prev, c.certified), (1.25, false));
}

#[test]
fn a_hostile_file_claiming_a_certificate_its_weights_do_not_give_is_refused() {
    let m = pgnn2(-1.0, -0.25);
    let text = m.to_json();
    // The honest file loads.
    FeedforwardModel::from_json(&text, Path::new("h.json")).unwrap();
    let edit = |f: &dyn Fn(&mut serde_json::Value)| {
        let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
        f(&mut v);
        FeedforwardModel::from_json(&v.to_string(), Path::new("h.json"))
            .unwrap_err()
            .to_string()
    };
    // Claims to be certified with a small bound.
    let err = edit(&|v| {
        v["certificate"] = serde_json::json!({"lipschitz_u_prev": 0.5, "certified": true});
    });
    assert!(
        err.contains("claims L = 0.5 (certified)") && err.contains("give L = 1.25 (not certified)"),
        "{err}"
    );
    assert!(err.contains("remove the `certificate` field"), "{err}");
    // The right bound with the wrong verdict.
    let err = edit(&|v| v["certificate"]["certified"] = serde_json::json!(true));
    assert!(
        err.contains("(certified)") && err.contains("(not certified)"),
        "{err}"
    );
    // The claim left as it was, the weights edited under it.
    let err = edit(&|v| {
        let k = Kind::Pgnn2.layout(1).wp(1);
        v["network"]["params"][k] = serde_json::json!(-0.5);
    });
    assert!(
        err.contains("claims L = 1.25") && err.contains("give L = 0.75 (certified)"),
        "{err}"
    );
    // A certificate that is no certificate.
    let err = edit(&|v| v["certificate"] = serde_json::json!({"certified": true}));
    assert!(err.contains("malformed"), "{err}");
}
