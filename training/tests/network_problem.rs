//! The network training problem: block kernels equal the plain per-sample definitions,
//! and the Jacobian equals finite differences.

use pgnn_network::{Activation, Kind, Network};
use pgnn_physics::identification::{ExperimentConfig, Split, run_experiment};
use pgnn_physics::params::{PlantParams, TS};
use pgnn_training::dataset::Dataset;
use pgnn_training::lm::LeastSquaresProblem;
use pgnn_training::problem::NetworkProblem;

fn setup(
    kind: Kind,
    activation: Activation,
    hidden: usize,
    samples: usize,
) -> (Network, pgnn_training::dataset::Normalized) {
    let data = run_experiment(&PlantParams::default(), &ExperimentConfig::paper(1)).unwrap();
    let split = Split::paper(data.usable());
    let range = split.train.start..split.train.start + samples;
    let ds = Dataset::from_io(&data, kind.feature_map(), range);
    let (input_norm, output_norm) = ds.ranges();
    let norm = ds.normalized(&input_norm, &output_norm);
    let l = kind.layout(hidden);
    let params = (0..l.len())
        .map(|i| ((i * 37 % 17) as f64 / 8.5 - 1.0) * 0.9)
        .collect();
    (
        Network {
            kind,
            activation,
            hidden,
            input_norm,
            output_norm,
            ts: TS,
            params,
        },
        norm,
    )
}

#[test]
fn block_kernels_equal_the_per_sample_definitions() {
    for kind in Kind::ALL {
        for activation in [Activation::Relu, Activation::Tanh] {
            // 1000 samples: 15 full blocks and a partial one.
            let (net, data) = setup(kind, activation, 4, 1000);
            let problem = NetworkProblem {
                net: &net,
                data: &data,
                mass_floor: None,
            };
            let p = net.params.clone();
            let j = problem.jacobian(&p);
            let r = problem.residuals(&p);
            let ne = problem.normal_equations(&p);
            let jtj = j.tr_mul(&j);
            let jtr = j.tr_mul(&r);
            let scale = jtj.amax();
            assert!(
                (&ne.jtj - &jtj).amax() < 1e-11 * scale,
                "{kind:?} {activation:?} J'J"
            );
            assert!(
                (&ne.jtr - &jtr).amax() < 1e-11 * (1.0 + jtr.amax()),
                "{kind:?} {activation:?} J'r"
            );
            assert!((ne.sse - r.norm_squared()).abs() < 1e-11 * r.norm_squared());
            assert!(
                (problem.sum_of_squares(&p) - r.norm_squared()).abs() < 1e-11 * r.norm_squared()
            );
        }
    }
}

#[test]
fn jacobian_equals_finite_differences_on_real_data() {
    for kind in Kind::ALL {
        let (net, data) = setup(kind, Activation::Tanh, 2, 50);
        let problem = NetworkProblem {
            net: &net,
            data: &data,
            mass_floor: None,
        };
        let p = net.params.clone();
        let j = problem.jacobian(&p);
        for k in 0..p.len() {
            let h = 1e-6;
            let (mut a, mut b) = (p.clone(), p.clone());
            a[k] += h;
            b[k] -= h;
            let fd = (problem.residuals(&a) - problem.residuals(&b)) / (2.0 * h);
            for t in 0..data.len() {
                assert!(
                    (fd[t] - j[(t, k)]).abs() < 1e-7 * (1.0 + fd[t].abs()),
                    "{kind:?} J[{t},{k}]"
                );
            }
        }
    }
}
