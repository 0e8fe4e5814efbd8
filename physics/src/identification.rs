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
use crate::measurement::{Encoder, Measurement};
use crate::params::{PlantParams, TS, sign};
use crate::plant::{IntegratorConfig, Plant, PlantState};
use crate::trajectory::{BackAndForth, MotionLimits, Preset};

/// Settings of the identification experiment.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ExperimentConfig {
    /// Reference preset (the paper: nominal).
    pub preset: Preset,
    /// Back-and-forth cycles (the paper: 4).
    pub cycles: u64,
    /// Dither on the plant input.
    pub dither: DitherConfig,
    /// Sample time \[s\].
    pub ts: f64,
    /// Feedback gain and bandwidth (the paper: 6600 N/m, 5 Hz).
    #[serde(default)]
    pub feedback: FeedbackSettings,
    /// A custom back-and-forth motion run instead of `preset` (for a motor whose stroke or
    /// limits differ from the paper's); `None` runs the preset.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub custom: Option<MotionLimits>,
    /// Identification over the operating envelope: each cycle runs these back-and-forth
    /// motions one after the other ([`crate::envelope::Envelope::motions`]) instead of
    /// `preset` or `custom`; empty for the paper's experiment.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub motions: Vec<MotionLimits>,
    /// The encoder's quantization and noise on the measured position, which both the
    /// feedback and the recorded `y` see ([`crate::measurement`]); `None` (the paper)
    /// for the exact position.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub measurement: Option<Measurement>,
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
            custom: None,
            motions: Vec::new(),
            measurement: None,
        }
    }

    /// The experiment over the envelope's identification motions: `cycles` rounds of
    /// `motions`, the paper's dither, feedback and sample time.
    pub fn envelope(seed: u64, motions: Vec<MotionLimits>, cycles: u64) -> Self {
        Self {
            cycles,
            motions,
            ..Self::paper(seed)
        }
    }

    /// The back-and-forth motions of one cycle: the envelope's, else the custom motion or
    /// the preset.
    pub fn cycle_motions(&self) -> Result<Vec<BackAndForth>, ParameterError> {
        if self.motions.is_empty() {
            return Ok(vec![self.cycle()?]);
        }
        self.motions
            .iter()
            .map(|l| BackAndForth::with_limits(*l, self.ts))
            .collect()
    }

    /// The sampled reference of the whole experiment. Every motion starts and ends at rest
    /// at 0, so the motions join without a jump.
    pub fn reference(&self) -> Result<Reference, ParameterError> {
        if self.motions.is_empty() {
            return Ok(Reference::cycles(self.cycle()?, self.cycles));
        }
        let motions = self.cycle_motions()?;
        let mut r = Vec::new();
        for _ in 0..self.cycles {
            for m in &motions {
                r.extend(m.positions(1));
            }
        }
        Ok(Reference::new(r))
    }

    /// One back-and-forth cycle of the reference: the custom motion if set, else the preset.
    pub fn cycle(&self) -> Result<BackAndForth, ParameterError> {
        match &self.custom {
            Some(limits) => BackAndForth::with_limits(*limits, self.ts),
            None => Ok(BackAndForth::preset(self.preset, self.ts)),
        }
    }

    /// Samples of the experiment: `cycles` back-and-forth cycles of the reference.
    pub fn samples(&self) -> Result<u64, ParameterError> {
        let cycle: u64 = self
            .cycle_motions()?
            .iter()
            .map(BackAndForth::cycle_samples)
            .sum();
        Ok(self.cycles * cycle)
    }

    /// The reference's name in words: the preset's (`nominal`), or `custom (0.1 m, 0.2 m/s,
    /// 5 m/s^2, 1000 m/s^3)`.
    pub fn reference_name(&self) -> String {
        if !self.motions.is_empty() {
            let v: Vec<String> = self
                .motions
                .iter()
                .map(|l| format!("{} m/s {} m/s^2", l.velocity, l.acceleration))
                .collect();
            return format!("envelope motions ({})", v.join("; "));
        }
        match &self.custom {
            Some(l) => format!(
                "custom ({} m, {} m/s, {} m/s^2, {} m/s^3)",
                l.distance, l.velocity, l.acceleration, l.jerk
            ),
            None => self.preset.name().to_owned(),
        }
    }

    /// How long each dither value is held \[s\] (the controller FMU's `dither_hold`).
    pub fn dither_hold_time(&self) -> f64 {
        f64::from(self.dither.hold_samples) * self.ts
    }

    /// The settings in words, for reports: "4 nominal back-and-forth cycles, feedback only,
    /// 80 N dither held 0.01 s" (and the measurement's quantization and noise, if any).
    pub fn describe(&self) -> String {
        match self.measurement {
            Some(m) if !m.is_exact() => {
                format!(
                    "{}, position measured with {}",
                    self.describe_loop(),
                    m.describe()
                )
            }
            _ => self.describe_loop(),
        }
    }

    fn describe_loop(&self) -> String {
        if !self.motions.is_empty() {
            return format!(
                "{} rounds of the {} back-and-forth, feedback only, {} N dither held {} s",
                self.cycles,
                self.reference_name(),
                self.dither.std_dev,
                self.dither_hold_time()
            );
        }
        format!(
            "{} {} back-and-forth cycles, feedback only, {} N dither held {} s",
            self.cycles,
            self.reference_name(),
            self.dither.std_dev,
            self.dither_hold_time()
        )
    }
}

