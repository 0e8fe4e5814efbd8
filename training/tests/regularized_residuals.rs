//! The residuals of the regularized PGNN-II (Bolderman et al. 2022) and of the orthogonal projection
//! (Kon et al. 2022): the physics/network split against the network's own output, every analytic
//! Jacobian against finite differences, the sparse normal equations against the dense ones,
//! and the optimized initialization against a direct least-squares solve.

mod common;

use common::{augmented, check_problem, one_cycle, pgnn2};
use nalgebra::{DMatrix, DVector};
use pgnn_network::{Kind, Network};
use pgnn_physics::identification::{Split, fit_friction};
use pgnn_training::augmented::ExtraResiduals;
use pgnn_training::dataset::{Dataset, Normalized};
use pgnn_training::decomposition::Decomposition;
use pgnn_training::init;
use pgnn_training::lm::LeastSquaresProblem;
use pgnn_training::orthogonal::{OrthogonalPenalty, PhysicsBasis};
use pgnn_training::physics_penalty::{PhysicsPenalty, PhysicsScaling, optimized_init};

/// A PGNN-II with 2 tanh neurons and arbitrary weights on `samples` training samples of the
/// identification experiment (one cycle, dither seed 1).
fn setup(samples: usize) -> (Network, Normalized) {
    let data = one_cycle(1);
    let split = Split::paper(data.usable());
    let range = split.train.start..split.train.start + samples;
    let ds = Dataset::from_io(&data, Kind::Pgnn2.feature_map(), range);
    let (input_norm, output_norm) = ds.ranges();
    let norm = ds.normalized(&input_norm, &output_norm);
    let l = Kind::Pgnn2.layout(2);
    let params = (0..l.len())
        .map(|i| ((i * 37 % 17) as f64 / 8.5 - 1.0) * 0.9)
        .collect();
    (pgnn2(input_norm, output_norm, params), norm)
}

fn row(data: &Normalized, t: usize) -> Vec<f64> {
    data.columns.iter().map(|c| c[t]).collect()
}

#[test]
fn the_split_adds_up_to_the_network_in_normalized_and_physical_units() {
    let (net, data) = setup(200);
    let split = Decomposition::new(&net);
    let l = net.layout();
    let theta = net.physical_weights().unwrap();
    let gu = net.output_norm.gain(0);
    for t in [0, 57, 199] {
        let xn = row(&data, t);
        let mut g = vec![f64::NAN; l.len()];
        let hidden = split.hidden_output(&net, &net.params, &xn, Some(&mut g));
        // Physical units: u = g_u (W2 h + b_NN) + theta' x.
        let x: Vec<f64> = (0..l.inputs)
            .map(|i| net.input_norm.invert(i, xn[i]))
            .collect();
        let physics: f64 = theta.iter().zip(&x).map(|(a, b)| a * b).sum();
        let u = net.output_norm.invert(0, net.output_with(&net.params, &xn));
        let split_u = gu * (hidden + split.network_bias(&net.params)) + physics;
        assert!(
            (u - split_u).abs() < 1e-9 * u.abs().max(1.0),
            "{u} vs {split_u}"
        );
        // The hidden part is sum_j W2_j tanh(W1_j xn + b1_j).
        let p = &net.params;
        let direct: f64 = (0..l.hidden)
            .map(|j| {
                let z = p[l.b1(j)] + (0..8).map(|i| p[l.w1(j, i)] * xn[i]).sum::<f64>();
                p[l.w2(j)] * z.tanh()
            })
            .sum();
        assert!((hidden - direct).abs() < 1e-12, "{hidden} vs {direct}");
        assert!(g[split.hidden_indices()].iter().all(|x| x.is_finite()));
    }
    // At the friction-compensator start the network's bias is zero.
    let mut p = vec![0.0; l.len()];
    let (wn, b2) = net.normalized_linear(&[20.0, -1.0, 0.0, 0.0, 40.0, 40.0, 9.0, 9.0]);
    for (i, w) in wn.iter().enumerate() {
        p[l.wp(i)] = *w;
    }
    p[l.b2()] = b2;
    assert!(split.network_bias(&p).abs() < 1e-12);
    assert_eq!((split.n_phy(), split.n_nn()), (8, 21));
}

