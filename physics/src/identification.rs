//! The identification experiment (paper Sec. IV: closed loop with dither) and the
//! least-squares baselines.
//!
//! Closed loop on four nominal back-and-forth cycles, feedback only, with the paper's
//! dither (80 N, held 0.01 s) on the plant input. The sampled input `u` and output `y`
//! are the data; a sample `t` is usable when `y(t-2) .. y(t+1)` and `u(t-1)` exist.

use std::ops::Range;

use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

use crate::closed_loop::{ClosedLoop, Reference};
use crate::dither::{Dither, DitherConfig};
use crate::error::ParameterError;
use crate::feedback::{FeedbackController, FeedbackSettings};
use crate::feedforward::{
    FrictionCompensator, InverseModel, MassFeedforward, NoFeedforward, Window,
};
use crate::params::{PlantParams, TS, sign};
use crate::plant::{IntegratorConfig, Plant, PlantState};
use crate::trajectory::{BackAndForth, Preset};

/// Settings of the identification experiment.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ExperimentConfig {
    /// Reference preset (the paper: nominal).
    pub preset: Preset,
    /// Back-and-forth cycles (the paper: 4).
    pub cycles: u64,
    /// Dither on the plant input.
    pub dither: DitherConfig,
    /// Sample time [s].
    pub ts: f64,
    /// Feedback gain and bandwidth (the paper: 6600 N/m, 5 Hz).
    #[serde(default)]
    pub feedback: FeedbackSettings,
}

impl ExperimentConfig {
    /// The paper's experiment with the given dither seed: four nominal cycles with the
    /// paper's dither ([`DitherConfig::paper`]: 80 N held 0.01 s) at `TS`. Every run of the
    /// identification experiment, in process or through the FMUs, reads its settings here.
    pub fn paper(seed: u64) -> Self {
        Self {
            preset: Preset::Nominal,
            cycles: 4,
            dither: DitherConfig::paper(seed),
            ts: TS,
            feedback: FeedbackSettings::PAPER,
        }
    }

    /// Samples of the experiment: `cycles` back-and-forth cycles of the reference.
    pub fn samples(&self) -> u64 {
        self.cycles * BackAndForth::preset(self.preset, self.ts).cycle_samples()
    }

    /// How long each dither value is held [s] (the controller FMU's `dither_hold`).
    pub fn dither_hold_time(&self) -> f64 {
        f64::from(self.dither.hold_samples) * self.ts
    }

    /// The settings in words, for reports: "4 nominal back-and-forth cycles, feedback only,
    /// 80 N dither held 0.01 s".
    pub fn describe(&self) -> String {
        format!(
            "{} {} back-and-forth cycles, feedback only, {} N dither held {} s",
            self.cycles,
            self.preset.name(),
            self.dither.std_dev,
            self.dither_hold_time()
        )
    }
}

/// Sampled input and output of an experiment.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct IoData {
    /// Sample time [s].
    pub ts: f64,
    /// Plant input `u(t)` [N] (feedback plus dither).
    pub u: Vec<f64>,
    /// Measured position `y(t)` [m].
    pub y: Vec<f64>,
}

impl IoData {
    /// The range of usable sample indices `t` (windows need `t-2 .. t+1`).
    pub fn usable(&self) -> Range<usize> {
        2..self.y.len().saturating_sub(1)
    }

    /// The measured-position window at `t`.
    pub fn window(&self, t: usize) -> Window {
        Window::of(&self.y, t)
    }

    /// One-step (series-parallel) mean squared error of `model` over `range` [N^2]:
    /// the model sees measured `y` and the measured `u(t-1)`.
    pub fn mse(&self, model: &dyn InverseModel, range: Range<usize>) -> f64 {
        let n = range.len() as f64;
        range
            .map(|t| {
                let err = self.u[t] - model.force(&self.window(t), self.u[t - 1]);
                err * err
            })
            .sum::<f64>()
            / n
    }
}

impl IoData {
    /// An estimate of the static friction from the data: the largest `|u(t)|` held while
    /// the mover stayed stuck (`y(t-1) = y(t) = y(t+1)` exactly, which the plant's stick
    /// rule produces). A force at rest above it would break the mover away. `None` when
    /// the mover never stuck.
    pub fn holding_force_bound(&self) -> Option<f64> {
        (1..self.y.len().saturating_sub(1))
            .filter(|&t| self.y[t - 1] == self.y[t] && self.y[t] == self.y[t + 1])
            .map(|t| self.u[t].abs())
            .reduce(f64::max)
    }
}