/// Sampled input and output of an experiment.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct IoData {
    /// Sample time \[s\].
    pub ts: f64,
    /// Plant input `u(t)` \[N\] (feedback plus dither).
    pub u: Vec<f64>,
    /// Measured position `y(t)` \[m\].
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

/// Runs the identification experiment in process; with a [`Measurement`], `y` is the
/// measured position.
pub fn run_experiment(
    plant: &PlantParams,
    config: &ExperimentConfig,
) -> Result<IoData, ParameterError> {
    let reference = config.reference()?;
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
    if let Some(m) = config.measurement {
        lp = lp.with_encoder(Encoder::new(m)?);
    }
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

/// Why identification data cannot give a least-squares fit.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FitError {
    /// The fit's range holds no sample.
    #[error("no usable samples to fit the {model} on (the data has {samples} samples)")]
    NoSamples {
        /// The model being fitted.
        model: &'static str,
        /// Samples in the data.
        samples: usize,
    },
    /// The SVD did not converge within its iterations (regressors that are not finite).
    #[error(
        "the least-squares fit of the {model} did not converge: the identification data hold values that are not finite numbers"
    )]
    NotConverged {
        /// The model being fitted.
        model: &'static str,
    },
    /// A regressor is zero on every sample of the range: the data carry no information
    /// on its parameter.
    #[error(
        "the identification data are too poor for the {model}: the regressor {regressor} is zero on every \
         training sample, so its parameter {parameter} cannot be identified ({hint})"
    )]
    ZeroRegressor {
        /// The model being fitted.
        model: &'static str,
        /// The regressor, as a formula.
        regressor: &'static str,
        /// The parameter it multiplies.
        parameter: &'static str,
        /// What the motion lacks.
        hint: &'static str,
    },
    /// The regressor matrix is (nearly) rank-deficient: one regressor is (nearly) a linear
    /// combination of others on the training samples.
    #[error(
        "the identification data are too poor for the {model}: the regressor {regressor} is (nearly) a linear \
         combination of {others} on the training samples (reciprocal condition number {rcond:.1e} of the \
         column-scaled regressors, below {RANK_TOLERANCE:.0e}), so its parameter {parameter} cannot be \
         told apart ({hint})"
    )]
    RankDeficient {
        /// The model being fitted.
        model: &'static str,
        /// The dependent regressor, as a formula.
        regressor: &'static str,
        /// Its parameter.
        parameter: &'static str,
        /// The regressors it depends on.
        others: String,
        /// Smallest over largest singular value of the column-scaled regressor matrix.
        rcond: f64,
        /// What the motion lacks.
        hint: &'static str,
    },
}

/// Iterations the least-squares SVD may take: a 3-column problem converges in tens.
const MAX_SVD_ITERATIONS: usize = 1000;

/// Smallest reciprocal condition number of the column-scaled regressor matrix a fit
/// accepts. Scaled to unit columns, the paper's data have 0.34; a constant-velocity motion
/// (velocity and sign regressors parallel up to rounding) has about 1e-14.
pub const RANK_TOLERANCE: f64 = 1e-7;

