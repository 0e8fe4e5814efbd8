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
    struct Flat;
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
    }
    let report = TrainLm::new()
        .with_min_grad(0.0)
        .minimize(&Flat, vec![0.0], None);
    assert_eq!(report.termination, Termination::MaxMu);
    assert_eq!(report.params, vec![0.0]);
}
