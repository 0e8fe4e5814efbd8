//! The feedback controller: the printed form is unstable, the series form has the
//! intended 5 Hz crossover, and the Tustin discretization matches it; the settings give
//! today's controller bit for bit by default and the same loop shape for any mover.

use std::f64::consts::{PI, TAU};

use nalgebra::{Complex, DMatrix};
use pgnn_physics::closed_loop::{ClosedLoop, Reference};
use pgnn_physics::feedback::{
    self, FeedbackController, FeedbackSettings, StateSpace, TransferFunction, gain_for_mass,
};
use pgnn_physics::feedforward::NoFeedforward;
use pgnn_physics::params::{FrictionParams, PlantParams, TS};
use pgnn_physics::plant::Plant;
use pgnn_physics::trajectory::{BackAndForth, Preset};

const M: f64 = 19.96;
const FV: f64 = FrictionParams::TABLE_I.fv;

/// A mover `1/(m s^2 + fv s)`.
#[derive(Debug, Clone, Copy)]
struct Mover {
    m: f64,
    fv: f64,
}

/// The plant the controller was tuned on.
const PAPER: Mover = Mover { m: M, fv: FV };

impl Mover {
    fn response(&self, s: Complex<f64>) -> Complex<f64> {
        Complex::new(1.0, 0.0) / (s * s * self.m + s * self.fv)
    }
}

fn loop_gain(c: &TransferFunction, p: Mover, omega: f64) -> Complex<f64> {
    let s = Complex::new(0.0, omega);
    c.eval(s) * p.response(s)
}

/// Crossover frequency [rad/s] by bisection on log |L| (|L| decreasing there).
fn crossover_on(c: &TransferFunction, p: Mover) -> f64 {
    let (mut lo, mut hi) = (0.01_f64, 1e5_f64);
    for _ in 0..200 {
        let mid = (lo * hi).sqrt();
        if loop_gain(c, p, mid).norm() > 1.0 {
            lo = mid
        } else {
            hi = mid
        }
    }
    (lo * hi).sqrt()
}

fn crossover(c: &TransferFunction) -> f64 {
    crossover_on(c, PAPER)
}

fn phase_margin_deg_on(c: &TransferFunction, p: Mover) -> f64 {
    let pm = 180.0 + loop_gain(c, p, crossover_on(c, p)).arg().to_degrees();
    if pm > 180.0 { pm - 360.0 } else { pm }
}

fn phase_margin_deg(c: &TransferFunction) -> f64 {
    phase_margin_deg_on(c, PAPER)
}

/// Continuous closed-loop poles of controller `c` on the mover (states: y, v, controller).
fn continuous_closed_loop_poles_on(c: &TransferFunction, p: Mover) -> Vec<Complex<f64>> {
    let k = StateSpace::from_tf(c);
    // Plant: y' = v, v' = (u - fv v)/m; u = Ck xk + Dk e, e = -y; xk' = Ak xk + Bk e.
    let mut a = DMatrix::zeros(5, 5);
    a[(0, 1)] = 1.0;
    a[(1, 1)] = -p.fv / p.m;
    a[(1, 0)] = -k.d / p.m;
    for j in 0..3 {
        a[(1, 2 + j)] = k.c[j] / p.m;
        a[(2 + j, 0)] = -k.b[j];
        for i in 0..3 {
            a[(2 + i, 2 + j)] = k.a[(i, j)];
        }
    }
    a.complex_eigenvalues().iter().cloned().collect()
}

fn continuous_closed_loop_poles(c: &TransferFunction) -> Vec<Complex<f64>> {
    continuous_closed_loop_poles_on(c, PAPER)
}

