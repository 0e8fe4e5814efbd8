//! The PID feedback controller of eq. (3), corrected, discretized by Tustin, for
//! any mover: parameterised by a gain and a bandwidth.
//!
//! # Deviation from the paper
//! Printed, eq. (3) reads
//! `C(s) = 6600*((s + 5/6*2pi)/s + (s + 5/3*2pi)/(s + 30pi)) * 1/(s + 60pi)`.
//! On the plant `1/(m s^2 + fv s)` that loop is unstable (closed-loop poles near
//! `+0.29 +/- 1.84j` rad/s; see [`PRINTED`] and the tests). Its corner frequencies are
//! those of the standard loop-shaping PID for a 5 Hz bandwidth (integrator zero at
//! fb/6, lead zero at fb/3, lead pole at 3 fb, low-pass at 6 fb, gain
//! `6600 ~ m*wc^2/3`), so the intended controller is the series form with unit-DC-gain
//! lead and low-pass ([`SERIES`]): about 5 Hz crossover, 38 degrees phase margin.
//!
//! # Any mover
//! [`FeedbackSettings`] holds the gain \[N/m\] and the bandwidth `fb` \[Hz\]; the corner
//! frequencies follow the same rule from `fb`, so the controller has the same shape
//! at every bandwidth. For a mass `m`, [`gain_for_mass`] puts the
//! crossover at `fb`: at `wc = 2 pi fb`, the geometric mean of the lead's zero and pole,
//! the lead's magnitude is `sqrt(3 fb / (fb/3)) = 3` and the integrator's
//! `sqrt(1 + 1/36)` cancels the low-pass's `1/sqrt(1 + 1/36)`, so `|L(j wc)| = 1` on a
//! pure mass asks for exactly `K * 3 / (m wc^2) = 1`. That rule gives 6566 N/m for the
//! paper's 19.96 kg at 5 Hz; the paper's 6600 is it rounded. The phase margin is the
//! shape's 34.2 degrees on a pure mass, plus what viscous friction adds (38 degrees at
//! the paper's `fv / (m wc) = 0.066`).
//! [`FeedbackSettings::PAPER`] (6600 N/m, 5 Hz) is today's controller bit for bit.

use std::f64::consts::TAU;

use nalgebra::{Complex, SMatrix, SVector};
use serde::{Deserialize, Serialize};

use crate::error::{ParameterError, positive};

/// Gain of eq. (3) [N/m].
pub const GAIN: f64 = 6600.0;
/// Bandwidth the corner frequencies of eq. (3) are placed for \[Hz\].
pub const BANDWIDTH: f64 = 5.0;

/// The low-pass corner `6 fb` may be at most this fraction of the Nyquist frequency
/// `0.5/ts`. Tustin maps an analog frequency `w` to `(2/ts) atan(w ts/2)`: at a tenth of
/// the Nyquist frequency that warps the corner by 0.8 %, so the discrete controller keeps
/// the analog loop shape (at the limit its response is within 0.07 % of the analog one
/// up to twice the bandwidth; see the tests). The limit is then `fb <= 1/(120 ts)`:
/// 83 Hz at `ts = 1e-4 s`, where the half-sample delay of the held force,
/// `wc ts / 2 = pi/120`, takes 1.5 degrees of phase margin at the crossover.
pub const MAX_LOW_PASS_IN_NYQUIST: f64 = 0.1;

/// The gain \[N/m\] that puts the crossover of the loop on a mass `m` \[kg\] at `fb` \[Hz\]:
/// `m (2 pi fb)^2 / 3` (6566 for 19.96 kg at 5 Hz; see the module docs for the 3).
pub fn gain_for_mass(m: f64, fb: f64) -> f64 {
    let wc = TAU * fb;
    m * wc * wc / 3.0
}

/// Corner frequencies of the series PID [rad/s].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Corners {
    /// Integrator zero, `fb/6`.
    pub integrator: f64,
    /// Lead zero, `fb/3`.
    pub lead_zero: f64,
    /// Lead pole, `3 fb`.
    pub lead_pole: f64,
    /// Low-pass pole, `6 fb`.
    pub low_pass: f64,
}

/// Gain and bandwidth of the feedback controller.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FeedbackSettings {
    /// Gain `K` [N/m] (the controller FMU's `fb_gain`).
    pub gain: f64,
    /// Bandwidth `fb` \[Hz\] the corner frequencies are placed for (`fb_bandwidth`).
    pub bandwidth: f64,
}

impl Default for FeedbackSettings {
    fn default() -> Self {
        Self::PAPER
    }
}

impl FeedbackSettings {
    /// The paper's controller: 6600 N/m, 5 Hz.
    pub const PAPER: Self = Self {
        gain: GAIN,
        bandwidth: BANDWIDTH,
    };

