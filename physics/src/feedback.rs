//! The PID feedback controller of eq:Feedback, corrected, discretized by Tustin.
//!
//! # Deviation from the paper
//! Printed, eq:Feedback reads
//! `C(s) = 6600*((s + 5/6*2pi)/s + (s + 5/3*2pi)/(s + 30pi)) * 1/(s + 60pi)`.
//! On the plant `1/(m s^2 + fv s)` that loop is unstable (closed-loop poles near
//! `+0.29 +/- 1.84j` rad/s; see [`PRINTED`] and the tests). Its corner frequencies are
//! those of the standard loop-shaping PID for a 5 Hz bandwidth (integrator zero at
//! fbw/6, lead zero at fbw/3, lead pole at 3 fbw, low-pass at 6 fbw, gain
//! `6600 ~ m*wc^2/3`), so the intended controller is the series form with unit-DC-gain
//! lead and low-pass ([`SERIES`]): about 5 Hz crossover, 38 degrees phase margin.

use nalgebra::{Complex, SMatrix, SVector};
use serde::{Deserialize, Serialize};

/// Gain of eq:Feedback.
pub const GAIN: f64 = 6600.0;
/// Integrator zero [rad/s]: 5/6 Hz.
pub const W_INTEGRATOR: f64 = 5.0 / 6.0 * std::f64::consts::TAU;
/// Lead zero [rad/s]: 5/3 Hz.
pub const W_LEAD_ZERO: f64 = 5.0 / 3.0 * std::f64::consts::TAU;
/// Lead pole [rad/s]: 15 Hz.
pub const W_LEAD_POLE: f64 = 30.0 * std::f64::consts::PI;
/// Low-pass pole [rad/s]: 30 Hz.
pub const W_LOW_PASS: f64 = 60.0 * std::f64::consts::PI;

/// A proper rational transfer function, coefficients in descending powers of `s`
/// (`den` monic, `num` of lower degree).
#[derive(Debug, Clone, PartialEq)]
pub struct TransferFunction {
    /// Numerator coefficients, highest power first.
    pub num: Vec<f64>,
    /// Denominator coefficients, highest power first.
    pub den: Vec<f64>,
}

impl TransferFunction {
    /// Value at the complex frequency `s`.
    pub fn eval(&self, s: Complex<f64>) -> Complex<f64> {
        polyval(&self.num, s) / polyval(&self.den, s)
    }
}

fn polyval(c: &[f64], s: Complex<f64>) -> Complex<f64> {
    c.iter().fold(Complex::new(0.0, 0.0), |acc, &k| acc * s + k)
}

fn polymul(a: &[f64], b: &[f64]) -> Vec<f64> {
    let mut out = vec![0.0; a.len() + b.len() - 1];
    for (i, x) in a.iter().enumerate() {
        for (j, y) in b.iter().enumerate() {
            out[i + j] += x * y;
        }
    }
    out
}

/// The corrected, series form (the controller this project uses):
/// `6600 * (s + wi)/s * (s/wz + 1)/(s/wp + 1) * 1/(s/wl + 1)`.
pub fn series() -> TransferFunction {
    let k = GAIN * W_LEAD_POLE * W_LOW_PASS / W_LEAD_ZERO;
    let num = polymul(&[k], &polymul(&[1.0, W_INTEGRATOR], &[1.0, W_LEAD_ZERO]));
    let den = polymul(
        &[1.0, 0.0],
        &polymul(&[1.0, W_LEAD_POLE], &[1.0, W_LOW_PASS]),
    );
    TransferFunction { num, den }
}

/// eq:Feedback as printed: `6600*((s+wi)/s + (s+wz)/(s+wp)) / (s+wl)`. Unstable in
/// the loop; kept to document and test the deviation.
pub fn printed() -> TransferFunction {
    let parallel = {
        let a = polymul(&[1.0, W_INTEGRATOR], &[1.0, W_LEAD_POLE]);
        let b = polymul(&[1.0, 0.0], &[1.0, W_LEAD_ZERO]);
        a.iter()
            .zip(&b)
            .map(|(x, y)| GAIN * (x + y))
            .collect::<Vec<_>>()
    };
    let den = polymul(
        &[1.0, 0.0],
        &polymul(&[1.0, W_LEAD_POLE], &[1.0, W_LOW_PASS]),
    );
    TransferFunction { num: parallel, den }
}

/// The two forms, for documentation: [`SERIES`] is what the project runs.
pub const SERIES: &str = "6600*(s+5/6*2pi)/s*(s/(5/3*2pi)+1)/(s/(30pi)+1)/(s/(60pi)+1)";
/// eq:Feedback as printed in the paper.
pub const PRINTED: &str = "6600*((s+5/6*2pi)/s+(s+5/3*2pi)/(s+30pi))/(s+60pi)";

/// Order of the feedback controller.
pub const ORDER: usize = 3;
type Mat = SMatrix<f64, ORDER, ORDER>;
type Vector = SVector<f64, ORDER>;