/// One column of a least-squares fit: its formula, its parameter, and what a motion must
/// do for the column to carry information.
#[derive(Debug, Clone, Copy)]
struct Regressor {
    formula: &'static str,
    parameter: &'static str,
    hint: &'static str,
}

const ACCELERATION: Regressor = Regressor {
    formula: "ddy(t)",
    parameter: "m",
    hint: "the mover must accelerate and decelerate",
};
const VELOCITY: Regressor = Regressor {
    formula: "dy(t) + dy(t-1)",
    parameter: "fv",
    hint: "the mover must move at more than one speed",
};
const SIGN: Regressor = Regressor {
    formula: "sign(dy(t)) + sign(dy(t-1))",
    parameter: "fc",
    hint: "the motion must reverse: a motion that never reverses has no sign(v) information beyond the velocity's",
};

/// Least-squares fit of `u(t) + u(t-1) = theta' phi(t)` over `range`, by SVD of the
/// column-scaled regressors. With `check`, a zero or (nearly) dependent regressor is an
/// error naming it; without, the SVD's minimum-norm solution is returned whatever the
/// data.
fn least_squares(
    data: &IoData,
    range: Range<usize>,
    model: &'static str,
    columns: &[Regressor],
    check: bool,
    regressors: impl Fn(&Window) -> Vec<f64>,
) -> Result<Vec<f64>, FitError> {
    if check && range.is_empty() {
        return Err(FitError::NoSamples {
            model,
            samples: data.u.len(),
        });
    }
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
    let svd = a_scaled.try_svd(true, true, 5.0 * f64::EPSILON, MAX_SVD_ITERATIONS);
    let svd = match svd {
        Some(svd) => svd,
        None if check => return Err(FitError::NotConverged { model }),
        None => panic!("the SVD of finite regressors converges"),
    };
    if check {
        check_rank(&a, &svd, model, columns)?;
    }
    let theta = svd.solve(&b, 1e-12).expect("SVD with U and V computed");
    Ok(theta.iter().zip(&scale).map(|(x, s)| x / s).collect())
}

/// A zero column, or a (nearly) dependent one: the last regressor with weight in the
/// right singular vector of the smallest singular value (the others it mixes with are
/// named beside it).
fn check_rank(
    a: &DMatrix<f64>,
    svd: &nalgebra::SVD<f64, nalgebra::Dyn, nalgebra::Dyn>,
    model: &'static str,
    columns: &[Regressor],
) -> Result<(), FitError> {
    if let Some(j) = (0..a.ncols()).find(|&j| a.column(j).iter().all(|&x| x == 0.0)) {
        let r = columns[j];
        return Err(FitError::ZeroRegressor {
            model,
            regressor: r.formula,
            parameter: r.parameter,
            hint: r.hint,
        });
    }
    let s = &svd.singular_values;
    let (Some(max), Some((k, min))) = (
        s.iter().copied().reduce(f64::max),
        s.iter()
            .copied()
            .enumerate()
            .reduce(|a, b| if b.1 < a.1 { b } else { a }),
    ) else {
        return Ok(());
    };
    let rcond = min / max;
    if rcond >= RANK_TOLERANCE {
        return Ok(());
    }
    let v_t = svd.v_t.as_ref().expect("SVD with V computed");
    let weights: Vec<f64> = (0..a.ncols()).map(|j| v_t[(k, j)].abs()).collect();
    let top = weights.iter().copied().fold(0.0, f64::max);
    let involved: Vec<usize> = (0..a.ncols())
        .filter(|&j| weights[j] >= 0.2 * top)
        .collect();
    let (&dependent, others) = involved.split_last().expect("a unit vector has a weight");
    let r = columns[dependent];
    let others = if others.is_empty() {
        "the other regressors".to_owned()
    } else {
        others
            .iter()
            .map(|&j| columns[j].formula)
            .collect::<Vec<_>>()
            .join(" and ")
    };
    Err(FitError::RankDeficient {
        model,
        regressor: r.formula,
        parameter: r.parameter,
        others,
        rcond,
        hint: r.hint,
    })
}

const MASS_MODEL: &str = "mass-acceleration feedforward";
const FRICTION_MODEL: &str = "friction compensator";

