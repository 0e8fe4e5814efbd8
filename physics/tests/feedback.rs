//! The feedback controller: the printed form is unstable, the series form has the
//! intended 5 Hz crossover, and the Tustin discretization matches it.

use nalgebra::{Complex, DMatrix};
use pgnn_physics::feedback::{self, FeedbackController, StateSpace, TransferFunction};
use pgnn_physics::params::{FrictionParams, TS};

const M: f64 = 19.96;
const FV: f64 = FrictionParams::TABLE_I.fv;

/// The plant the controller was tuned on: `1/(m s^2 + fv s)`.
fn plant(s: Complex<f64>) -> Complex<f64> {
    Complex::new(1.0, 0.0) / (s * s * M + s * FV)
}

fn loop_gain(c: &TransferFunction, omega: f64) -> Complex<f64> {
    let s = Complex::new(0.0, omega);
    c.eval(s) * plant(s)
}

/// Crossover frequency [rad/s] by bisection on log |L| (|L| decreasing there).
fn crossover(c: &TransferFunction) -> f64 {
    let (mut lo, mut hi) = (0.01_f64, 1e4_f64);
    for _ in 0..200 {
        let mid = (lo * hi).sqrt();
        if loop_gain(c, mid).norm() > 1.0 {
            lo = mid
        } else {
            hi = mid
        }
    }
    (lo * hi).sqrt()
}

fn phase_margin_deg(c: &TransferFunction) -> f64 {
    let pm = 180.0 + loop_gain(c, crossover(c)).arg().to_degrees();
    if pm > 180.0 { pm - 360.0 } else { pm }
}

/// Continuous closed-loop poles of controller `c` on the plant (states: y, v, controller).
fn continuous_closed_loop_poles(c: &TransferFunction) -> Vec<Complex<f64>> {
    let k = StateSpace::from_tf(c);
    // Plant: y' = v, v' = (u - fv v)/m; u = Ck xk + Dk e, e = -y; xk' = Ak xk + Bk e.
    let mut a = DMatrix::zeros(5, 5);
    a[(0, 1)] = 1.0;
    a[(1, 1)] = -FV / M;
    a[(1, 0)] = -k.d / M;
    for j in 0..3 {
        a[(1, 2 + j)] = k.c[j] / M;
        a[(2 + j, 0)] = -k.b[j];
        for i in 0..3 {
            a[(2 + i, 2 + j)] = k.a[(i, j)];
        }
    }
    a.complex_eigenvalues().iter().cloned().collect()
}

#[test]
fn printed_controller_is_unstable_as_the_spec_says() {
    let poles = continuous_closed_loop_poles(&feedback::printed());
    let unstable: Vec<_> = poles.iter().filter(|p| p.re > 0.0).collect();
    assert_eq!(unstable.len(), 2, "{poles:?}");
    for p in unstable {
        assert!(
            (p.re - 0.29).abs() < 0.02 && (p.im.abs() - 1.84).abs() < 0.02,
            "{p}"
        );
    }
    let fc = crossover(&feedback::printed()) / std::f64::consts::TAU;
    assert!((fc - 0.3).abs() < 0.05, "printed crossover {fc} Hz");
    let pm = phase_margin_deg(&feedback::printed());
    assert!((pm + 21.0).abs() < 2.0, "printed phase margin {pm} deg");
}

#[test]
fn series_controller_has_5_hz_crossover_and_38_degrees_margin() {
    let c = feedback::series();
    let fc = crossover(&c) / std::f64::consts::TAU;
    assert!((fc - 5.0).abs() < 0.25, "crossover {fc} Hz");
    let pm = phase_margin_deg(&c);
    assert!((pm - 38.0).abs() < 2.0, "phase margin {pm} deg");
    assert!(continuous_closed_loop_poles(&c).iter().all(|p| p.re < 0.0));
}

#[test]
fn discrete_response_is_within_one_percent_below_100_hz() {
    let c = feedback::series();
    let d = StateSpace::from_tf(&c).tustin(TS);
    let mut worst: f64 = 0.0;
    for i in 0..=400 {
        let f = 0.01 * (1e4_f64).powf(f64::from(i) / 400.0); // 0.01 .. 100 Hz
        let w = std::f64::consts::TAU * f;
        let cont = c.eval(Complex::new(0.0, w));
        let disc = d.discrete_response(w, TS);
        worst = worst.max(((disc - cont) / cont).norm());
    }
    assert!(worst < 0.01, "worst relative difference {worst}");
}

#[test]
fn discrete_closed_loop_poles_are_inside_the_unit_circle() {
    // ZOH-discretized plant 1/(m s^2 + fv s), states (y, v).
    let alpha = FV / M;
    let e = (-alpha * TS).exp();
    let ap = [[1.0, (1.0 - e) / alpha], [0.0, e]];
    let bp = [
        (TS - (1.0 - e) / alpha) / (alpha * M),
        (1.0 - e) / (alpha * M),
    ];
    let k = *FeedbackController::pid(TS).system();
    // u[k] = Ck xk + Dk e[k], e = -y; x_p+ = Ap x_p + Bp u; xk+ = Ak xk + Bk e.
    let mut a = DMatrix::zeros(5, 5);
    for i in 0..2 {
        for j in 0..2 {
            a[(i, j)] = ap[i][j];
        }
        a[(i, 0)] -= bp[i] * k.d;
        for j in 0..3 {
            a[(i, 2 + j)] = bp[i] * k.c[j];
        }
    }
    for i in 0..3 {
        a[(2 + i, 0)] = -k.b[i];
        for j in 0..3 {
            a[(2 + i, 2 + j)] = k.a[(i, j)];
        }
    }
    let poles = a.complex_eigenvalues();
    let largest = poles.iter().map(|p| p.norm()).fold(0.0, f64::max);
    assert!(largest < 1.0, "{poles:?}");
    // And it is a real loop, not a trivially damped one: slowest pole near 1.
    assert!(largest > 0.999);
}

#[test]
fn controller_step_implements_its_state_space() {
    let mut c = FeedbackController::pid(TS);
    let sys = *c.system();
    assert!(sys.d > 0.0, "Tustin gives direct feedthrough");
    let u0 = c.step(1e-6);
    assert_eq!(u0, sys.d * 1e-6);
    // A constant error integrates: the output grows without bound.
    let mut last = u0;
    for _ in 0..100_000 {
        last = c.step(1e-6);
    }
    assert!(last > 10.0 * u0);
}
