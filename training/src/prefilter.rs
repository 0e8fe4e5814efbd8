//! A zero-phase low-pass filter of the measured position, applied to the identification
//! data before the regressors are built (docs/measurement.md).
//!
//! The velocity and acceleration regressors are differences of `y`: the acceleration is
//! a second difference over `Ts^2`, so an encoder count of `Q` at `Ts = 1e-4 s` is `Q/Ts^2`
//! of acceleration per count (1 nm: 0.1 m/s^2; 100 nm: 10 m/s^2, against the nominal
//! reference's 16 m/s^2 in the regressor). That noise is white up to the Nyquist frequency
//! while the motion lives below a few tens of hertz; a low-pass filter run forward and
//! backward removes it without delaying the motion (zero phase), which a causal filter
//! would not: a lag between `y` and `u` biases every parameter.
//!
//! The same filter is applied to `u` ([`ZeroPhaseLowPass::apply`]): the models relate
//! `u(t)` and `u(t-1)` to differences of `y` sample by sample, and the dither's steps in `u`
//! show in the second difference of `y` at the same sample. Filtering `y` alone smears
//! them in `y` but not in `u`, and PGNN-II, which predicts `u(t)` from `u(t-1)`, then fits a
//! physics layer far from the physics (docs/measurement.md); filtering both keeps every
//! linear relation between them.
//!
//! The filter is a Butterworth low-pass of even order, designed by the bilinear transform
//! with pre-warping as a cascade of biquads, run forward and backward as
//! `scipy.signal.sosfiltfilt` runs it (odd extension of `3 (2 sections + 1)` samples at
//! both ends, each pass started in the steady state of its first value), so that the
//! result can be checked against scipy (tests/test_measurement.py).

use pgnn_models::{FeedforwardModel, PrefilterRecord};
use pgnn_physics::identification::IoData;

/// A second-order section `(b0 + b1 z^-1 + b2 z^-2) / (1 + a1 z^-1 + a2 z^-2)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Biquad {
    /// Numerator `b0, b1, b2`.
    pub b: [f64; 3],
    /// Denominator `a1, a2` (`a0 = 1`).
    pub a: [f64; 2],
}

impl Biquad {
    /// The steady state of the transposed direct form II for a constant input 1, and the
    /// section's gain at DC.
    fn steady_state(&self) -> ([f64; 2], f64) {
        let [b0, b1, b2] = self.b;
        let [a1, a2] = self.a;
        let g = (b0 + b1 + b2) / (1.0 + a1 + a2);
        ([g - b0, b2 - a2 * g], g)
    }
}

/// Why a filter cannot be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FilterError {
    /// The cutoff is not below the Nyquist frequency, or not a positive number.
    #[error(
        "the filter cutoff {cutoff} Hz must be a number > 0 and below the Nyquist frequency {nyquist} Hz of the data"
    )]
    Cutoff {
        /// The cutoff \[Hz\].
        cutoff: f64,
        /// Half the sample rate \[Hz\].
        nyquist: f64,
    },
    /// The order is odd or zero.
    #[error("the filter order {0} must be even and at least 2")]
    Order(u32),
}

/// A Butterworth low-pass filter, run forward and backward.
#[derive(Debug, Clone, PartialEq)]
pub struct ZeroPhaseLowPass {
    /// Cutoff \[Hz\] (-3 dB of one pass; -6 dB forward and backward).
    pub cutoff: f64,
    /// Order of one pass (even).
    pub order: u32,
    /// The sections of one pass.
    pub sections: Vec<Biquad>,
}

/// The default order of one pass: 4, i.e. 8 forward and backward (-160 dB per decade).
pub const DEFAULT_ORDER: u32 = 4;