fn mass_regressors(ts: f64) -> impl Fn(&Window) -> Vec<f64> {
    move |w| vec![w.ddx(ts)]
}

fn friction_regressors(ts: f64) -> impl Fn(&Window) -> Vec<f64> {
    move |w| {
        let (v, v1) = (w.dx(ts), w.dx_prev(ts));
        vec![w.ddx(ts), v + v1, sign(v) + sign(v1)]
    }
}

/// Mass-acceleration feedforward by least squares: `u(t) + u(t-1) = m ddy(t)`. The SVD's
/// minimum-norm solution whatever the data; [`try_fit_mass`] refuses poor data.
pub fn fit_mass(data: &IoData, range: Range<usize>) -> MassFeedforward {
    let ts = data.ts;
    let theta = least_squares(
        data,
        range,
        MASS_MODEL,
        &[ACCELERATION],
        false,
        mass_regressors(ts),
    )
    .expect("an unchecked fit does not fail");
    MassFeedforward { m: theta[0], ts }
}

/// [`fit_mass`], refusing data whose acceleration regressor is zero (the mover never
/// accelerated) or a range without samples.
pub fn try_fit_mass(data: &IoData, range: Range<usize>) -> Result<MassFeedforward, FitError> {
    let ts = data.ts;
    let theta = least_squares(
        data,
        range,
        MASS_MODEL,
        &[ACCELERATION],
        true,
        mass_regressors(ts),
    )?;
    Ok(MassFeedforward { m: theta[0], ts })
}

/// Friction compensator by linear least squares (Yuen 2019b):
/// `u(t) + u(t-1) = m ddy(t) + fv (dy(t) + dy(t-1)) + fc (sign dy(t) + sign dy(t-1))`.
/// The SVD's minimum-norm solution whatever the data; [`try_fit_friction`] refuses poor
/// data.
pub fn fit_friction(data: &IoData, range: Range<usize>) -> FrictionCompensator {
    friction(data, range, false).expect("an unchecked fit does not fail")
}

/// [`fit_friction`], refusing data on which a regressor is zero or (nearly) a linear
/// combination of the others (e.g. a motion that never reverses), naming it.
pub fn try_fit_friction(
    data: &IoData,
    range: Range<usize>,
) -> Result<FrictionCompensator, FitError> {
    friction(data, range, true)
}

