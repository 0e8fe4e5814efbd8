//! The position measurement: what a real encoder makes of the true position before the
//! feedback controller and the recorded data see it.
//!
//! At each sample `k` the measured position is
//!
//! ```text
//! y_meas[k] = Q * round((y[k] + n[k]) / Q)     (Q > 0)
//! y_meas[k] = y[k] + n[k]                       (Q = 0)
//! ```
//!
//! with `n[k]` white Gaussian noise of standard deviation `S` from a seeded generator (one
//! draw per sample, none when `S = 0`) and `Q` the encoder's count (1 nm, 10 nm, ...).
//! The noise comes before the rounding, as in an encoder whose interpolation jitters
//! around the count boundaries: the measured values are always whole counts. Without a
//! measurement the loop sees the true position itself, bit for bit.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use serde::{Deserialize, Serialize};

use crate::error::ParameterError;

/// Quantization and noise of the position measurement.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Measurement {
    /// The encoder's count `Q` \[m\]: the position is rounded to the nearest multiple; 0
    /// for none.
    pub quantization: f64,
    /// Standard deviation `S` of the white Gaussian position noise \[m\]; 0 for none.
    pub noise_std: f64,
    /// Seed of the noise generator.
    #[serde(default)]
    pub seed: u64,
}

impl Measurement {
    /// Quantization to counts of `q` metres, no noise.
    pub fn quantized(q: f64) -> Self {
        Self {
            quantization: q,
            noise_std: 0.0,
            seed: 0,
        }
    }

    /// White noise of standard deviation `s` metres from `seed`, no quantization.
    pub fn noisy(s: f64, seed: u64) -> Self {
        Self {
            quantization: 0.0,
            noise_std: s,
            seed,
        }
    }

    /// Checks that both are finite and not negative.
    pub fn validate(&self) -> Result<(), ParameterError> {
        for (name, x) in [
            ("quantization", self.quantization),
            ("position noise", self.noise_std),
        ] {
            if !(x >= 0.0 && x.is_finite()) {
                return Err(ParameterError::new(
                    name,
                    x,
                    "must be a finite number of metres >= 0",
                ));
            }
        }
        Ok(())
    }

    /// Whether the measurement changes nothing (`Q = S = 0`).
    pub fn is_exact(&self) -> bool {
        self.quantization == 0.0 && self.noise_std == 0.0
    }

    /// The settings in words: "1e-8 m counts, 1e-9 m noise (seed 0)".
    pub fn describe(&self) -> String {
        let mut parts = Vec::new();
        if self.quantization > 0.0 {
            parts.push(format!("{:e} m counts", self.quantization));
        }
        if self.noise_std > 0.0 {
            parts.push(format!(
                "{:e} m white noise (seed {})",
                self.noise_std, self.seed
            ));
        }
        if parts.is_empty() {
            "exact".into()
        } else {
            parts.join(", ")
        }
    }
}

/// A running encoder: [`Encoder::measure`] is the measurement of the current sample,
/// [`Encoder::advance`] moves to the next one.
#[derive(Debug, Clone)]
pub struct Encoder {
    quantization: f64,
    noise: Option<(Normal<f64>, ChaCha8Rng)>,
    current: f64,
}

impl Encoder {
    /// Starts the encoder at sample 0.
    pub fn new(m: Measurement) -> Result<Self, ParameterError> {
        m.validate()?;
        let mut noise = (m.noise_std > 0.0).then(|| {
            (
                Normal::new(0.0, m.noise_std).expect("finite positive standard deviation"),
                ChaCha8Rng::seed_from_u64(m.seed),
            )
        });
        let current = draw(&mut noise);
        Ok(Self {
            quantization: m.quantization,
            noise,
            current,
        })
    }

    /// The measured position of the current sample for the true position `y` \[m\].
    #[inline]
    pub fn measure(&self, y: f64) -> f64 {
        quantize(y + self.current, self.quantization)
    }

    /// Moves to the next sample (a new noise value).
    #[inline]
    pub fn advance(&mut self) {
        self.current = draw(&mut self.noise);
    }
}

fn draw(noise: &mut Option<(Normal<f64>, ChaCha8Rng)>) -> f64 {
    match noise {
        Some((normal, rng)) => normal.sample(rng),
        None => 0.0,
    }
}

/// `x` rounded to the nearest multiple of `q` (ties away from zero); `x` itself for
/// `q = 0`.
#[inline]
pub fn quantize(x: f64, q: f64) -> f64 {
    if q > 0.0 { (x / q).round() * q } else { x }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantized_values_are_whole_counts() {
        for q in [1e-9, 1e-8, 1e-7] {
            let e = Encoder::new(Measurement {
                quantization: q,
                noise_std: 3e-9,
                seed: 4,
            })
            .unwrap();
            let mut e = e;
            for k in 0..10_000 {
                let y = 0.05 * (k as f64 * 1e-3).sin();
                let m = e.measure(y);
                let counts = m / q;
                assert_eq!(counts.round() * q, m, "{m} is a multiple of {q}");
                assert!((m - y).abs() <= 0.5 * q + 6.0 * 3e-9 + 1e-18, "{m} vs {y}");
                e.advance();
            }
        }
        assert_eq!(quantize(1.26e-7, 1e-7), 1e-7);
        assert_eq!(quantize(-1.5e-7, 1e-7), -2e-7);
        assert_eq!(quantize(0.123, 0.0), 0.123);
    }

    #[test]
    fn the_noise_is_white_seeded_and_of_its_deviation() {
        let m = Measurement::noisy(1e-8, 7);
        let mut e = Encoder::new(m).unwrap();
        let n: Vec<f64> = (0..100_000)
            .map(|_| {
                let x = e.measure(0.0);
                e.advance();
                x
            })
            .collect();
        let mean = n.iter().sum::<f64>() / n.len() as f64;
        let sd = (n.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n.len() as f64).sqrt();
        assert!(
            mean.abs() < 1e-10 && (sd / 1e-8 - 1.0).abs() < 0.01,
            "{mean} {sd}"
        );
        let lag1 = n.windows(2).map(|w| w[0] * w[1]).sum::<f64>() / (n.len() - 1) as f64;
        assert!(lag1.abs() < 0.02 * sd * sd);
        let again = Encoder::new(m).unwrap();
        assert_eq!(again.measure(0.0), n[0]);
        let other = Encoder::new(Measurement { seed: 8, ..m }).unwrap();
        assert_ne!(other.measure(0.0), n[0]);
    }

    #[test]
    fn an_exact_measurement_is_the_identity() {
        let e = Encoder::new(Measurement::quantized(0.0)).unwrap();
        assert!(Measurement::quantized(0.0).is_exact());
        for y in [0.0, 1e-300, 0.049_999_999_7, -3.0] {
            assert_eq!(e.measure(y).to_bits(), y.to_bits());
        }
    }

    #[test]
    fn negative_or_non_finite_settings_are_refused_by_name() {
        let e = Encoder::new(Measurement::quantized(-1e-9)).unwrap_err();
        assert_eq!(e.name, "quantization");
        let e = Encoder::new(Measurement::noisy(f64::NAN, 0)).unwrap_err();
        assert_eq!(e.name, "position noise");
        let e = Encoder::new(Measurement::quantized(f64::INFINITY)).unwrap_err();
        assert_eq!(e.name, "quantization");
    }
}