impl ZeroPhaseLowPass {
    /// The Butterworth low-pass of `order` (even) at `cutoff` Hz for samples `ts` s apart.
    pub fn butterworth(order: u32, cutoff: f64, ts: f64) -> Result<Self, FilterError> {
        let nyquist = 0.5 / ts;
        if !(cutoff > 0.0 && cutoff < nyquist && cutoff.is_finite()) {
            return Err(FilterError::Cutoff { cutoff, nyquist });
        }
        if order == 0 || !order.is_multiple_of(2) {
            return Err(FilterError::Order(order));
        }
        // Pre-warped analog cutoff of the bilinear transform, in units of 2/Ts.
        let k = (std::f64::consts::PI * cutoff * ts).tan();
        let n = f64::from(order);
        let sections = (1..=order / 2)
            .map(|i| {
                // The pole pair at angle (2i - 1) pi / (2n) from the negative real axis.
                let zeta = ((2.0 * f64::from(i) - 1.0) * std::f64::consts::PI / (2.0 * n)).cos();
                let norm = 1.0 / (1.0 + 2.0 * zeta * k + k * k);
                let b0 = k * k * norm;
                Biquad {
                    b: [b0, 2.0 * b0, b0],
                    a: [
                        2.0 * (k * k - 1.0) * norm,
                        (1.0 - 2.0 * zeta * k + k * k) * norm,
                    ],
                }
            })
            .collect();
        Ok(Self {
            cutoff,
            order,
            sections,
        })
    }

    /// Samples of the odd extension at each end (scipy's `sosfiltfilt` default).
    pub fn padding(&self) -> usize {
        3 * (2 * self.sections.len() + 1)
    }

    /// One causal pass over `x`, started in the steady state of `x0`.
    fn pass(&self, x: &mut [f64], x0: f64) {
        let mut scale = x0;
        for s in &self.sections {
            let ([z1, z2], g) = s.steady_state();
            let (mut z1, mut z2) = (z1 * scale, z2 * scale);
            let [b0, b1, b2] = s.b;
            let [a1, a2] = s.a;
            for v in x.iter_mut() {
                let u = *v;
                let y = b0 * u + z1;
                z1 = b1 * u - a1 * y + z2;
                z2 = b2 * u - a2 * y;
                *v = y;
            }
            scale *= g;
        }
    }

    /// `x` filtered forward and backward (zero phase); `x` itself when it is too short
    /// for the extension (as scipy, which refuses such input, would not filter it).
    pub fn filtfilt(&self, x: &[f64]) -> Vec<f64> {
        let pad = self.padding();
        let n = x.len();
        if n <= pad {
            return x.to_vec();
        }
        let mut ext = Vec::with_capacity(n + 2 * pad);
        ext.extend((1..=pad).rev().map(|i| 2.0 * x[0] - x[i]));
        ext.extend_from_slice(x);
        ext.extend((1..=pad).map(|i| 2.0 * x[n - 1] - x[n - 1 - i]));
        let x0 = ext[0];
        self.pass(&mut ext, x0);
        ext.reverse();
        let y0 = ext[0];
        self.pass(&mut ext, y0);
        ext.reverse();
        ext[pad..pad + n].to_vec()
    }

    /// The data with `u` and `y` filtered (the sample time as it was).
    pub fn apply(&self, data: &IoData) -> IoData {
        IoData {
            ts: data.ts,
            u: self.filtfilt(&data.u),
            y: self.filtfilt(&data.y),
        }
    }

    /// The filter as the model file records it, with the reason it was applied.
    pub fn record(&self, rule: String) -> PrefilterRecord {
        PrefilterRecord {
            method: METHOD.into(),
            order: self.order,
            cutoff_hz: self.cutoff,
            rule,
        }
    }
}

/// The method's name in the model file.
pub const METHOD: &str = "butterworth low-pass of u and y, forward and backward";

/// The cutoff of the automatic rule \[Hz\] (at most a fifth of the sample rate).
pub const AUTO_CUTOFF: f64 = 1000.0;

/// The position noise above which the automatic rule filters \[m\]: about 40 times the
/// [`position_noise`] of exact data (the paper's motor: 9e-14 m; Motor8 under 20 Hz
/// feedback: 2.7e-12 m), a third of a 1 nm encoder's `Q / sqrt(12)` (2.9e-10 m).
pub const AUTO_NOISE_THRESHOLD: f64 = 1e-10;

/// How `pgnn train` prefilters the data.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Prefilter {
    /// Filter at [`AUTO_CUTOFF`] when the data's [`position_noise`] exceeds
    /// [`AUTO_NOISE_THRESHOLD`] (an encoder's counts or noise), else not at all.
    Auto,
    /// Never.
    None,
    /// Always, at this cutoff \[Hz\].
    Cutoff(f64),
}

impl Prefilter {
    /// `auto`, `none`, or a cutoff in Hz.
    pub fn parse(text: &str) -> Result<Self, String> {
        match text.trim() {
            "auto" => Ok(Self::Auto),
            "none" => Ok(Self::None),
            t => match t.parse::<f64>() {
                Ok(hz) if hz > 0.0 && hz.is_finite() => Ok(Self::Cutoff(hz)),
                _ => Err(format!(
                    "`{text}` is no prefilter: expected auto, none, or a cutoff in Hz (a number > 0)"
                )),
            },
        }
    }