#[test]
fn physics_penalty_residuals_and_jacobian_equal_their_definitions() {
    let (net, data) = setup(50);
    let l = net.layout();
    let theta_star = [0.9, -1.0, 0.0, 0.0, 0.2, 0.25, 0.05, 0.04];
    let mse_star = 0.01;
    let scaling = PhysicsScaling::new(&theta_star, mse_star);
    // Lambda_phy = sqrt(MSE*/n_phy) / |theta*_i|; the zero entries take the largest |theta*|.
    let sigma = (mse_star / 8.0_f64).sqrt();
    for (i, t) in theta_star.iter().enumerate() {
        let size = if *t == 0.0 { 1.0 } else { t.abs() };
        assert!((scaling.diag[i] - sigma / size).abs() < 1e-15, "diag {i}");
    }
    let lambda = 0.3;
    let penalty = PhysicsPenalty::new(&net, scaling.clone(), lambda, data.len());
    // The unweighted penalty against the formula, with b_NN from the physical form.
    let p = &net.params;
    let phys: f64 = (0..8)
        .map(|i| (scaling.diag[i] * (p[l.wp(i)] - theta_star[i])).powi(2))
        .sum::<f64>()
        / 8.0;
    // With W2 = 0 the force at x = 0 is g_u b_NN.
    let mut no_hidden = net.clone();
    for j in 0..l.hidden {
        no_hidden.params[l.w2(j)] = 0.0;
    }
    let b_nn = no_hidden.force_of(&[0.0; 8]) / net.output_norm.gain(0);
    // The network's weights count against a data fit in N^2: 1/g_u^2 in normalized units.
    let gu2 = net.output_norm.gain(0).powi(2);
    let nn: f64 = (p[..l.wp(0)].iter().map(|w| w * w).sum::<f64>() + b_nn * b_nn) / (21.0 * gu2);
    assert!((penalty.penalty(p) - gu2 * (phys + nn)).abs() < 1e-12 * gu2 * (phys + nn));
    let e = penalty.residuals(p);
    assert_eq!(e.len(), 8 + 21);
    assert!(
        (e.norm_squared() - data.len() as f64 * lambda * (phys + nn)).abs()
            < 1e-10 * e.norm_squared()
    );
    check_problem(&augmented(&net, &data, penalty), p);
}

#[test]
fn orthogonal_residuals_and_jacobian_equal_their_definitions() {
    let (net, data) = setup(3000);
    let split = Decomposition::new(&net);
    let basis = PhysicsBasis::new(&split, &data);
    // Q is orthonormal and spans the regressor: Q Q' x = x for each regressor column.
    let qtq = basis.q.tr_mul(&basis.q);
    assert!((qtq - DMatrix::identity(basis.rank(), basis.rank())).amax() < 1e-12);
    let mut phi = DMatrix::zeros(data.len(), 8);
    let mut r = vec![0.0; 8];
    for t in 0..data.len() {
        split.regressor(&data, t, &mut r);
        for i in 0..8 {
            phi[(t, i)] = r[i];
        }
    }
    let back = &basis.q * basis.q.tr_mul(&phi);
    assert!((&back - &phi).amax() < 1e-8 * phi.amax());
    let beta = 2.5;
    let penalty = OrthogonalPenalty {
        net: &net,
        data: &data,
        split: split.clone(),
        basis: &basis,
        beta,
    };
    // e = sqrt(beta) Q' f_NN, f_NN(t) = W2 h(t) + b_NN, computed sample by sample.
    let p = &net.params;
    let f = DVector::from_fn(data.len(), |t, _| {
        split.hidden_output(&net, p, &row(&data, t), None) + split.network_bias(p)
    });
    let expected = basis.q.tr_mul(&f) * beta.sqrt();
    let e = penalty.residuals(p);
    assert!((&e - &expected).amax() < 1e-10 * expected.amax());
    check_problem(&augmented(&net, &data, penalty), p);
}

#[test]
fn the_physics_regressor_has_rank_seven() {
    // ddr(t) = 4/Ts dr(t) + 4/Ts^2 (r(t-1) - r(t)): the three-point differences of the same
    // positions are linearly dependent, so one singular value is at the level of rounding.
    let (net, data) = setup(20_000);
    let basis = PhysicsBasis::new(&Decomposition::new(&net), &data);
    let s = &basis.singular_values;
    assert_eq!(basis.rank(), 7, "singular values {s:?}");
    assert!(s[7] < 1e-11 * s[0], "{s:?}");
    assert!(s[6] > 1e-7 * s[0], "{s:?}");
}

