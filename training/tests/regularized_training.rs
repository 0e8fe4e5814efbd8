//! Training the regularized PGNN-II (Bolderman et al. 2022) and the orthogonal-projection PGNN-II
//! (Kon et al. 2022): the large-beta limit is the least-squares physics, the L-curve and its
//! corner, the model file's record, and the restarts going through the usual selection.

mod common;

use common::{assert_recorded_train_mse_is_the_data_s, augmented, one_cycle, pgnn2};
use nalgebra::{DMatrix, DVector};
use pgnn_network::{Activation, Kind, Network};
use pgnn_physics::identification::{Split, fit_friction};
use pgnn_training::dataset::Dataset;
use pgnn_training::decomposition::Decomposition;
use pgnn_training::init;
use pgnn_training::lcurve::{corner, curvature, lambdas};
use pgnn_training::lm::TrainLm;
use pgnn_training::orthogonal::{OrthogonalPenalty, PhysicsBasis};
use pgnn_training::problem::NetworkProblem;
use pgnn_training::train::{TrainConfig, train};
use pgnn_training::{LCurvePoint, Lambda, Regularization};

#[test]
fn with_a_large_beta_the_physics_layer_is_the_least_squares_fit() {
    let data = one_cycle(0);
    let split = Split::paper(data.usable());
    let range = split.train.start..split.train.start + 20_000;
    let ds = Dataset::from_io(&data, Kind::Pgnn2.feature_map(), range);
    let (input_norm, output_norm) = ds.ranges();
    let norm = ds.normalized(&input_norm, &output_norm);
    let fc = fit_friction(&data, split.train.clone());
    let theta0 = [fc.m, -1.0, 0.0, 0.0, fc.fv, fc.fv, fc.fc, fc.fc];
    let net = pgnn2(
        input_norm,
        output_norm,
        vec![0.0; Kind::Pgnn2.layout(2).len()],
    );
    let split_nn = Decomposition::new(&net);
    let basis = PhysicsBasis::new(&split_nn, &norm);
    // Large against the data fit: the in-span part of the network costs 100 times its
    // mean square. (Far larger weights make the penalty stiff: trainlm then crawls along
    // the constraint and has not converged in 400 epochs.)
    let beta = 100.0_f64;
    let penalty = OrthogonalPenalty {
        net: &net,
        data: &norm,
        split: split_nn.clone(),
        basis: &basis,
        beta,
    };
    let problem = augmented(&net, &norm, penalty);
    let p0 = init::initial_weights(&net, Some(&theta0), &mut init::rng(7, 0));
    let report = TrainLm::new().with_epochs(400).minimize(&problem, p0, None);
    let trained = Network {
        params: report.params,
        ..net
    };
    let theta = DVector::from_vec(trained.physical_weights().unwrap());

    // Least squares of u on the same regressor (the raw inputs, no intercept), by SVD. The
    // regressor has rank 7 (ddr is a combination of dr, r, r(t-1)): along the null direction
    // n the weights change no output, so they are compared with that component removed.
    let n_samples = ds.len();
    let x = DMatrix::from_fn(n_samples, 8, |t, i| ds.columns[i][t]);
    let u = DVector::from_vec(ds.target.clone());
    let svd = x.clone().svd(true, true);
    let top = svd.singular_values.max();
    let theta_ls = svd.solve(&u, 1e-9 * top).unwrap();
    let v_t = svd.v_t.as_ref().unwrap();
    let kept: Vec<usize> = (0..8)
        .filter(|&k| svd.singular_values[k] > 1e-9 * top)
        .collect();
    assert_eq!(kept.len(), 7);
    let null = (0..8).find(|k| !kept.contains(k)).unwrap();
    let nv = v_t.row(null).transpose();
    let d_full = &theta - &theta_ls;
    let d = &d_full - &nv * nv.dot(&d_full);
    // Why the tolerance: at a minimum in theta, X (theta - theta_ls) = -g_u P f_NN (the
    // physics layer fits what the network leaves in the span), and beta ||Q' f_NN||^2 is at
    // most the cost of the network-free least squares, so
    // g_u ||Q' f_NN|| <= ||u - X theta_ls|| / sqrt(beta). Each weight's error is then at most
    // sqrt(sum_k V_ik^2 / s_k^2) g_u ||Q' f_NN|| (Cauchy-Schwarz in the singular basis);
    // twice that leaves room for trainlm's finite convergence.
    let f = DVector::from_fn(n_samples, |t, _| {
        let xn: Vec<f64> = norm.columns.iter().map(|c| c[t]).collect();
        split_nn.hidden_output(&trained, &trained.params, &xn, None)
            + split_nn.network_bias(&trained.params)
    });
    let in_span = trained.output_norm.gain(0) * basis.q.tr_mul(&f).norm();
    let misfit = (&u - &x * &theta_ls).norm();
    assert!(
        in_span <= misfit / beta.sqrt(),
        "the network's in-span output {in_span} N above {}",
        misfit / beta.sqrt()
    );
    for i in 0..8 {
        let reach: f64 = kept
            .iter()
            .map(|&k| (v_t[(k, i)] / svd.singular_values[k]).powi(2))
            .sum::<f64>()
            .sqrt();
        let tol = 2.0 * reach * in_span + 1e-12 * theta_ls[i].abs();
        assert!(
            d[i].abs() <= tol,
            "weight {i}: {} vs least squares {} (tolerance {tol:e})",
            theta[i],
            theta_ls[i]
        );
    }
    // The physical ones (mass, u(t-1), viscous, Coulomb) agree to better than 0.1 %; the
    // null direction moved the mass by less than 1e-6 of itself.
    for i in [0, 1, 4, 5, 6, 7] {
        assert!(
            d[i].abs() < 1e-3 * theta_ls[i].abs(),
            "weight {i}: {} vs least squares {}",
            theta[i],
            theta_ls[i]
        );
    }
    assert!((nv[0] * nv.dot(&d_full)).abs() < 1e-6 * theta_ls[0]);
    // The network still fits what the physics cannot: the data MSE is below the
    // least-squares physics'.
    let mse = NetworkProblem::mse_on(&trained, &trained.params, &norm);
    let ls_mse = (misfit / trained.output_norm.gain(0)).powi(2) / n_samples as f64;
    assert!(mse < 0.99 * ls_mse, "{mse} vs least squares {ls_mse}");
}