    /// The filter for `data` and why, `None` for none.
    pub fn choose(&self, data: &IoData) -> Result<Option<(ZeroPhaseLowPass, String)>, FilterError> {
        match *self {
            Self::None => Ok(None),
            Self::Cutoff(hz) => Ok(Some((
                ZeroPhaseLowPass::butterworth(DEFAULT_ORDER, hz, data.ts)?,
                "set (--prefilter)".into(),
            ))),
            Self::Auto => {
                let noise = position_noise(&data.y);
                if !(noise > AUTO_NOISE_THRESHOLD) {
                    return Ok(None);
                }
                let cutoff = AUTO_CUTOFF.min(0.2 / data.ts);
                let f = ZeroPhaseLowPass::butterworth(DEFAULT_ORDER, cutoff, data.ts)?;
                Ok(Some((
                    f,
                    format!(
                        "auto: estimated position noise {noise:.2e} m above {AUTO_NOISE_THRESHOLD:e} m"
                    ),
                )))
            }
        }
    }
}

/// An estimate of the position noise of the data \[m\]: the robust standard deviation of
/// the fourth difference `y(t+2) - 4 y(t+1) + 6 y(t) - 4 y(t-1) + y(t-2)` (1.4826 times its
/// median absolute value) over `sqrt(70)`, the fourth difference's gain for white noise.
/// Of a motion sampled at 10 kHz the fourth difference is `snap Ts^4`, of order 1e-11 m
/// for the paper's motor and for Motor8 under its 20 Hz feedback; an encoder count `Q`
/// shows as noise of about `Q / sqrt(12)` while the mover crosses counts.
pub fn position_noise(y: &[f64]) -> f64 {
    if y.len() < 5 {
        return 0.0;
    }
    let mut d: Vec<f64> = y
        .windows(5)
        .map(|w| (w[4] - 4.0 * w[3] + 6.0 * w[2] - 4.0 * w[1] + w[0]).abs())
        .collect();
    let mid = d.len() / 2;
    let (_, median, _) = d.select_nth_unstable_by(mid, f64::total_cmp);
    1.4826 * *median / 70f64.sqrt()
}

/// The data a training runs on (`pgnn train`'s and the Python package's): `data` through the filter `prefilter` chooses, with
/// what the model file records of it (`None` for data used as they are).
pub fn prefiltered(
    data: IoData,
    prefilter: &Prefilter,
) -> Result<(IoData, Option<(ZeroPhaseLowPass, String)>), String> {
    let chosen = prefilter.choose(&data).map_err(|e| e.to_string())?;
    let data = match &chosen {
        Some((f, _)) => f.apply(&data),
        None => data,
    };
    Ok((data, chosen))
}