    /// The gain of [`gain_for_mass`] for a mover of `mass` \[kg\] at `bandwidth` \[Hz\].
    pub fn for_mass(mass: f64, bandwidth: f64) -> Result<Self, ParameterError> {
        positive("mass", mass)?;
        positive("fb_bandwidth", bandwidth)?;
        Ok(Self {
            gain: gain_for_mass(mass, bandwidth),
            bandwidth,
        })
    }

    /// Checks gain and bandwidth (finite, > 0) and that the bandwidth suits the sample
    /// time `ts` ([`MAX_LOW_PASS_IN_NYQUIST`]); errors name the controller FMU's
    /// parameters (`fb_gain`, `fb_bandwidth`, `ts`).
    pub fn validate(&self, ts: f64) -> Result<(), ParameterError> {
        positive("fb_gain", self.gain)?;
        positive("fb_bandwidth", self.bandwidth)?;
        positive("ts", ts)?;
        let limit = MAX_LOW_PASS_IN_NYQUIST * 0.5 / ts / 6.0;
        if !(self.bandwidth <= limit) {
            // Four significant digits: 83.33 Hz at ts = 1e-4 s.
            let digits = (3 - limit.log10().floor() as i32).max(0) as usize;
            return Err(ParameterError::new(
                "fb_bandwidth",
                self.bandwidth,
                format!(
                    "must be at most {limit:.digits$} Hz for ts = {ts} s: the low-pass corner 6*fb_bandwidth \
                     must stay below a tenth of the Nyquist frequency 0.5/ts, where the Tustin \
                     discretization keeps the controller's shape"
                ),
            ));
        }
        Ok(())
    }

    /// The corner frequencies of the loop-shaping rule (in Hz times 2 pi).
    pub fn corners(&self) -> Corners {
        let fb = self.bandwidth;
        Corners {
            integrator: fb / 6.0 * TAU,
            lead_zero: fb / 3.0 * TAU,
            lead_pole: 3.0 * fb * TAU,
            low_pass: 6.0 * fb * TAU,
        }
    }

    /// The series form `K (s + wi)/s * (s/wz + 1)/(s/wp + 1) * 1/(s/wl + 1)`.
    pub fn series(&self) -> TransferFunction {
        let w = self.corners();
        let k = self.gain * w.lead_pole * w.low_pass / w.lead_zero;
        let num = polymul(&[k], &polymul(&[1.0, w.integrator], &[1.0, w.lead_zero]));
        let den = polymul(
            &[1.0, 0.0],
            &polymul(&[1.0, w.lead_pole], &[1.0, w.low_pass]),
        );
        TransferFunction { num, den }
    }
}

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

/// The corrected, series form of the paper's controller (the one this project uses by
/// default): `6600 * (s + wi)/s * (s/wz + 1)/(s/wp + 1) * 1/(s/wl + 1)`.
pub fn series() -> TransferFunction {
    FeedbackSettings::PAPER.series()
}

/// eq. (3) as printed: `6600*((s+wi)/s + (s+wz)/(s+wp)) / (s+wl)`. Unstable in
/// the loop; kept to document and test the deviation.
pub fn printed() -> TransferFunction {
    let w = FeedbackSettings::PAPER.corners();
    let parallel = {
        let a = polymul(&[1.0, w.integrator], &[1.0, w.lead_pole]);
        let b = polymul(&[1.0, 0.0], &[1.0, w.lead_zero]);
        a.iter()
            .zip(&b)
            .map(|(x, y)| GAIN * (x + y))
            .collect::<Vec<_>>()
    };
    let den = polymul(
        &[1.0, 0.0],
        &polymul(&[1.0, w.lead_pole], &[1.0, w.low_pass]),
    );
    TransferFunction { num: parallel, den }
}

/// The two forms, for documentation: [`SERIES`] is what the project runs.
pub const SERIES: &str = "6600*(s+5/6*2pi)/s*(s/(5/3*2pi)+1)/(s/(30pi)+1)/(s/(60pi)+1)";
/// eq. (3) as printed in the paper.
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
    /// The corrected series PID of eq. (3) (6600 N/m, 5 Hz) discretized with `ts`.
    /// Not validated, as before settings existed; [`Self::new`] checks.
    pub fn pid(ts: f64) -> Self {
        Self::discretized(&FeedbackSettings::PAPER, ts)
    }

    /// The series PID with `settings` discretized with `ts`, after
    /// [`FeedbackSettings::validate`].
    pub fn new(settings: &FeedbackSettings, ts: f64) -> Result<Self, ParameterError> {
        settings.validate(ts)?;
        Ok(Self::discretized(settings, ts))
    }

    fn discretized(settings: &FeedbackSettings, ts: f64) -> Self {
        Self::from_discrete(StateSpace::from_tf(&settings.series()).tustin(ts))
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