#[test]
fn the_l_curve_spans_the_toolbox_range_and_its_corner_is_the_bend() {
    let l = lambdas();
    assert_eq!(l.len(), 20);
    assert_eq!((l[0], l[19]), (1e-5, 10.0));
    let ratio = l[1] / l[0];
    for w in l.windows(2) {
        assert!((w[1] / w[0] - ratio).abs() < 1e-12);
    }
    // An L: ten steps down (penalty falls, data fit barely rises), then ten steps right.
    let points: Vec<LCurvePoint> = (0..20)
        .map(|k| {
            let (x, y) = if k <= 9 {
                (0.01 * k as f64, 10.0 - k as f64)
            } else {
                (0.09 + (k - 9) as f64, 1.0 - 0.01 * (k - 9) as f64)
            };
            LCurvePoint {
                lambda: l[k],
                data_fit: x.exp(),
                penalty: y.exp(),
            }
        })
        .collect();
    assert_eq!(corner(&points), 9);
    let kappa = curvature(&points);
    assert!(kappa[0].is_nan() && kappa[19].is_nan());
    assert!(kappa[9] > 0.5, "{kappa:?}");
    // The same points bent the other way (a curve that is no L) have no positive corner;
    // the largest curvature is still taken.
    let flipped: Vec<LCurvePoint> = points
        .iter()
        .map(|p| LCurvePoint {
            penalty: 1.0 / p.penalty,
            ..p.clone()
        })
        .collect();
    assert!(curvature(&flipped)[9] < 0.0);
}

#[test]
fn regularizations_other_than_none_need_pgnn2_and_a_usable_weight() {
    let physics = Regularization::Physics {
        lambda: Lambda::Fixed(0.1),
    };
    assert!(physics.validate(Kind::Pgnn2).is_ok());
    let e = physics.validate(Kind::Pgnn1).unwrap_err().to_string();
    assert!(e.contains("--kind pgnn2") && e.contains("pgnn1"), "{e}");
    let e = Regularization::Orthogonal { beta: -1.0 }
        .validate(Kind::Pgnn2)
        .unwrap_err()
        .to_string();
    assert!(e.contains("beta") && e.contains("-1"), "{e}");
    let e = Regularization::Physics {
        lambda: Lambda::Fixed(f64::INFINITY),
    }
    .validate(Kind::Pgnn2)
    .unwrap_err()
    .to_string();
    assert!(e.contains("lambda"), "{e}");
    assert!(Regularization::None.validate(Kind::Nnarx).is_ok());
}

