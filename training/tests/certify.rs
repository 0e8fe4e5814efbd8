//! `--certify` (after Bolderman et al. 2023): the projection puts the Lipschitz bound in `u(t-1)` at the
//! allowed maximum and leaves certified weights alone; a training with it gives only
//! certified candidates.

use pgnn_network::{Activation, Kind, MinMax, Network};
use pgnn_physics::identification::{ExperimentConfig, Split, fit_friction, run_experiment};
use pgnn_physics::params::{PlantParams, TS};
use pgnn_training::certify::{CERTIFY_MAX_LIPSCHITZ, project};
use pgnn_training::train::{TrainConfig, train};

/// A PGNN-II with gains 2 on `u(t-1)` and 4 on the output (physical = 2 x normalized).
fn pgnn2(theta_u: f64, c: f64) -> Network {
    let l = Kind::Pgnn2.layout(1);
    let k = Kind::Pgnn2.feature_map().u_prev_index();
    let mut params = vec![0.3; l.len()];
    (params[l.wp(k)], params[l.w1(0, k)], params[l.w2(0)]) = (theta_u, c, 1.0);
    let mut net = Network::unnormalized(Kind::Pgnn2, Activation::Tanh, 1, TS, params);
    net.input_norm = MinMax {
        min: vec![-2.0; l.inputs],
        max: vec![2.0; l.inputs],
    };
    net.output_norm = MinMax {
        min: vec![-4.0],
        max: vec![4.0],
    };
    net
}

#[test]
fn the_projection_scales_the_bound_down_to_the_maximum_only() {
    // Normalized range [-0.625, -0.5]: physical L = 1.25.
    let net = pgnn2(-0.5, -0.125);
    assert_eq!(net.u_prev_lipschitz_bound(), 1.25);
    let mut p = net.params.clone();
    project(&net, &mut p, 0.99);
    assert!((net.u_prev_lipschitz_bound_with(&p) - 0.99).abs() < 1e-15);
    // Only the weights on u(t-1) moved, by 0.99 / 1.25.
    let l = net.layout();
    let k = 1;
    for (i, (a, b)) in p.iter().zip(&net.params).enumerate() {
        if i == l.wp(k) || i == l.w1(0, k) {
            assert!((a - b * 0.99 / 1.25).abs() < 1e-15, "{i}");
        } else {
            assert_eq!(a, b, "{i}");
        }
    }
    // Certified weights are left as they are.
    let net = pgnn2(-0.25, 0.125);
    let mut p = net.params.clone();
    project(&net, &mut p, 0.99);
    assert_eq!(p, net.params);
}

#[test]
fn a_certified_training_gives_only_certified_candidates() {
    let data = run_experiment(&PlantParams::default(), &ExperimentConfig::paper(0)).unwrap();
    let split = Split::paper(data.usable());
    let friction = fit_friction(&data, split.train.clone());
    let config = TrainConfig {
        restarts: 2,
        certify: Some(CERTIFY_MAX_LIPSCHITZ),
        ..TrainConfig::paper(Kind::Pgnn2, Activation::Tanh, 2, 1)
    };
    let t = train(&data, &split, &config, &friction, &|| {});
    for c in &t.candidates {
        let l = c.network.u_prev_lipschitz_bound();
        assert!(
            l <= CERTIFY_MAX_LIPSCHITZ * (1.0 + 1e-12),
            "restart {}: L = {l}",
            c.restart
        );
        assert!(c.train_mse.is_finite() && c.epochs > 0);
    }
    let model = t.model_file(&config);
    assert!(model.certificate().certified);
}