/// Poles of the sampled loop: the ZOH-discretized mover (states y, v) with the discrete
/// controller `k` (u[k] = Ck xk + Dk e[k], e = -y).
fn discrete_closed_loop_poles(k: &StateSpace, p: Mover, ts: f64) -> Vec<Complex<f64>> {
    let alpha = p.fv / p.m;
    let e = (-alpha * ts).exp();
    let ap = [[1.0, (1.0 - e) / alpha], [0.0, e]];
    let bp = [
        (ts - (1.0 - e) / alpha) / (alpha * p.m),
        (1.0 - e) / (alpha * p.m),
    ];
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
    let k = *FeedbackController::pid(TS).system();
    let poles = discrete_closed_loop_poles(&k, PAPER, TS);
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

/// `polymul` as the controller code had it before the settings existed.
fn old_polymul(a: &[f64], b: &[f64]) -> Vec<f64> {
    let mut out = vec![0.0; a.len() + b.len() - 1];
    for (i, x) in a.iter().enumerate() {
        for (j, y) in b.iter().enumerate() {
            out[i + j] += x * y;
        }
    }
    out
}

/// The series controller as it was built before the settings existed, its constants'
/// expressions written out (gain 6600, corners 5/6 Hz, 5/3 Hz, 15 Hz, 30 Hz).
fn old_series() -> TransferFunction {
    let w_integrator = 5.0 / 6.0 * TAU;
    let w_lead_zero = 5.0 / 3.0 * TAU;
    let w_lead_pole = 30.0 * PI;
    let w_low_pass = 60.0 * PI;
    let k = 6600.0 * w_lead_pole * w_low_pass / w_lead_zero;
    let num = old_polymul(
        &[k],
        &old_polymul(&[1.0, w_integrator], &[1.0, w_lead_zero]),
    );
    let den = old_polymul(
        &[1.0, 0.0],
        &old_polymul(&[1.0, w_lead_pole], &[1.0, w_low_pass]),
    );
    TransferFunction { num, den }
}

fn bits(sys: &StateSpace) -> Vec<u64> {
    sys.a
        .iter()
        .chain(sys.b.iter())
        .chain(sys.c.iter())
        .chain([sys.d].iter())
        .map(|x| x.to_bits())
        .collect()
}

#[test]
fn default_settings_are_the_old_controller_bit_for_bit() {
    assert_eq!(FeedbackSettings::default(), FeedbackSettings::PAPER);
    assert_eq!(FeedbackSettings::PAPER.gain, 6600.0);
    assert_eq!(FeedbackSettings::PAPER.bandwidth, 5.0);
    let old = old_series();
    let new = FeedbackSettings::default().series();
    let tf_bits = |tf: &TransferFunction| {
        tf.num
            .iter()
            .chain(&tf.den)
            .map(|x| x.to_bits())
            .collect::<Vec<_>>()
    };
    assert_eq!(tf_bits(&new), tf_bits(&old));
    assert_eq!(tf_bits(&feedback::series()), tf_bits(&old));

    let old_discrete = StateSpace::from_tf(&old).tustin(TS);
    let new_discrete = FeedbackController::new(&FeedbackSettings::default(), TS).unwrap();
    assert_eq!(bits(new_discrete.system()), bits(&old_discrete));
    assert_eq!(
        bits(FeedbackController::pid(TS).system()),
        bits(&old_discrete)
    );

    // A closed-loop run: every recorded signal, bit for bit.
    let run = |fb: FeedbackController| {
        let reference = Reference::new(BackAndForth::preset(Preset::Nominal, TS).positions(1));
        let n = reference.len() + 200;
        let plant = Plant::nominal(PlantParams::default()).unwrap();
        let t = ClosedLoop::new(plant, fb, NoFeedforward, reference).run(n);
        [t.y, t.e, t.u_fb, t.u]
            .concat()
            .iter()
            .map(|x| x.to_bits())
            .collect::<Vec<_>>()
    };
    let old_trace = run(FeedbackController::from_discrete(old_discrete));
    let new_trace = run(new_discrete);
    assert_eq!(old_trace.len(), 4 * (39_340 + 200));
    assert!(old_trace == new_trace, "closed-loop traces differ");
}

#[test]
fn gain_for_mass_gives_6566_for_the_papers_motor() {
    let g = gain_for_mass(M, 5.0);
    assert!((g - 6566.58).abs() < 0.01, "{g}");
    assert_eq!(g.floor(), 6566.0);
    let s = FeedbackSettings::for_mass(8.0, 5.0).unwrap();
    assert!((s.gain - 2631.89).abs() < 0.01, "{}", s.gain);
    assert_eq!(s.bandwidth, 5.0);
    // Quadratic in the bandwidth, linear in the mass.
    let ratio = gain_for_mass(3.0, 20.0) / gain_for_mass(1.0, 5.0);
    assert!((ratio - 48.0).abs() < 1e-12, "{ratio}");
    assert!(FeedbackSettings::for_mass(0.0, 5.0).is_err());
    assert!(FeedbackSettings::for_mass(8.0, f64::NAN).is_err());
}

/// Movers of several masses, each with the paper's ratio of viscous friction to inertia
/// at its crossover (`fv / (m wc)`), controlled with gain_for_mass at several bandwidths.
fn movers() -> Vec<(Mover, f64)> {
    let mut out = Vec::new();
    for m in [0.5, 2.0, 8.0, 19.96, 60.0, 400.0] {
        for fb in [0.5, 2.0, 5.0, 20.0, 80.0] {
            let fv = FV / (M * 5.0) * m * fb;
            out.push((Mover { m, fv }, fb));
        }
    }
    out
}

#[test]
fn gain_for_mass_puts_the_crossover_at_the_bandwidth_with_the_same_margin() {
    let paper_pm = phase_margin_deg(&feedback::series());
    for (p, fb) in movers() {
        let c = FeedbackSettings::for_mass(p.m, fb).unwrap().series();
        let fc = crossover_on(&c, p) / TAU;
        let pm = phase_margin_deg_on(&c, p);
        assert!(
            (fc / fb - 1.0).abs() < 0.02,
            "m {} fb {fb}: crossover {fc} Hz",
            p.m
        );
        assert!(
            (pm - 38.0).abs() < 1.5,
            "m {} fb {fb}: phase margin {pm} deg",
            p.m
        );
        assert!(
            (pm - paper_pm).abs() < 0.5,
            "m {} fb {fb}: {pm} vs {paper_pm}",
            p.m
        );
        let poles = continuous_closed_loop_poles_on(&c, p);
        assert!(
            poles.iter().all(|z| z.re < 0.0),
            "m {} fb {fb}: {poles:?}",
            p.m
        );
        // Sampled at ts = 1e-4 s, Tustin: stable too.
        let k = *FeedbackController::new(&FeedbackSettings::for_mass(p.m, fb).unwrap(), TS)
            .unwrap()
            .system();
        let largest = discrete_closed_loop_poles(&k, p, TS)
            .iter()
            .map(|z| z.norm())
            .fold(0.0, f64::max);
        assert!(largest < 1.0, "m {} fb {fb}: discrete pole {largest}", p.m);
    }
}

#[test]
fn for_a_pure_mass_the_rule_is_exact_and_the_margin_is_that_of_the_shape() {
    // At wc the integrator's |1 + wi/(j wc)| = sqrt(1 + 1/36) and the low-pass's
    // 1/|1 + j wc/wl| = 1/sqrt(1 + 1/36) cancel, so |L(j wc)| = 1 exactly; viscous
    // friction adds phase (the paper's motor: 38 instead of 34 degrees).
    for (m, fb) in [(8.0, 5.0), (19.96, 5.0), (1.0, 40.0), (300.0, 0.7)] {
        let p = Mover { m, fv: 0.0 };
        let c = FeedbackSettings::for_mass(m, fb).unwrap().series();
        let fc = crossover_on(&c, p) / TAU;
        let pm = phase_margin_deg_on(&c, p);
        assert!(
            (fc / fb - 1.0).abs() < 1e-9,
            "{m} kg at {fb} Hz: crossover {fc} Hz"
        );
        assert!(
            (pm - 34.21).abs() < 0.01,
            "{m} kg at {fb} Hz: margin {pm} deg"
        );
    }
}

#[test]
fn tustin_keeps_the_shape_up_to_twice_the_bandwidth_at_the_highest_allowed_bandwidth() {
    for (fb, bound) in [(0.5, 1e-7), (5.0, 1e-5), (20.0, 1e-4), (83.0, 1e-3)] {
        let s = FeedbackSettings {
            gain: 1e4,
            bandwidth: fb,
        };
        let c = s.series();
        let d = *FeedbackController::new(&s, TS).unwrap().system();
        let mut worst: f64 = 0.0;
        for i in 0..=400 {
            let f = fb * 0.001 * (2000.0_f64).powf(f64::from(i) / 400.0); // fb/1000 .. 2 fb
            let w = TAU * f;
            let cont = c.eval(Complex::new(0.0, w));
            worst = worst.max(((d.discrete_response(w, TS) - cont) / cont).norm());
        }
        assert!(
            worst < bound,
            "fb {fb} Hz: worst relative difference {worst:e}"
        );
    }
}

#[test]
fn bad_settings_are_refused_naming_the_parameter() {
    let err = |gain: f64, bandwidth: f64, ts: f64| {
        FeedbackController::new(&FeedbackSettings { gain, bandwidth }, ts)
            .unwrap_err()
            .to_string()
    };
    for g in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert_eq!(
            err(g, 5.0, TS),
            format!("invalid parameter `fb_gain` = {g}: must be finite and > 0")
        );
    }
    for b in [0.0, -5.0, f64::NAN, f64::NEG_INFINITY] {
        assert_eq!(
            err(6600.0, b, TS),
            format!("invalid parameter `fb_bandwidth` = {b}: must be finite and > 0")
        );
    }
    assert_eq!(
        err(6600.0, 5.0, 0.0),
        "invalid parameter `ts` = 0: must be finite and > 0"
    );
    // The limit 1/(120 ts): 83.3 Hz at 1e-4 s, 8.3 Hz at 1e-3 s.
    assert!(
        FeedbackController::new(
            &FeedbackSettings {
                gain: 1.0,
                bandwidth: 83.3
            },
            TS
        )
        .is_ok()
    );
    let e = err(6600.0, 83.4, TS);
    assert!(
        e.starts_with(
            "invalid parameter `fb_bandwidth` = 83.4: must be at most 83.33 Hz for ts = 0.0001 s"
        ),
        "{e}"
    );
    assert!(
        e.contains("below a tenth of the Nyquist frequency 0.5/ts"),
        "{e}"
    );
    let e = err(6600.0, 8.4, 1e-3);
    assert!(
        e.starts_with("invalid parameter `fb_bandwidth` = 8.4: must be at most 8.333 Hz"),
        "{e}"
    );
    assert!(FeedbackController::new(&FeedbackSettings::PAPER, 1e-3).is_ok());
}
