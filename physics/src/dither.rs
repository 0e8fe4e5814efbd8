//! Dither for the identification experiment (docs/paper.md §5): zero-mean white noise added to
//! the plant input, held constant over `hold` samples (0.01 s = 100 samples gives the
//! paper's 100 Hz), from a seeded generator so that an experiment is reproducible.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use serde::{Deserialize, Serialize};

use crate::error::{ParameterError, non_negative};

/// Dither settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DitherConfig {
    /// Standard deviation \[N\] (the paper: 80 N).
    pub std_dev: f64,
    /// Samples each value is held (the paper: 100, i.e. 0.01 s at Ts = 1e-4 s).
    pub hold_samples: u32,
    /// Seed of the generator.
    pub seed: u64,
}

impl DitherConfig {
    /// The paper's dither: 80 N, held 0.01 s.
    pub fn paper(seed: u64) -> Self {
        Self {
            std_dev: 80.0,
            hold_samples: 100,
            seed,
        }
    }
}

/// A running dither signal: [`Dither::value`] is the value of the current sample,
/// [`Dither::advance`] moves to the next one (the controller reads before it commits).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Dither {
    normal: Normal<f64>,
    rng: ChaCha8Rng,
    hold: u32,
    left: u32,
    value: f64,
}

impl Dither {
    /// Starts the signal.
    pub fn new(config: DitherConfig) -> Result<Self, ParameterError> {
        let sd = non_negative("dither_std_dev", config.std_dev)?;
        if config.hold_samples == 0 {
            return Err(ParameterError::new(
                "dither_hold_samples",
                0.0,
                "must be >= 1",
            ));
        }
        let normal = Normal::new(0.0, sd).expect("finite non-negative standard deviation");
        let mut rng = ChaCha8Rng::seed_from_u64(config.seed);
        let value = normal.sample(&mut rng);
        Ok(Self {
            normal,
            rng,
            hold: config.hold_samples,
            left: config.hold_samples,
            value,
        })
    }

    /// Whether the running state is one [`Self::advance`] can produce: samples left of
    /// the hold in `1..=hold` and a finite value (for a state restored from bytes).
    pub fn is_consistent(&self) -> bool {
        (1..=self.hold).contains(&self.left) && self.value.is_finite()
    }

    /// The dither of the current sample \[N\].
    #[inline]
    pub fn value(&self) -> f64 {
        self.value
    }

    /// Moves to the next sample, drawing a new value when the hold time is over.
    #[inline]
    pub fn advance(&mut self) {
        self.left -= 1;
        if self.left == 0 {
            self.value = self.normal.sample(&mut self.rng);
            self.left = self.hold;
        }
    }

    /// The current value, then advances: the signal as a sequence.
    #[inline]
    pub fn next_value(&mut self) -> f64 {
        let v = self.value;
        self.advance();
        v
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn held_white_noise_of_the_given_deviation() {
        let mut d = Dither::new(DitherConfig::paper(11)).unwrap();
        let x: Vec<f64> = (0..100 * 4000).map(|_| d.next_value()).collect();
        let held: Vec<f64> = x
            .chunks(100)
            .map(|c| {
                assert!(c.iter().all(|&v| v == c[0]), "held over 100 samples");
                c[0]
            })
            .collect();
        let mean = held.iter().sum::<f64>() / held.len() as f64;
        let sd = (held.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / held.len() as f64).sqrt();
        assert!(
            mean.abs() < 4.0 && (sd - 80.0).abs() < 3.0,
            "mean {mean} sd {sd}"
        );
        // Consecutive held values are uncorrelated.
        let lag1 = held.windows(2).map(|w| w[0] * w[1]).sum::<f64>() / (held.len() - 1) as f64;
        assert!(lag1.abs() < 0.05 * sd * sd);
        let mut again = Dither::new(DitherConfig::paper(11)).unwrap();
        assert_eq!(again.next_value(), x[0]);
    }

    #[test]
    fn bad_settings_are_refused_by_name() {
        let e = Dither::new(DitherConfig {
            std_dev: -1.0,
            ..DitherConfig::paper(0)
        })
        .unwrap_err();
        assert_eq!(e.name, "dither_std_dev");
        let e = Dither::new(DitherConfig {
            hold_samples: 0,
            ..DitherConfig::paper(0)
        })
        .unwrap_err();
        assert_eq!(e.name, "dither_hold_samples");
    }
}