fn friction(
    data: &IoData,
    range: Range<usize>,
    check: bool,
) -> Result<FrictionCompensator, FitError> {
    let ts = data.ts;
    let theta = least_squares(
        data,
        range,
        FRICTION_MODEL,
        &[ACCELERATION, VELOCITY, SIGN],
        check,
        friction_regressors(ts),
    )?;
    Ok(FrictionCompensator {
        m: theta[0],
        fv: theta[1],
        fc: theta[2],
        ts,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_papers_experiment_in_numbers_and_words() {
        let c = ExperimentConfig::paper(3);
        assert_eq!(c.samples(), Ok(4 * 39_340));
        assert_eq!(c.dither_hold_time(), 0.01);
        assert_eq!(c.dither.seed, 3);
        assert_eq!(
            c.describe(),
            "4 nominal back-and-forth cycles, feedback only, 80 N dither held 0.01 s"
        );
    }

    fn data(y: Vec<f64>) -> IoData {
        let u = y
            .iter()
            .enumerate()
            .map(|(k, _)| (k as f64 * 0.37).sin())
            .collect();
        IoData { ts: TS, u, y }
    }

    #[test]
    fn the_checked_fits_equal_the_unchecked_ones_on_the_papers_data() {
        let data = run_experiment(&PlantParams::default(), &ExperimentConfig::paper(0)).unwrap();
        let train = Split::paper(data.usable()).train;
        assert_eq!(
            try_fit_friction(&data, train.clone()).unwrap(),
            fit_friction(&data, train.clone())
        );
        assert_eq!(
            try_fit_mass(&data, train.clone()).unwrap(),
            fit_mass(&data, train)
        );
    }

    #[test]
    fn a_motion_that_never_reverses_names_the_sign_regressor() {
        // Constant velocity 0.02 m/s: dy and sign(dy) are parallel columns.
        let ramp = data((0..2000).map(|k| 0.02 * TS * k as f64).collect());
        let err = try_fit_friction(&ramp, ramp.usable()).unwrap_err();
        let FitError::RankDeficient {
            regressor,
            parameter,
            ref others,
            rcond,
            ..
        } = err
        else {
            panic!("{err}");
        };
        assert_eq!(
            (regressor, parameter),
            ("sign(dy(t)) + sign(dy(t-1))", "fc")
        );
        assert_eq!(others, "dy(t) + dy(t-1)");
        assert!(rcond < RANK_TOLERANCE, "{rcond}");
        assert!(err.to_string().contains("never reverses"), "{err}");
        // The unchecked fit still returns its minimum-norm solution.
        assert!(fit_friction(&ramp, ramp.usable()).m.is_finite());
    }

    #[test]
    fn a_mover_that_never_moves_names_the_acceleration_regressor() {
        let stuck = data(vec![0.0; 500]);
        for err in [
            try_fit_friction(&stuck, stuck.usable()).unwrap_err(),
            try_fit_mass(&stuck, stuck.usable()).unwrap_err(),
        ] {
            assert!(
                matches!(
                    err,
                    FitError::ZeroRegressor {
                        regressor: "ddy(t)",
                        parameter: "m",
                        ..
                    }
                ),
                "{err}"
            );
            assert!(
                err.to_string().contains("is zero on every training sample"),
                "{err}"
            );
        }
        let short = data(vec![0.0; 3]);
        assert_eq!(
            try_fit_mass(&short, short.usable()).unwrap_err(),
            FitError::NoSamples {
                model: MASS_MODEL,
                samples: 3
            }
        );
    }

    #[test]
    fn a_custom_motion_replaces_the_preset() {
        let limits = MotionLimits {
            distance: 0.1,
            velocity: 0.1,
            acceleration: 2.0,
            jerk: 500.0,
        };
        let c = ExperimentConfig {
            custom: Some(limits),
            cycles: 2,
            ..ExperimentConfig::paper(0)
        };
        let samples = BackAndForth::with_limits(limits, TS)
            .unwrap()
            .cycle_samples();
        assert_eq!(c.samples(), Ok(2 * samples));
        assert!(
            c.describe()
                .starts_with("2 custom (0.1 m, 0.1 m/s, 2 m/s^2, 500 m/s^3) back-and-forth")
        );
        let data = run_experiment(&PlantParams::default(), &c).unwrap();
        assert_eq!(data.u.len() as u64, 2 * samples);
        let bad = ExperimentConfig {
            custom: Some(MotionLimits {
                jerk: -1.0,
                ..limits
            }),
            ..c
        };
        assert_eq!(bad.samples().unwrap_err().name, "jerk");
    }

    #[test]
    fn the_envelope_experiment_runs_its_motions_in_rounds() {
        let env = crate::envelope::Envelope {
            velocity: 0.25,
            acceleration: 20.0,
            position: [0.0, 0.05],
        };
        let motions = env.motions(2, 1000.0);
        let c = ExperimentConfig::envelope(3, motions.clone(), 2);
        let per_round: u64 = motions
            .iter()
            .map(|l| BackAndForth::with_limits(*l, TS).unwrap().cycle_samples())
            .sum();
        assert_eq!(c.samples(), Ok(2 * per_round));
        assert_eq!(
            c.describe(),
            "2 rounds of the envelope motions (0.25 m/s 20 m/s^2; 0.125 m/s 10 m/s^2) back-and-forth, feedback only, 80 N dither held 0.01 s"
        );
        let r = c.reference().unwrap();
        assert_eq!(r.len() as u64, 2 * per_round);
        // The second motion starts where the first ends, at rest at 0.
        let first = BackAndForth::with_limits(motions[0], TS)
            .unwrap()
            .cycle_samples() as i64;
        assert_eq!((r.at(first - 1), r.at(first)), (0.0, 0.0));
        assert!(r.at(first + 2000) > 0.0);
        let data = run_experiment(&PlantParams::default(), &c).unwrap();
        assert_eq!(data.u.len() as u64, 2 * per_round);
        // The paper's experiment has no motions and keeps its reference.
        assert!(ExperimentConfig::paper(0).motions.is_empty());
        assert_eq!(
            ExperimentConfig::paper(0).reference().unwrap().len(),
            4 * 39_340
        );
    }
}
