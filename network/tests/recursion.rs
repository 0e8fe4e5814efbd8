//! The recursion's gain through `u(t-1)` (after Bolderman et al. 2023): the slope range and the Lipschitz
//! bound hold every finite-difference slope over many random inputs, are attained where
//! the activations can reach their extreme slopes together, and are never looser than
//! `|theta_u| + sum |c_i|`; PGNN-II's physics layer read back in physical units.

use pgnn_network::{Activation, Features, Kind, MinMax, Network};

/// splitmix64: a deterministic stream of uniform numbers without a dependency.
struct Rng(u64);

impl Rng {
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
        lo + (hi - lo) * (z >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// A network with random weights in [-2, 2] and ranges of different sizes per channel
/// (so that the normalization's gains matter).
fn random_network(kind: Kind, activation: Activation, hidden: usize, rng: &mut Rng) -> Network {
    let l = kind.layout(hidden);
    let params = (0..l.len()).map(|_| rng.uniform(-2.0, 2.0)).collect();
    let mut net = Network::unnormalized(kind, activation, hidden, 1e-4, params);
    let d = l.inputs as u32;
    net.input_norm.min = (0..d).map(|i| -1.0 - 3.0 * f64::from(i)).collect();
    net.input_norm.max = (0..d).map(|i| 2.0 + 10.0 * f64::from(i)).collect();
    net.output_norm = MinMax::fit(1, [&[-150.0][..], &[230.0][..]]);
    net
}

/// Raw features spread over (and a little beyond) the normalization's ranges.
fn random_features(net: &Network, rng: &mut Rng) -> Features {
    let mut x = [0.0; pgnn_network::MAX_FEATURES];
    for (i, xi) in x.iter_mut().enumerate().take(net.input_norm.dim()) {
        let (lo, hi) = (net.input_norm.min[i], net.input_norm.max[i]);
        let pad = 0.2 * (hi - lo);
        *xi = rng.uniform(lo - pad, hi + pad);
    }
    x
}

/// The secant slope of the force in `u(t-1)` between `x[k] - h` and `x[k] + h` [N/N].
fn secant(net: &Network, x: &Features, h: f64) -> f64 {
    let k = net.kind.feature_map().u_prev_index();
    let (mut a, mut b) = (*x, *x);
    a[k] -= h;
    b[k] += h;
    (net.force_of(&b) - net.force_of(&a)) / (2.0 * h)
}

#[test]
fn the_bound_holds_every_observed_slope_and_is_below_the_triangle_bound() {
    let mut rng = Rng(14);
    for kind in Kind::ALL {
        for activation in [Activation::Relu, Activation::Tanh] {
            for hidden in [1, 2, 4] {
                for _ in 0..20 {
                    let net = random_network(kind, activation, hidden, &mut rng);
                    let range = net.u_prev_slope_range();
                    let bound = net.u_prev_lipschitz_bound();
                    let triangle = net.u_prev_triangle_bound();
                    assert!(range.lower <= range.upper);
                    assert_eq!(bound, range.lower.abs().max(range.upper.abs()));
                    assert!(bound <= triangle * (1.0 + 1e-15), "{bound} > {triangle}");
                    let k = kind.feature_map().u_prev_index();
                    let mut largest: f64 = 0.0;
                    for _ in 0..500 {
                        let x = random_features(&net, &mut rng);
                        // Secants of any width are averages of the derivative along
                        // the segment, so each must lie in the range.
                        for h in [1e-6, 1e-3, 0.3].map(|f| f * net.input_norm.gain(k)) {
                            let s = secant(&net, &x, h);
                            let tol = 1e-7 * (1.0 + bound);
                            assert!(
                                s >= range.lower - tol && s <= range.upper + tol,
                                "{kind:?} {activation:?} n={hidden}: slope {s} outside [{}, {}]",
                                range.lower,
                                range.upper
                            );
                            largest = largest.max(s.abs());
                        }
                        // The analytic derivative, too.
                        let g = net.u_prev_gain(&x);
                        assert!(g >= range.lower - 1e-9 && g <= range.upper + 1e-9);
                    }
                    assert!(largest <= bound + 1e-7 * (1.0 + bound));
                    assert!(largest > 0.0, "the networks do feed u(t-1) back");
                }
            }
        }
    }
}

/// A PGNN-II whose neurons all have `c_i > 0` and zero bias: at the normalized input 0
/// every `z_i` is 0, where both ReLU (just above) and tanh have slope 1.
fn aligned(activation: Activation) -> Network {
    let mut rng = Rng(3);
    let mut net = random_network(Kind::Pgnn2, activation, 3, &mut rng);
    let l = net.layout();
    let k = net.kind.feature_map().u_prev_index();
    for j in 0..l.hidden {
        net.params[l.b1(j)] = 0.0;
        net.params[l.w1(j, k)] = 0.3 + 0.1 * j as f64;
        net.params[l.w2(j)] = 0.5;
    }
    net.params[l.wp(k)] = 0.2;
    net
}

#[test]
fn the_bound_is_attained_where_every_neuron_has_slope_one() {
    for activation in [Activation::Relu, Activation::Tanh] {
        let net = aligned(activation);
        let k = net.kind.feature_map().u_prev_index();
        let scale = net.output_norm.gain(0) / net.input_norm.gain(k);
        // theta_u + sum c_i = 0.2 + 0.5 * (0.3 + 0.4 + 0.5), all of one sign: the triangle
        // bound is attained too.
        let expected = scale * (0.2 + 0.5 * 1.2);
        let bound = net.u_prev_lipschitz_bound();
        assert!(
            (bound - expected).abs() < 1e-12 * expected,
            "{bound} vs {expected}"
        );
        assert!((net.u_prev_triangle_bound() - expected).abs() < 1e-12 * expected);
        // The raw input whose normalized value is 0 on every channel (the centers); for
        // ReLU a step just above it, where every z_i > 0.
        let mut x = [0.0; pgnn_network::MAX_FEATURES];
        for (i, xi) in x.iter_mut().enumerate().take(net.input_norm.dim()) {
            *xi = net.input_norm.center(i);
        }
        let h = 1e-4 * net.input_norm.gain(k);
        if activation == Activation::Relu {
            x[k] += 2.0 * h;
        }
        let slope = secant(&net, &x, h);
        assert!(
            (slope - bound).abs() < 1e-6 * bound,
            "{activation:?}: slope {slope} vs bound {bound}"
        );
    }
}

#[test]
fn mixed_signs_make_the_bound_tighter_than_the_triangle_bound() {
    let mut net = aligned(Activation::Tanh);
    let l = net.layout();
    let k = net.kind.feature_map().u_prev_index();
    // c = (0.15, -0.2, 0.25) on theta_u = -1: the range is [-1.2, -0.6] (normalized).
    net.params[l.w2(1)] = -0.5;
    net.params[l.wp(k)] = -1.0;
    let scale = net.output_norm.gain(0) / net.input_norm.gain(k);
    let r = net.u_prev_slope_range();
    assert!((r.lower - scale * -1.2).abs() < 1e-12 * scale);
    assert!((r.upper - scale * -0.6).abs() < 1e-12 * scale);
    assert!((net.u_prev_lipschitz_bound() - scale * 1.2).abs() < 1e-12 * scale);
    assert!((net.u_prev_triangle_bound() - scale * 1.6).abs() < 1e-12 * scale);
}

#[test]
fn kinds_without_a_physics_layer_have_theta_u_zero() {
    let mut rng = Rng(7);
    for kind in [Kind::Nnarx, Kind::Pgnn1] {
        let mut net = random_network(kind, Activation::Tanh, 2, &mut rng);
        let l = net.layout();
        for j in 0..l.hidden {
            net.params[l.w2(j)] = 0.0;
        }
        // No neuron feeds u(t-1) through: no gain at all.
        assert_eq!(net.u_prev_lipschitz_bound(), 0.0, "{kind:?}");
    }
}

#[test]
fn physics_parameters_are_the_physical_weights_and_the_bias_of_the_linear_part() {
    let mut rng = Rng(21);
    // The friction compensator's start with the hidden layer silent: L = |theta_u| = 1,
    // the pole at z = -1.
    let l = Kind::Pgnn2.layout(2);
    let w = Kind::Pgnn2
        .feature_map()
        .friction_compensator_weights(19.97, 39.4, 8.9)
        .unwrap();
    let mut params = vec![0.0; l.len()];
    params[l.wp(0)..l.wp(0) + 8].copy_from_slice(&w);
    let start = Network::unnormalized(Kind::Pgnn2, Activation::Tanh, 2, 1e-4, params);
    assert_eq!(start.u_prev_lipschitz_bound(), 1.0);
    let p = start.physics_parameters().unwrap();
    assert_eq!((p.fv_mean(), p.fc_mean(), p.bias), (39.4, 8.9, 0.0));

    // Any weights: the fields are the physical weights in input order, and force =
    // linear part + output gain * sum_j W2_j h_j.
    let net = random_network(Kind::Pgnn2, Activation::Relu, 3, &mut rng);
    let p = net.physics_parameters().unwrap();
    let l = net.layout();
    let weights = [
        p.m, p.u_prev, p.r, p.r_prev, p.fv, p.fv_prev, p.fc, p.fc_prev,
    ];
    assert_eq!(weights.to_vec(), net.physical_weights().unwrap());
    for _ in 0..50 {
        let x = random_features(&net, &mut rng);
        let xn = net.normalize(&x);
        let hidden: f64 = (0..l.hidden)
            .map(|j| {
                let z = net.params[l.b1(j)]
                    + (0..l.inputs)
                        .map(|i| net.params[l.w1(j, i)] * xn[i])
                        .sum::<f64>();
                net.params[l.w2(j)] * z.max(0.0)
            })
            .sum();
        let linear: f64 = weights.iter().zip(&x).map(|(w, x)| w * x).sum::<f64>() + p.bias;
        let expected = linear + net.output_norm.gain(0) * hidden;
        let force = net.force_of(&x);
        assert!(
            (force - expected).abs() < 1e-9 * (1.0 + force.abs()),
            "{force} vs {expected}"
        );
    }
    for kind in [Kind::Nnarx, Kind::Pgnn1] {
        assert!(
            random_network(kind, Activation::Tanh, 2, &mut rng)
                .physics_parameters()
                .is_none()
        );
    }
}
