//! The `trainlm` iteration.

use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

use super::problem::LeastSquaresProblem;

/// Why training stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Termination {
    /// `epochs` reached.
    MaxEpochs,
    /// The gradient norm fell below `min_grad`.
    MinGradient,
    /// `mu` exceeded `mu_max`: no step reduced the error.
    MaxMu,
    /// `max_fail` consecutive validation increases.
    ValidationStop,
    /// The training MSE reached `goal`.
    Goal,
}

impl Termination {
    /// Short name for tables.
    pub fn name(self) -> &'static str {
        match self {
            Termination::MaxEpochs => "max epochs",
            Termination::MinGradient => "min gradient",
            Termination::MaxMu => "max mu",
            Termination::ValidationStop => "validation stop",
            Termination::Goal => "goal",
        }
    }
}

/// A validation callback: the validation MSE of a parameter vector.
pub type Validation<'a> = &'a mut dyn FnMut(&[f64]) -> f64;

/// What a training run returns.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrainReport {
    /// The kept parameters: best validation if a validation set was given, else the last.
    pub params: Vec<f64>,
    /// Why it stopped.
    pub termination: Termination,
    /// Epochs done.
    pub epochs: usize,
    /// Epoch of the kept parameters.
    pub best_epoch: usize,
    /// Training MSE at the kept parameters.
    pub train_mse: f64,
    /// Validation MSE at the kept parameters (NaN without validation).
    pub validation_mse: f64,
}

/// MATLAB `trainlm` with its defaults.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrainLm {
    mu: f64,
    mu_dec: f64,
    mu_inc: f64,
    mu_max: f64,
    epochs: usize,
    min_grad: f64,
    max_fail: usize,
    goal: f64,
}

impl Default for TrainLm {
    fn default() -> Self {
        Self {
            mu: 1e-3,
            mu_dec: 0.1,
            mu_inc: 10.0,
            mu_max: 1e10,
            epochs: 1000,
            min_grad: 1e-7,
            max_fail: 6,
            goal: 0.0,
        }
    }
}

impl TrainLm {
    /// trainlm's defaults: mu 1e-3, mu_dec 0.1, mu_inc 10, mu_max 1e10, 1000 epochs,
    /// min_grad 1e-7, max_fail 6, goal 0.
    pub fn new() -> Self {
        Self::default()
    }

    /// Initial `mu`.
    pub fn with_mu(mut self, mu: f64) -> Self {
        self.mu = mu;
        self
    }

    /// Factor on `mu` after a successful step.
    pub fn with_mu_dec(mut self, mu_dec: f64) -> Self {
        self.mu_dec = mu_dec;
        self
    }

    /// Factor on `mu` after a failed trial step.
    pub fn with_mu_inc(mut self, mu_inc: f64) -> Self {
        self.mu_inc = mu_inc;
        self
    }

    /// Largest `mu` before giving up.
    pub fn with_mu_max(mut self, mu_max: f64) -> Self {
        self.mu_max = mu_max;
        self
    }

    /// Maximum epochs.
    pub fn with_epochs(mut self, epochs: usize) -> Self {
        self.epochs = epochs;
        self
    }

    /// Gradient-norm threshold (gradient of the MSE).
    pub fn with_min_grad(mut self, min_grad: f64) -> Self {
        self.min_grad = min_grad;
        self
    }

    /// Consecutive validation increases before stopping.
    pub fn with_max_fail(mut self, max_fail: usize) -> Self {
        self.max_fail = max_fail;
        self
    }

    /// The gradient-norm threshold.
    pub fn min_grad(&self) -> f64 {
        self.min_grad
    }

    /// Training-MSE goal.
    pub fn with_goal(mut self, goal: f64) -> Self {
        self.goal = goal;
        self
    }

    /// Minimizes `problem` from `p0`. `validation` returns the validation MSE of a
    /// parameter vector; with it the best-validation parameters are kept and training
    /// stops after `max_fail` consecutive increases.
    pub fn minimize<P: LeastSquaresProblem + ?Sized>(
        &self,
        problem: &P,
        p0: Vec<f64>,
        mut validation: Option<Validation<'_>>,
    ) -> TrainReport {
        let n = problem.num_residuals().max(1) as f64;
        let dim = problem.num_params();
        let mut p = p0;
        problem.project(&mut p);
        let mut mu = self.mu;
        let mut ne = problem.normal_equations(&p);
        let mut perf = ne.sse / n;
        let mut best = p.clone();
        let mut best_perf = perf;
        let mut best_val = validation.as_mut().map_or(f64::NAN, |v| v(&p));
        let mut best_epoch = 0;
        let mut fails = 0;
        let mut epoch = 0;
        let termination = loop {
            let gradient = 2.0 * ne.jtr.norm() / n;
            if perf <= self.goal {
                break Termination::Goal;
            } else if epoch == self.epochs {
                break Termination::MaxEpochs;
            } else if mu >= self.mu_max {
                break Termination::MaxMu;
            } else if gradient < self.min_grad {
                break Termination::MinGradient;
            } else if validation.is_some() && fails >= self.max_fail {
                break Termination::ValidationStop;
            }
            // Trial steps with increasing mu until one reduces the error.
            while mu <= self.mu_max {
                if let Some(dp) = solve(&ne.jtj, &ne.jtr, mu) {
                    let mut trial: Vec<f64> = p.iter().zip(dp.iter()).map(|(a, b)| a + b).collect();
                    problem.project(&mut trial);
                    let trial_perf = problem.sum_of_squares(&trial) / n;
                    if trial_perf < perf {
                        p = trial;
                        mu = (mu * self.mu_dec).max(1e-20);
                        break;
                    }
                }
                mu *= self.mu_inc;
            }
            epoch += 1;
            ne = problem.normal_equations(&p);
            perf = ne.sse / n;
            match validation.as_mut() {
                Some(v) => {
                    let val = v(&p);
                    if val < best_val {
                        best_val = val;
                        best = p.clone();
                        best_perf = perf;
                        best_epoch = epoch;
                        fails = 0;
                    } else if val > best_val {
                        fails += 1;
                    }
                }
                None => {
                    best = p.clone();
                    best_perf = perf;
                    best_epoch = epoch;
                }
            }
            debug_assert_eq!(p.len(), dim);
        };
        TrainReport {
            params: best,
            termination,
            epochs: epoch,
            best_epoch,
            train_mse: best_perf,
            validation_mse: best_val,
        }
    }
}

/// `dp = -(J'J + mu I)^-1 J'r` by Cholesky; `None` when not positive definite.
fn solve(jtj: &DMatrix<f64>, jtr: &DVector<f64>, mu: f64) -> Option<DVector<f64>> {
    let mut a = jtj.clone();
    for i in 0..a.nrows() {
        a[(i, i)] += mu;
    }
    let chol = a.cholesky()?;
    let dp = -chol.solve(jtr);
    dp.iter().all(|x| x.is_finite()).then_some(dp)
}
