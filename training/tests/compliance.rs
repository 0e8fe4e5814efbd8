//! The physics-compliance regularization: its residuals' Jacobian against finite
//! differences, the block kernels' normal equations against the dense ones, the grid's
//! targets against the friction compensator, and a training that does what the blocks
//! ask: with a large `gamma_ZE` the network follows the physics model on the envelope.

mod common;

use common::{assert_recorded_train_mse_is_the_data_s, augmented, check_problem, one_cycle, pgnn2};
use pgnn_network::{Activation, Kind, Network};
use pgnn_physics::envelope::{Envelope, window_at};
use pgnn_physics::feedforward::InverseModel;
use pgnn_physics::identification::{Split, fit_friction};
use pgnn_training::augmented::ExtraResiduals;
use pgnn_training::compliance::{Compliance, ComplianceResiduals, ComplianceSet, grid_points};
use pgnn_training::dataset::Dataset;
use pgnn_training::lm::LeastSquaresProblem;
use pgnn_training::train::{TrainConfig, train};

const ENVELOPE: Envelope = Envelope {
    velocity: 0.25,
    acceleration: 20.0,
    position: [0.0, 0.05],
};

fn compliance(gamma_data: f64, gamma_envelope: f64) -> Compliance {
    Compliance {
        gamma_data,
        gamma_envelope,
        envelope: ENVELOPE,
    }
}

#[test]
fn the_residuals_jacobian_and_normal_equations_agree_with_finite_differences() {
    let data = one_cycle(1);
    let split = Split::paper(data.usable());
    let friction = fit_friction(&data, split.train.clone());
    // 150 training points keep the dense checks small; the grid is the full 8000.
    let train = split.train.start..split.train.start + 150;
    let ds = Dataset::from_io(&data, Kind::Pgnn2.feature_map(), train.clone());
    let (input, output) = ds.ranges();
    let norm = ds.normalized(&input, &output);
    let l = Kind::Pgnn2.layout(2);
    let params: Vec<f64> = (0..l.len())
        .map(|i| ((i * 37 % 17) as f64 / 8.5 - 1.0) * 0.9)
        .collect();
    let net = pgnn2(input.clone(), output.clone(), params.clone());
    let set = ComplianceSet::new(
        &compliance(0.3, 0.05),
        Kind::Pgnn2.feature_map(),
        (&input, &output),
        &data,
        train,
        &friction,
    );
    assert_eq!(set.blocks.len(), 2);
    assert_eq!(set.len(), 150 + 8000);
    // The envelope block's weight is gamma_ZE N / N_E.
    assert!((set.blocks[1].1 - 0.05 * 150.0 / 8000.0).abs() < 1e-15);
    let extra = ComplianceResiduals {
        net: &net,
        set: &set,
    };
    let problem = augmented(&net, &norm, extra);

    let p = &params;
    assert_eq!(problem.residuals(p).len(), 150 + 150 + 8000);
    check_problem(&problem, p);
    assert!(
        (extra.sum_of_squares(p) - extra.residuals(p).norm_squared()).abs()
            < 1e-10 * extra.residuals(p).norm_squared()
    );
}

#[test]
fn the_grid_s_targets_are_the_friction_compensator_on_smooth_motions() {
    let data = one_cycle(0);
    let split = Split::paper(data.usable());
    let friction = fit_friction(&data, split.train.clone());
    let map = Kind::Pgnn1.feature_map();
    let points = grid_points(&ENVELOPE, map, &friction, data.ts);
    assert_eq!(points.len(), 8000);
    let grid = ENVELOPE.grid(20);
    for j in [0, 1234, 4321, 7999] {
        let k = &grid[j];
        let w = window_at(k, data.ts);
        // u(t-1) is the smooth motion's force one sample earlier ...
        let v1 = k.v - k.a * data.ts;
        let u_prev = friction.m * k.a + friction.fv * v1 + friction.fc * v1.signum();
        assert!((points.columns[1][j] - u_prev).abs() < 1e-9 * (1.0 + u_prev.abs()));
        // ... and the target the friction compensator's recursion on it, which on a
        // smooth motion is about m a + fv v + fc sign(v).
        let target = friction.force(&w, u_prev);
        assert_eq!(points.target[j], target);
        let smooth = friction.m * k.a + friction.fv * k.v + friction.fc * k.v.signum();
        if k.v.abs() > 0.02 {
            assert!((target - smooth).abs() < 0.05, "{target} vs {smooth}");
        }
    }
}

#[test]
fn weights_and_envelopes_that_cannot_be_trained_are_refused() {
    assert!(compliance(0.0, 1.0).validate().is_ok());
    let e = compliance(-1.0, 0.0).validate().unwrap_err().to_string();
    assert!(e.contains("gamma_ZN") && e.contains("-1"), "{e}");
    let e = compliance(0.0, f64::INFINITY)
        .validate()
        .unwrap_err()
        .to_string();
    assert!(e.contains("gamma_ZE"), "{e}");
    let bad = Compliance {
        envelope: Envelope {
            velocity: -0.1,
            ..ENVELOPE
        },
        ..compliance(0.0, 1.0)
    };
    let e = bad.validate().unwrap_err().to_string();
    assert!(e.contains("envelope velocity"), "{e}");
}

