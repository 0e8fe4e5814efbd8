//! The analytic gradient of every network kind against central finite differences.

use pgnn_network::{Activation, Kind, MinMax, Network};
use pgnn_physics::feedforward::{InverseModel, Window};

fn network(kind: Kind, activation: Activation, hidden: usize, seed: u64) -> Network {
    let l = kind.layout(hidden);
    // A deterministic spread of weights of both signs.
    let params = (0..l.len())
        .map(|i| (((i as u64 * 7919 + seed * 104_729) % 1000) as f64 / 500.0 - 1.0) * 1.3)
        .collect();
    let d = l.inputs;
    Network {
        kind,
        activation,
        hidden,
        input_norm: MinMax {
            min: (0..d).map(|i| -1.0 - i as f64).collect(),
            max: (0..d).map(|i| 2.0 + 0.5 * i as f64).collect(),
        },
        output_norm: MinMax {
            min: vec![-150.0],
            max: vec![170.0],
        },
        ts: 1e-4,
        params,
    }
}

#[test]
fn analytic_gradient_equals_finite_differences() {
    for kind in Kind::ALL {
        for activation in [Activation::Relu, Activation::Tanh] {
            for hidden in [1, 2, 4] {
                let net = network(kind, activation, hidden, hidden as u64);
                let d = net.layout().inputs;
                for s in 0..5 {
                    let xn: Vec<f64> = (0..d)
                        .map(|i| ((i * 13 + s * 7) % 11) as f64 / 5.5 - 1.0 + 0.013)
                        .collect();
                    let mut grad = vec![0.0; net.params.len()];
                    let out = net.output_and_gradient(&net.params, &xn, &mut grad);
                    assert_eq!(out, net.output_with(&net.params, &xn));
                    for k in 0..net.params.len() {
                        let h = 1e-6;
                        let (mut p1, mut p2) = (net.params.clone(), net.params.clone());
                        p1[k] += h;
                        p2[k] -= h;
                        let fd =
                            (net.output_with(&p1, &xn) - net.output_with(&p2, &xn)) / (2.0 * h);
                        assert!(
                            (fd - grad[k]).abs() < 1e-7 * (1.0 + fd.abs()),
                            "{kind:?} {activation:?} n={hidden} param {k}: {} vs {fd}",
                            grad[k]
                        );
                    }
                }
            }
        }
    }
}

#[test]
fn recursion_gain_equals_finite_differences_in_physical_units() {
    for kind in Kind::ALL {
        let net = network(kind, Activation::Tanh, 2, 3);
        let w = Window {
            next: 0.0101,
            now: 0.01,
            prev: 0.0099,
            prev2: 0.0098,
        };
        let u_prev = 12.0;
        let x = net.features(&w, u_prev);
        let h = 1e-5;
        let fd = (net.force(&w, u_prev + h) - net.force(&w, u_prev - h)) / (2.0 * h);
        assert!(
            (net.u_prev_gain(&x) - fd).abs() < 1e-6 * (1.0 + fd.abs()),
            "{kind:?}"
        );
    }
}

#[test]
fn physics_layer_reproduces_the_friction_compensator() {
    let mut net = network(Kind::Pgnn2, Activation::Tanh, 2, 1);
    let l = net.layout();
    let w = net
        .kind
        .feature_map()
        .friction_compensator_weights(19.97, 39.4, 8.9)
        .unwrap();
    let (wn, b) = net.normalized_linear(&w);
    for j in 0..l.hidden {
        net.params[l.w2(j)] = 0.0;
    }
    for i in 0..l.inputs {
        net.params[l.wp(i)] = wn[i];
    }
    net.params[l.b2()] = b;
    let fc = pgnn_physics::feedforward::FrictionCompensator {
        m: 19.97,
        fv: 39.4,
        fc: 8.9,
        ts: 1e-4,
    };
    for (k, &r) in [0.0, 1e-7, 3e-6, 0.02].iter().enumerate() {
        let win = Window {
            next: r + 5e-6,
            now: r,
            prev: r - 4.9e-6,
            prev2: r - 9.7e-6 * k as f64,
        };
        let (a, b) = (net.force(&win, 7.5), fc.force(&win, 7.5));
        assert!((a - b).abs() < 1e-9 * (1.0 + b.abs()), "{a} vs {b}");
    }
    let phys = net.physical_weights().unwrap();
    for (p, q) in phys.iter().zip(w) {
        assert!((p - q).abs() < 1e-12 * (1.0 + q.abs()));
    }
}

#[test]
fn validation_catches_broken_networks() {
    let mut net = network(Kind::Pgnn1, Activation::Relu, 2, 0);
    assert!(net.validate().is_ok());
    net.params.pop();
    assert!(
        net.validate()
            .unwrap_err()
            .to_string()
            .contains("needs 21 parameters")
    );
    let mut net = network(Kind::Pgnn1, Activation::Relu, 2, 0);
    net.params[3] = f64::NAN;
    assert!(net.validate().is_err());
    let mut net = network(Kind::Nnarx, Activation::Relu, 2, 0);
    net.input_norm.min.pop();
    assert!(net.validate().is_err());
}
