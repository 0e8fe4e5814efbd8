//! The trainlm solver on standard least-squares test problems (Moré, Garbow, Hillstrom
//! 1981), with each analytic Jacobian checked against central differences.

use nalgebra::{DMatrix, DVector};
use pgnn_training::lm::{LeastSquaresProblem, Termination, TrainLm};

struct Rosenbrock;
impl LeastSquaresProblem for Rosenbrock {
    fn num_params(&self) -> usize {
        2
    }
    fn num_residuals(&self) -> usize {
        2
    }
    fn residuals(&self, p: &[f64]) -> DVector<f64> {
        DVector::from_vec(vec![10.0 * (p[1] - p[0] * p[0]), 1.0 - p[0]])
    }
    fn jacobian(&self, p: &[f64]) -> DMatrix<f64> {
        DMatrix::from_row_slice(2, 2, &[-20.0 * p[0], 10.0, -1.0, 0.0])
    }
}

struct Beale;
impl LeastSquaresProblem for Beale {
    fn num_params(&self) -> usize {
        2
    }
    fn num_residuals(&self) -> usize {
        3
    }
    fn residuals(&self, p: &[f64]) -> DVector<f64> {
        let (x, y) = (p[0], p[1]);
        DVector::from_vec(vec![
            1.5 - x * (1.0 - y),
            2.25 - x * (1.0 - y * y),
            2.625 - x * (1.0 - y * y * y),
        ])
    }
    fn jacobian(&self, p: &[f64]) -> DMatrix<f64> {
        let (x, y) = (p[0], p[1]);
        DMatrix::from_row_slice(
            3,
            2,
            &[
                -(1.0 - y),
                x,
                -(1.0 - y * y),
                2.0 * x * y,
                -(1.0 - y * y * y),
                3.0 * x * y * y,
            ],
        )
    }
}

/// Fit `a exp(b t)` to noise-free data of `a = 2.5, b = -1.3`.
struct Exponential {
    t: Vec<f64>,
    y: Vec<f64>,
}
impl Exponential {
    fn new() -> Self {
        let t: Vec<f64> = (0..40).map(|i| f64::from(i) * 0.1).collect();
        let y = t.iter().map(|t| 2.5 * (-1.3 * t).exp()).collect();
        Self { t, y }
    }
}
impl LeastSquaresProblem for Exponential {
    fn num_params(&self) -> usize {
        2
    }
    fn num_residuals(&self) -> usize {
        self.t.len()
    }
    fn residuals(&self, p: &[f64]) -> DVector<f64> {
        DVector::from_iterator(
            self.t.len(),
            self.t
                .iter()
                .zip(&self.y)
                .map(|(t, y)| p[0] * (p[1] * t).exp() - y),
        )
    }
    fn jacobian(&self, p: &[f64]) -> DMatrix<f64> {
        DMatrix::from_fn(self.t.len(), 2, |i, j| {
            let e = (p[1] * self.t[i]).exp();
            if j == 0 { e } else { p[0] * self.t[i] * e }
        })
    }
}

fn check_jacobian(problem: &dyn LeastSquaresProblem, p: &[f64]) {
    let j = problem.jacobian(p);
    for k in 0..problem.num_params() {
        let h = 1e-6 * (1.0 + p[k].abs());
        let (mut a, mut b) = (p.to_vec(), p.to_vec());
        a[k] += h;
        b[k] -= h;
        let fd = (problem.residuals(&a) - problem.residuals(&b)) / (2.0 * h);
        for i in 0..problem.num_residuals() {
            assert!(
                (fd[i] - j[(i, k)]).abs() < 1e-6 * (1.0 + fd[i].abs()),
                "J[{i},{k}]"
            );
        }
    }
}

#[test]
fn analytic_jacobians_equal_finite_differences() {
    check_jacobian(&Rosenbrock, &[-1.2, 1.0]);
    check_jacobian(&Beale, &[1.0, 1.0]);
    check_jacobian(&Exponential::new(), &[1.0, -0.5]);
}

#[test]
fn reaches_the_known_minima() {
    let solver = TrainLm::new().with_goal(1e-30).with_min_grad(1e-14);
    let cases: [(&dyn LeastSquaresProblem, Vec<f64>, [f64; 2]); 3] = [
        (&Rosenbrock, vec![-1.2, 1.0], [1.0, 1.0]),
        (&Beale, vec![1.0, 1.0], [3.0, 0.5]),
        (&Exponential::new(), vec![1.0, -0.5], [2.5, -1.3]),
    ];
    for (problem, p0, minimum) in cases {
        let report = solver.minimize(problem, p0, None);
        for (got, want) in report.params.iter().zip(minimum) {
            assert!(
                (got - want).abs() < 1e-8,
                "{:?} -> {:?} ({:?})",
                want,
                report.params,
                report.termination
            );
        }
        assert!(report.train_mse < 1e-20);
        assert!(matches!(
            report.termination,
            Termination::Goal | Termination::MinGradient | Termination::MaxMu
        ));
    }
}

#[test]
fn validation_stopping_keeps_the_best_validation_parameters() {
    // Validation MSE decreases for 3 epochs, then increases: the solver must stop after
    // max_fail = 6 increases and return the parameters of epoch 3.
    let mut calls = 0usize;
    let mut validation = |_: &[f64]| {
        calls += 1;
        let epoch = calls - 1;
        if epoch <= 3 {
            10.0 - epoch as f64
        } else {
            7.0 + epoch as f64
        }
    };
    let solver = TrainLm::new().with_min_grad(0.0);
    let report = solver.minimize(&Rosenbrock, vec![-1.2, 1.0], Some(&mut validation));
    assert_eq!(report.termination, Termination::ValidationStop);
    assert_eq!(report.best_epoch, 3);
    assert_eq!(report.epochs, 3 + 6);
    assert_eq!(report.validation_mse, 7.0);
}