/// The largest deviation [N] of `net` from the friction compensator over the envelope grid.
fn worst_grid_deviation(
    net: &Network,
    friction: &pgnn_physics::feedforward::FrictionCompensator,
) -> f64 {
    let points = grid_points(&ENVELOPE, net.kind.feature_map(), friction, net.ts);
    (0..points.len())
        .map(|j| {
            let k = &ENVELOPE.grid(20)[j];
            let w = window_at(k, net.ts);
            (net.force(&w, points.columns[1][j]) - points.target[j]).abs()
        })
        .fold(0.0, f64::max)
}

#[test]
fn an_envelope_weight_makes_the_network_follow_the_physics_outside_the_data() {
    let data = one_cycle(0);
    let split = Split::paper(data.usable());
    let friction = fit_friction(&data, split.train.clone());
    let base = TrainConfig {
        restarts: 2,
        ..TrainConfig::paper(Kind::Pgnn1, Activation::Tanh, 2, 1)
    };
    let plain = train(&data, &split, &base, &friction, &|| {});
    // gamma_ZE = 1: the grid's mean square counts as much as the data's. (Far larger
    // weights let the grid dominate the first epochs, the validation MSE, which sees the
    // data only, rises six times in a row and trainlm stops on weights fitted to neither.)
    let strong = TrainConfig {
        compliance: Some(compliance(0.0, 1.0)),
        ..base
    };
    let t = train(&data, &split, &strong, &friction, &|| {});
    let (dev_plain, dev_strong) = (
        worst_grid_deviation(&plain.best().network, &friction),
        worst_grid_deviation(&t.best().network, &friction),
    );
    assert!(
        dev_strong < 0.5 * dev_plain,
        "compliant {dev_strong} N vs plain {dev_plain} N"
    );
    // The recorded training MSE is the data's alone, and the file records the settings.
    assert_recorded_train_mse_is_the_data_s(&data, &split, t.best());
    let json = t.model_file(&strong).to_json();
    assert!(
        json.contains("\"gamma_envelope\": 1.0") && json.contains("\"envelope_velocity\": 0.25"),
        "{json}"
    );
    assert!(!plain.model_file(&base).to_json().contains("compliance"));
}

#[test]
fn the_pair_penalty_s_jacobian_is_exact_and_a_large_weight_equalizes_the_pairs() {
    use pgnn_training::pair_penalty::{PAIRS, PairPenalty};
    let data = one_cycle(0);
    let split = Split::paper(data.usable());
    let friction = fit_friction(&data, split.train.clone());
    let train_range = split.train.start..split.train.start + 100;
    let ds = Dataset::from_io(&data, Kind::Pgnn2.feature_map(), train_range.clone());
    let (input, output) = ds.ranges();
    let norm = ds.normalized(&input, &output);
    let l = Kind::Pgnn2.layout(2);
    let params: Vec<f64> = (0..l.len()).map(|i| (i as f64 * 0.37).sin()).collect();
    let net = pgnn2(input.clone(), output.clone(), params.clone());
    let set = ComplianceSet::new(
        &compliance(0.0, 0.2),
        Kind::Pgnn2.feature_map(),
        (&input, &output),
        &data,
        train_range,
        &friction,
    );
    // The pair residuals are the physical weights' differences on the first input's scale.
    let pairs = PairPenalty::new(&net, 0.5, 100);
    let e = pairs.residuals(&params);
    let theta = net.physical_weights().unwrap();
    for (k, &(a, b)) in PAIRS.iter().enumerate() {
        let expected =
            (0.5f64 * 100.0).sqrt() * (theta[a] - theta[b]) * input.gain(a) / output.gain(0);
        assert!(
            (e[k] - expected).abs() < 1e-9 * (1.0 + expected.abs()),
            "{k}: {} vs {expected}",
            e[k]
        );
    }
    // With the compliance beside it (the tuple of extras) and alone in an Option.
    let extra = (
        Some(ComplianceResiduals {
            net: &net,
            set: &set,
        }),
        Some(pairs.clone()),
    );
    check_problem(&augmented(&net, &norm, extra), &params);
    let none: (Option<ComplianceResiduals<'_>>, Option<PairPenalty<'_>>) = (None, None);
    assert_eq!(none.len(), 0);
    check_problem(
        &augmented(&net, &norm, (None::<PairPenalty<'_>>, Some(pairs))),
        &params,
    );

    // Trained with a large kappa, each pair's physical weights are (nearly) one weight.
    let base = TrainConfig {
        restarts: 2,
        ..TrainConfig::paper(Kind::Pgnn2, Activation::Tanh, 2, 1)
    };
    let spread = |t: &pgnn_training::train::Training| {
        let w = t.best().network.physical_weights().unwrap();
        PAIRS
            .iter()
            .map(|&(a, b)| (w[a] - w[b]).abs() / (1.0 + w[a].abs().max(w[b].abs())))
            .fold(0.0, f64::max)
    };
    let plain = train(&data, &split, &base, &friction, &|| {});
    let paired = TrainConfig {
        pair_penalty: Some(1e3),
        ..base
    };
    let t = train(&data, &split, &paired, &friction, &|| {});
    assert!(
        spread(&t) < 1e-3,
        "paired {} vs plain {}",
        spread(&t),
        spread(&plain)
    );
    assert!(spread(&plain) > 10.0 * spread(&t));
    assert!(
        t.model_file(&paired)
            .to_json()
            .contains("\"pair_penalty\": 1000.0")
    );
}