/// Runs the identification experiment in process.
pub fn run_experiment(
    plant: &PlantParams,
    config: &ExperimentConfig,
) -> Result<IoData, ParameterError> {
    let cycle = BackAndForth::preset(config.preset, config.ts);
    let reference = Reference::new(cycle.positions(config.cycles));
    let n = reference.len();
    let plant = Plant::new(
        plant.clone(),
        IntegratorConfig::default(),
        config.ts,
        PlantState { y: 0.0, v: 0.0 },
    )?;
    let feedback = FeedbackController::new(&config.feedback, config.ts)?;
    let mut lp = ClosedLoop::new(plant, feedback, NoFeedforward, reference)
        .with_dither(Dither::new(config.dither)?);
    let trace = lp.run(n);
    Ok(IoData {
        ts: config.ts,
        u: trace.u,
        y: trace.y,
    })
}

/// Contiguous training, validation and test blocks of the usable samples.
///
/// Blocks rather than MATLAB's default random division: neighbouring samples are
/// strongly correlated, so randomly interleaved validation samples would hardly
/// differ from training samples and validation stopping would lose its meaning.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Split {
    /// Training samples.
    pub train: Range<usize>,
    /// Validation samples.
    pub validation: Range<usize>,
    /// Test samples.
    pub test: Range<usize>,
}

impl Split {
    /// The paper's 70 / 15 / 15 split of `usable`.
    pub fn paper(usable: Range<usize>) -> Self {
        Self::fractions(usable, 0.70, 0.15)
    }

    /// Splits `usable` into blocks of the given training and validation fractions, the
    /// rest being test data.
    pub fn fractions(usable: Range<usize>, train: f64, validation: f64) -> Self {
        let n = usable.len() as f64;
        let a = usable.start + (n * train).round() as usize;
        let b = a + (n * validation).round() as usize;
        Self {
            train: usable.start..a,
            validation: a..b,
            test: b..usable.end,
        }
    }
}

/// Iterations the least-squares SVD may take: a 3-column problem converges in tens.
const MAX_SVD_ITERATIONS: usize = 1000;

/// Least-squares fit of `u(t) + u(t-1) = theta' phi(t)` over `range`.
fn least_squares(
    data: &IoData,
    range: Range<usize>,
    regressors: impl Fn(&Window) -> Vec<f64>,
) -> Vec<f64> {
    let rows: Vec<Vec<f64>> = range.clone().map(|t| regressors(&data.window(t))).collect();
    let p = rows.first().map_or(0, Vec::len);
    let a = DMatrix::from_fn(rows.len(), p, |i, j| rows[i][j]);
    let b = DVector::from_iterator(rows.len(), range.map(|t| data.u[t] + data.u[t - 1]));
    // Column scaling keeps the problem well conditioned (ddr ~ 1e1, sign ~ 1).
    let scale: Vec<f64> = (0..p)
        .map(|j| a.column(j).norm().max(f64::MIN_POSITIVE))
        .collect();
    let a_scaled = DMatrix::from_fn(a.nrows(), p, |i, j| a[(i, j)] / scale[j]);
    // nalgebra's `svd` iterates until convergence, which NaN or infinite regressors never
    // reach: bounded here (callers check their data first, see `pgnn_training::dataset`);
    // `svd`'s own tolerance (5 eps), so the result is the same bit for bit.
    let theta = a_scaled
        .try_svd(true, true, 5.0 * f64::EPSILON, MAX_SVD_ITERATIONS)
        .expect("the SVD of finite regressors converges")
        .solve(&b, 1e-12)
        .expect("SVD with U and V computed");
    theta.iter().zip(&scale).map(|(x, s)| x / s).collect()
}

/// Mass-acceleration feedforward by least squares: `u(t) + u(t-1) = m ddy(t)`.
pub fn fit_mass(data: &IoData, range: Range<usize>) -> MassFeedforward {
    let ts = data.ts;
    let theta = least_squares(data, range, |w| vec![w.ddx(ts)]);
    MassFeedforward { m: theta[0], ts }
}

/// Friction compensator by linear least squares (Yuen 2019b):
/// `u(t) + u(t-1) = m ddy(t) + fv (dy(t) + dy(t-1)) + fc (sign dy(t) + sign dy(t-1))`.
pub fn fit_friction(data: &IoData, range: Range<usize>) -> FrictionCompensator {
    let ts = data.ts;
    let theta = least_squares(data, range, |w| {
        let (v, v1) = (w.dx(ts), w.dx_prev(ts));
        vec![w.ddx(ts), v + v1, sign(v) + sign(v1)]
    });
    FrictionCompensator {
        m: theta[0],
        fv: theta[1],
        fc: theta[2],
        ts,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_papers_experiment_in_numbers_and_words() {
        let c = ExperimentConfig::paper(3);
        assert_eq!(c.samples(), 4 * 39_340);
        assert_eq!(c.dither_hold_time(), 0.01);
        assert_eq!(c.dither.seed, 3);
        assert_eq!(
            c.describe(),
            "4 nominal back-and-forth cycles, feedback only, 80 N dither held 0.01 s"
        );
    }
}