#[test]
fn epochs_and_mu_limits_stop_training() {
    let report = TrainLm::new()
        .with_epochs(2)
        .minimize(&Rosenbrock, vec![-1.2, 1.0], None);
    assert_eq!(
        (report.termination, report.epochs),
        (Termination::MaxEpochs, 2)
    );
    // A problem no step can improve (already at its minimum with sse > 0) exhausts mu.
    let report = TrainLm::new()
        .with_min_grad(0.0)
        .minimize(&Flat::default(), vec![0.0], None);
    assert_eq!(report.termination, Termination::MaxMu);
    assert_eq!(report.params, vec![0.0]);
}

/// `r(p) = p - 3`: one LM step from `p` lands at `3 + (p - 3) mu / (1 + mu)`, so the
/// parameter after a step shows the `mu` the step was taken with.
struct Linear;
impl LeastSquaresProblem for Linear {
    fn num_params(&self) -> usize {
        1
    }
    fn num_residuals(&self) -> usize {
        1
    }
    fn residuals(&self, p: &[f64]) -> DVector<f64> {
        DVector::from_vec(vec![p[0] - 3.0])
    }
    fn jacobian(&self, _: &[f64]) -> DMatrix<f64> {
        DMatrix::from_vec(1, 1, vec![1.0])
    }
}

/// Already at its minimum with `sse > 0`: every trial step fails, and each trial is one
/// `sum_of_squares` call, counted.
#[derive(Default)]
struct Flat {
    trials: std::cell::Cell<usize>,
}
impl LeastSquaresProblem for Flat {
    fn num_params(&self) -> usize {
        1
    }
    fn num_residuals(&self) -> usize {
        2
    }
    fn residuals(&self, p: &[f64]) -> DVector<f64> {
        DVector::from_vec(vec![p[0] - 1.0, p[0] + 1.0])
    }
    fn jacobian(&self, _: &[f64]) -> DMatrix<f64> {
        DMatrix::from_vec(2, 1, vec![1.0, 1.0])
    }
    fn sum_of_squares(&self, p: &[f64]) -> f64 {
        self.trials.set(self.trials.get() + 1);
        self.residuals(p).norm_squared()
    }
}

/// Trial steps `Flat` takes before `mu` passes `mu_max`.
fn failed_trials(solver: TrainLm) -> usize {
    let flat = Flat::default();
    // Its gradient is zero: only min_grad 0 lets the trials run.
    let report = solver.with_min_grad(0.0).minimize(&flat, vec![0.0], None);
    assert_eq!((report.termination, report.epochs), (Termination::MaxMu, 1));
    flat.trials.get()
}

#[test]
fn the_initial_mu_sets_the_first_step() {
    let step = |mu: f64| {
        TrainLm::new()
            .with_mu(mu)
            .with_epochs(1)
            .minimize(&Linear, vec![4.0], None)
            .params[0]
    };
    assert_eq!(step(1.0), 3.5);
    assert_eq!(step(3.0), 3.75);
}

#[test]
fn mu_dec_sets_the_mu_of_the_step_after_a_success() {
    let two_steps = |mu_dec: f64| {
        TrainLm::new()
            .with_mu(1.0)
            .with_mu_dec(mu_dec)
            .with_epochs(2)
            .minimize(&Linear, vec![4.0], None)
            .params[0]
    };
    // Step 1 with mu = 1 to 3.5, step 2 with mu = mu_dec.
    assert!((two_steps(0.5) - (3.0 + 0.5 * 0.5 / 1.5)).abs() < 1e-15);
    assert!((two_steps(0.25) - (3.0 + 0.5 * 0.25 / 1.25)).abs() < 1e-15);
}

#[test]
fn mu_inc_and_mu_max_bound_the_failed_trials() {
    let solver = TrainLm::new()
        .with_mu(1.0)
        .with_mu_inc(2.0)
        .with_mu_max(8.0);
    // mu = 1, 2, 4, 8; then 16 > mu_max.
    assert_eq!(failed_trials(solver), 4);
    // mu = 1, 4; then 16.
    assert_eq!(failed_trials(solver.with_mu_inc(4.0)), 2);
    // mu = 1, 2, 4, 8, 16, 32.
    assert_eq!(failed_trials(solver.with_mu_max(32.0)), 6);
    // A first mu at mu_max stops before the first epoch.
    let report = TrainLm::new()
        .with_mu(1.0)
        .with_mu_max(1.0)
        .minimize(&Linear, vec![4.0], None);
    assert_eq!(
        (report.termination, report.epochs, report.params),
        (Termination::MaxMu, 0, vec![4.0])
    );
}

#[test]
fn max_fail_sets_how_many_validation_increases_stop_training() {
    // Validation decreases for 3 epochs, then increases for ever.
    let run = |max_fail: usize| {
        let mut calls = 0usize;
        let mut validation = |_: &[f64]| {
            calls += 1;
            let epoch = calls as f64 - 1.0;
            if epoch <= 3.0 {
                10.0 - epoch
            } else {
                7.0 + epoch
            }
        };
        TrainLm::new()
            .with_min_grad(0.0)
            .with_max_fail(max_fail)
            .minimize(&Rosenbrock, vec![-1.2, 1.0], Some(&mut validation))
    };
    for max_fail in [1, 2, 4] {
        let report = run(max_fail);
        assert_eq!(report.termination, Termination::ValidationStop);
        assert_eq!((report.best_epoch, report.epochs), (3, 3 + max_fail));
    }
}