/// A single-input single-output state-space system of order 3:
/// `x' = A x + B e`, `u = C x + D e` (continuous) or `x[k+1] = ...` (discrete).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StateSpace {
    /// State matrix.
    pub a: Mat,
    /// Input vector.
    pub b: Vector,
    /// Output vector (as a column).
    pub c: Vector,
    /// Direct feedthrough.
    pub d: f64,
}

impl StateSpace {
    /// Controllable canonical form of a strictly proper third-order transfer function.
    pub fn from_tf(tf: &TransferFunction) -> Self {
        assert_eq!(tf.den.len(), ORDER + 1, "third-order denominator expected");
        assert!(
            tf.num.len() <= ORDER,
            "strictly proper transfer function expected"
        );
        let lead = tf.den[0];
        let den: Vec<f64> = tf.den.iter().map(|x| x / lead).collect();
        let mut num = vec![0.0; ORDER - tf.num.len()];
        num.extend(tf.num.iter().map(|x| x / lead));
        // States x1..x3 with x1' = x2, x2' = x3, x3' = -a0 x1 - a1 x2 - a2 x3 + e.
        let mut a = Mat::zeros();
        a[(0, 1)] = 1.0;
        a[(1, 2)] = 1.0;
        a[(2, 0)] = -den[3];
        a[(2, 1)] = -den[2];
        a[(2, 2)] = -den[1];
        let b = Vector::new(0.0, 0.0, 1.0);
        let c = Vector::new(num[2], num[1], num[0]);
        Self { a, b, c, d: 0.0 }
    }

    /// Tustin (bilinear) discretization with sample time `ts`:
    /// with `M = (I - A ts/2)^-1`: `Ad = M (I + A ts/2)`, `Bd = M B ts`,
    /// `Cd = C M`, `Dd = D + C M B ts/2`.
    pub fn tustin(&self, ts: f64) -> Self {
        let i = Mat::identity();
        let m = (i - self.a * (ts / 2.0))
            .try_inverse()
            .expect("I - A Ts/2 is regular for a stable or integrating A");
        let cm = (self.c.transpose() * m).transpose();
        Self {
            a: m * (i + self.a * (ts / 2.0)),
            b: m * self.b * ts,
            c: cm,
            d: self.d + (self.c.transpose() * m * self.b)[(0, 0)] * ts / 2.0,
        }
    }

    /// Frequency response of the discrete system at `omega` [rad/s] for sample time `ts`.
    pub fn discrete_response(&self, omega: f64, ts: f64) -> Complex<f64> {
        let z = Complex::from_polar(1.0, omega * ts);
        self.response_at(z)
    }

    /// `C (zI - A)^-1 B + D` at a complex `z` (or `s` for a continuous system).
    pub fn response_at(&self, z: Complex<f64>) -> Complex<f64> {
        let a = self.a.map(|x| Complex::new(x, 0.0));
        let zi = SMatrix::<Complex<f64>, ORDER, ORDER>::identity() * z;
        let inv = (zi - a).try_inverse().expect("z is not an eigenvalue");
        let b = self.b.map(|x| Complex::new(x, 0.0));
        let c = self.c.map(|x| Complex::new(x, 0.0));
        (c.transpose() * inv * b)[(0, 0)] + self.d
    }
}

/// The discrete feedback controller with its own state: `u_fb = Cd x + Dd e`, then
/// `x <- Ad x + Bd e`. Direct feedthrough `Dd != 0`: `u_fb[k]` uses `e[k]`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FeedbackController {
    sys: StateSpace,
    x: Vector,
}

impl FeedbackController {
    /// The corrected series PID of eq:Feedback discretized with `ts`.
    pub fn pid(ts: f64) -> Self {
        Self::from_discrete(StateSpace::from_tf(&series()).tustin(ts))
    }

    /// A controller from a discrete state-space system, state zero.
    pub fn from_discrete(sys: StateSpace) -> Self {
        Self {
            sys,
            x: Vector::zeros(),
        }
    }

    /// The discrete system.
    pub fn system(&self) -> &StateSpace {
        &self.sys
    }

    /// Controller output for the error `e` at this sample, without advancing.
    #[inline]
    pub fn output(&self, e: f64) -> f64 {
        self.sys.c.dot(&self.x) + self.sys.d * e
    }

    /// Advances the state with the error `e` of this sample.
    #[inline]
    pub fn advance(&mut self, e: f64) {
        self.x = self.sys.a * self.x + self.sys.b * e;
    }

    /// Controller output for the error `e` at this sample; advances the state.
    #[inline]
    pub fn step(&mut self, e: f64) -> f64 {
        let u = self.output(e);
        self.advance(e);
        u
    }

    /// The controller state (for saving and restoring).
    pub fn state(&self) -> [f64; ORDER] {
        self.x.into()
    }

    /// Restores a state saved by [`Self::state`].
    pub fn set_state(&mut self, x: [f64; ORDER]) {
        self.x = Vector::from(x);
    }

    /// Zero state.
    pub fn reset(&mut self) {
        self.x = Vector::zeros();
    }
}