fn config(regularization: Regularization) -> TrainConfig {
    TrainConfig {
        restarts: 2,
        regularization,
        ..TrainConfig::paper(Kind::Pgnn2, Activation::Tanh, 2, 1)
    }
}

#[test]
fn regularized_and_orthogonal_trainings_give_selected_models_that_record_the_method() {
    let data = one_cycle(0);
    let split = Split::paper(data.usable());
    let friction = fit_friction(&data, split.train.clone());
    let plain = train(
        &data,
        &split,
        &config(Regularization::None),
        &friction,
        &|| {},
    );
    assert!(plain.lcurve.is_none());
    let plain_json = plain.model_file(&config(Regularization::None)).to_json();
    assert!(!plain_json.contains("regularization"), "{plain_json}");

    // A strongly regularized PGNN-II keeps its physics at the friction compensator's
    // (theta* = [m, -1, 0, 0, fv, fv, fc, fc]) to 1 %.
    let strong = config(Regularization::Physics {
        lambda: Lambda::Fixed(1e4),
    });
    let t = train(&data, &split, &strong, &friction, &|| {});
    assert_eq!(t.candidates.len(), 2);
    assert!(t.lcurve.is_none());
    let physics = |w: &[f64]| [w[0], w[1], (w[4] + w[5]) / 2.0, (w[6] + w[7]) / 2.0];
    let star = [friction.m, -1.0, friction.fv, friction.fc];
    let w = physics(&t.best().network.physical_weights().unwrap());
    for i in 0..4 {
        let dev = (w[i] - star[i]).abs();
        assert!(
            dev < 0.01 * star[i].abs(),
            "{i}: {} vs theta* {}",
            w[i],
            star[i]
        );
    }
    // The recorded training MSE is the data's alone (not the regularized cost).
    assert_recorded_train_mse_is_the_data_s(&data, &split, t.best());
    let json = t.model_file(&strong).to_json();
    assert!(
        json.contains("\"method\": \"physics\"") && json.contains("\"l_curve\": false"),
        "{json}"
    );

    let auto = config(Regularization::Physics {
        lambda: Lambda::Auto,
    });
    let t = train(&data, &split, &auto, &friction, &|| {});
    let curve = t.lcurve.as_ref().expect("an L-curve for lambda auto");
    assert_eq!(curve.points.len(), 20);
    assert!((1..19).contains(&curve.chosen), "corner {}", curve.chosen);
    assert!(
        curve
            .points
            .iter()
            .all(|p| p.data_fit > 0.0 && p.penalty > 0.0)
    );
    // Along the curve, more weight means a smaller penalty at the ends.
    assert!(
        curve.points[19].penalty < curve.points[0].penalty,
        "{curve:?}"
    );
    let pgnn_models::FeedforwardModel::Pgnn2(learned) = t.model_file(&auto) else {
        panic!("a PGNN-II model file")
    };
    let record = learned.training.regularization;
    assert_eq!(
        record,
        Some(pgnn_models::RegularizationRecord::Physics {
            lambda: curve.lambda(),
            l_curve: true
        })
    );
    assert_eq!(t.candidates.len(), 2);

    let orthogonal = config(Regularization::Orthogonal { beta: 1.0 });
    let t = train(&data, &split, &orthogonal, &friction, &|| {});
    assert!(t.best().guard.bounded);
    let json = t.model_file(&orthogonal).to_json();
    assert!(json.contains("\"method\": \"orthogonal\""), "{json}");
    // Selection as for every configuration: the best validation among guard passes.
    let passing = t.candidates.iter().filter(|c| c.guard.passed());
    if let Some(best) = passing.min_by(|a, b| a.validation_mse.total_cmp(&b.validation_mse)) {
        assert_eq!(t.selected, best.restart);
    }
}
