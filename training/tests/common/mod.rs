//! What the regularization tests share: one cycle of the identification experiment, a
//! PGNN-II on its normalization, and a data problem with extra residuals.
#![allow(dead_code)]

use pgnn_network::{Activation, Kind, MinMax, Network};
use pgnn_physics::identification::{ExperimentConfig, IoData, run_experiment};
use pgnn_physics::params::{PlantParams, TS};
use pgnn_training::augmented::Augmented;
use pgnn_training::dataset::Normalized;
use pgnn_training::lm::LeastSquaresProblem;
use pgnn_training::problem::NetworkProblem;

/// One nominal cycle of the identification experiment with dither seed `seed`.
pub fn one_cycle(seed: u64) -> IoData {
    let config = ExperimentConfig {
        cycles: 1,
        ..ExperimentConfig::paper(seed)
    };
    run_experiment(&PlantParams::default(), &config).unwrap()
}

/// A PGNN-II with 2 tanh neurons.
pub fn pgnn2(input_norm: MinMax, output_norm: MinMax, params: Vec<f64>) -> Network {
    Network {
        kind: Kind::Pgnn2,
        activation: Activation::Tanh,
        hidden: 2,
        input_norm,
        output_norm,
        ts: TS,
        params,
    }
}

/// `net`'s data residuals on `data` (no mass floor), then `extra`'s.
pub fn augmented<'a, E>(net: &'a Network, data: &'a Normalized, extra: E) -> Augmented<'a, E> {
    Augmented {
        data: NetworkProblem {
            net,
            data,
            mass_floor: None,
        },
        extra,
    }
}

/// Central differences of every residual against the analytic Jacobian, and the problem's
/// normal equations against `J'J`, `J'r`, `r'r` of its dense Jacobian and residuals.
pub fn check_problem(problem: &dyn LeastSquaresProblem, p: &[f64]) {
    let j = problem.jacobian(p);
    let r = problem.residuals(p);
    assert_eq!(
        (j.nrows(), r.len()),
        (problem.num_residuals(), problem.num_residuals())
    );
    for k in 0..p.len() {
        let h = 1e-6;
        let (mut a, mut b) = (p.to_vec(), p.to_vec());
        a[k] += h;
        b[k] -= h;
        let fd = (problem.residuals(&a) - problem.residuals(&b)) / (2.0 * h);
        for i in 0..r.len() {
            assert!(
                (fd[i] - j[(i, k)]).abs() < 1e-7 * (1.0 + fd[i].abs()),
                "J[{i},{k}]: analytic {} vs finite differences {}",
                j[(i, k)],
                fd[i]
            );
        }
    }
    let ne = problem.normal_equations(p);
    let (jtj, jtr) = (j.tr_mul(&j), j.tr_mul(&r));
    assert!((&ne.jtj - &jtj).amax() < 1e-10 * jtj.amax());
    assert!((&ne.jtr - &jtr).amax() < 1e-10 * (1.0 + jtr.amax()));
    assert!((ne.sse - r.norm_squared()).abs() < 1e-10 * r.norm_squared());
    assert!((problem.sum_of_squares(p) - r.norm_squared()).abs() < 1e-10 * r.norm_squared());
}

/// The training MSE recorded for `c` is the data's alone (measured again on the training
/// block of `data`), not the augmented cost trainlm minimized.
pub fn assert_recorded_train_mse_is_the_data_s(
    data: &IoData,
    split: &pgnn_physics::identification::Split,
    c: &pgnn_training::train::Candidate,
) {
    let direct = data.mse(&c.network, split.train.clone());
    assert!(
        (direct - c.train_mse).abs() < 1e-9 * direct,
        "{direct} vs {}",
        c.train_mse
    );
}