/// Records in the model file the filter its data went through, and the hash of the data
/// as read (not as filtered), so that the file names the data it came from.
pub fn record_prefilter(
    model: &mut FeedforwardModel,
    chosen: &Option<(ZeroPhaseLowPass, String)>,
    raw_hash: &str,
) {
    if let (Some(learned), Some((f, rule))) = (model.learned_mut(), chosen) {
        learned.training.prefilter = Some(f.record(rule.clone()));
        learned.training.data_hash = raw_hash.to_owned();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unit_gain_at_dc_and_a_constant_stays_constant() {
        let f = ZeroPhaseLowPass::butterworth(4, 200.0, 1e-4).unwrap();
        let prod: f64 = f.sections.iter().map(|s| s.steady_state().1).product();
        assert!((prod - 1.0).abs() < 1e-12, "{prod}");
        let y = f.filtfilt(&[0.01; 500]);
        assert!(y.iter().all(|v| (v - 0.01).abs() < 1e-15), "{:?}", &y[..3]);
        // A ramp is kept away from the ends (zero phase: no delay).
        let r: Vec<f64> = (0..2000).map(|k| 1e-5 * k as f64).collect();
        let fr = f.filtfilt(&r);
        assert!((500..1500).all(|k| (r[k] - fr[k]).abs() < 1e-12));
    }

    #[test]
    fn the_cutoff_halves_the_amplitude_and_the_phase_stays_zero() {
        let ts = 1e-4;
        let f = ZeroPhaseLowPass::butterworth(4, 100.0, ts).unwrap();
        let sine = |hz: f64| -> Vec<f64> {
            (0..40_000)
                .map(|k| (2.0 * std::f64::consts::PI * hz * k as f64 * ts).sin())
                .collect()
        };
        let mid = 10_000..30_000;
        for (hz, gain) in [(10.0, 1.0), (100.0, 0.5)] {
            let x = sine(hz);
            let y = f.filtfilt(&x);
            // y = gain x in the middle, no delay.
            let num: f64 = mid.clone().map(|k| x[k] * y[k]).sum();
            let den: f64 = mid.clone().map(|k| x[k] * x[k]).sum();
            assert!((num / den - gain).abs() < 2e-3, "{hz} Hz: {}", num / den);
            let resid: f64 = mid.clone().map(|k| (y[k] - gain * x[k]).powi(2)).sum();
            assert!(resid / den < 1e-5, "{hz} Hz: phase");
        }
        let x = sine(1000.0);
        let y = f.filtfilt(&x);
        assert!(mid.clone().all(|k| y[k].abs() < 1e-6));
    }

    #[test]
    fn bad_settings_are_refused() {
        assert_eq!(
            ZeroPhaseLowPass::butterworth(4, 6000.0, 1e-4).unwrap_err(),
            FilterError::Cutoff {
                cutoff: 6000.0,
                nyquist: 5000.0
            }
        );
        assert!(ZeroPhaseLowPass::butterworth(4, f64::NAN, 1e-4).is_err());
        assert!(ZeroPhaseLowPass::butterworth(4, -1.0, 1e-4).is_err());
        assert_eq!(
            ZeroPhaseLowPass::butterworth(3, 100.0, 1e-4).unwrap_err(),
            FilterError::Order(3)
        );
        let f = ZeroPhaseLowPass::butterworth(2, 100.0, 1e-4).unwrap();
        assert_eq!(f.filtfilt(&[1.0, 2.0]), vec![1.0, 2.0]);
    }

    #[test]
    fn the_noise_estimate_sees_white_noise_and_not_the_motion() {
        use rand::SeedableRng;
        use rand_distr::{Distribution, Normal};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        let normal = Normal::new(0.0, 1e-8).unwrap();
        let motion: Vec<f64> = (0..50_000)
            .map(|k| 0.05 * (k as f64 * 1e-4 * 3.0).sin())
            .collect();
        assert!(position_noise(&motion) < 1e-12);
        let noisy: Vec<f64> = motion.iter().map(|y| y + normal.sample(&mut rng)).collect();
        let s = position_noise(&noisy);
        assert!((s / 1e-8 - 1.0).abs() < 0.05, "{s}");
    }

    #[test]
    fn the_automatic_rule_filters_measured_data_only_and_the_record_round_trips() {
        use pgnn_physics::identification::{ExperimentConfig, run_experiment};
        use pgnn_physics::measurement::Measurement;
        use pgnn_physics::params::PlantParams;
        let run = |m| {
            let c = ExperimentConfig {
                cycles: 1,
                measurement: m,
                ..ExperimentConfig::paper(0)
            };
            run_experiment(&PlantParams::default(), &c).unwrap()
        };
        let exact = run(None);
        assert_eq!(Prefilter::Auto.choose(&exact).unwrap(), None);
        let counted = run(Some(Measurement::quantized(1e-9)));
        let (f, rule) = Prefilter::Auto.choose(&counted).unwrap().unwrap();
        assert_eq!((f.cutoff, f.order), (AUTO_CUTOFF, DEFAULT_ORDER));
        assert!(
            rule.starts_with("auto: estimated position noise 3."),
            "{rule}"
        );
        let filtered = f.apply(&counted);
        assert_ne!(filtered.u, counted.u);
        assert_ne!(filtered.y, counted.y);
        assert_eq!(Prefilter::None.choose(&counted).unwrap(), None);
        assert_eq!(Prefilter::parse("auto"), Ok(Prefilter::Auto));
        assert_eq!(Prefilter::parse(" 250 "), Ok(Prefilter::Cutoff(250.0)));
        for bad in ["0", "-3", "NaN", "inf", "low"] {
            assert!(Prefilter::parse(bad).is_err(), "{bad}");
        }
        let record = f.record(rule);
        let json = serde_json::to_string(&record).unwrap();
        let back: PrefilterRecord = serde_json::from_str(&json).unwrap();
        assert_eq!(back, record);
    }
}