#[test]
fn the_optimized_initialization_is_the_direct_regularized_least_squares_solution() {
    let (net, data) = setup(3000);
    let l = net.layout();
    let n = data.len() as f64;
    // theta* and MSE* of a friction compensator fitted on the whole experiment.
    let io = one_cycle(1);
    let fc = fit_friction(&io, Split::paper(io.usable()).train);
    let physical = [fc.m, -1.0, 0.0, 0.0, fc.fv, fc.fv, fc.fc, fc.fc];
    let (theta_star, _) = net.normalized_linear(&physical);
    let scaling = PhysicsScaling::new(&theta_star, 2e-4);
    let mut rng = init::rng(3, 0);
    let p0 = init::initial_weights(&net, Some(&physical), &mut rng);
    for lambda in [1e-4, 0.1] {
        let penalty = PhysicsPenalty::new(&net, scaling.clone(), lambda, data.len());
        let problem = augmented(&net, &data, penalty);
        let p = optimized_init(&problem, p0.clone());
        // The hidden layer is kept.
        for k in 0..l.w2(0) {
            assert_eq!(p[k].to_bits(), p0[k].to_bits());
        }
        // Direct: the stacked system in z = [W2, Wp, b2], solved by SVD.
        let z: Vec<usize> = (0..2)
            .map(|j| l.w2(j))
            .chain((0..8).map(|i| l.wp(i)))
            .chain([l.b2()])
            .collect();
        let rows = data.len() + 8 + 2 + 1;
        let (mut a, mut d) = (DMatrix::zeros(rows, z.len()), DVector::zeros(rows));
        for t in 0..data.len() {
            let xn = row(&data, t);
            for j in 0..2 {
                let mut s = p0[l.b1(j)];
                for i in 0..8 {
                    s += p0[l.w1(j, i)] * xn[i];
                }
                a[(t, j)] = s.tanh();
            }
            for i in 0..8 {
                a[(t, 2 + i)] = xn[i];
            }
            a[(t, 10)] = 1.0;
            d[t] = data.target[t];
        }
        let gu = net.output_norm.gain(0);
        let (wp, wn) = ((n * lambda / 8.0).sqrt(), (n * lambda / 21.0).sqrt() / gu);
        for i in 0..8 {
            a[(data.len() + i, 2 + i)] = wp * scaling.diag[i];
            d[data.len() + i] = wp * scaling.diag[i] * theta_star[i];
        }
        for j in 0..2 {
            a[(data.len() + 8 + j, j)] = wn;
        }
        // b_NN = b2 - sum_i Wp_i c_i/g_i + c_u/g_u towards zero.
        let last = rows - 1;
        a[(last, 10)] = wn;
        for i in 0..8 {
            a[(last, 2 + i)] = -wn * net.input_norm.center(i) / net.input_norm.gain(i);
        }
        d[last] = -wn * net.output_norm.center(0) / net.output_norm.gain(0);
        let direct = a.clone().svd(true, true).solve(&d, 1e-14).unwrap();
        let cost = |zz: &DVector<f64>| (&a * zz - &d).norm_squared();
        let ours = DVector::from_iterator(z.len(), z.iter().map(|&k| p[k]));
        assert!(
            (cost(&ours) - cost(&direct)).abs() < 1e-9 * cost(&direct),
            "lambda {lambda}: cost {} vs direct {}",
            cost(&ours),
            cost(&direct)
        );
        for c in 0..z.len() {
            assert!(
                (ours[c] - direct[c]).abs() < 1e-5 * (1.0 + direct[c].abs()),
                "lambda {lambda}, z[{c}]: {} vs direct {}",
                ours[c],
                direct[c]
            );
        }
        // And it is a minimum of the full problem in those weights: its gradient there is 0.
        let g = problem.normal_equations(&p).jtr;
        for &k in &z {
            assert!(g[k].abs() < 1e-6 * n, "gradient {k}: {}", g[k]);
        }
    }
}
