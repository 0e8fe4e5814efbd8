//! The restarts of a regularized PGNN-II: the physics regularization of Bolderman et al. 2022
//! with its optimized initialization and, for [`Lambda::Auto`], the L-curve; the
//! orthogonal projection of Kon et al. 2022. The candidates they return go through the usual
//! guard and selection (best validation MSE among those that pass).
//!
//! Deviation from the toolbox, stated: it restarts only at the first `lambda` of the
//! L-curve and selects by training cost; here the L-curve is one warm-started path from
//! restart 0's optimized initialization, and the `M` restarts are trained at the chosen
//! `lambda`, each from its own optimized initialization, then selected as every other
//! configuration is.

use rayon::prelude::*;

use crate::augmented::Augmented;
use crate::configuration::{Candidate, Setup, TrainConfig};
use crate::decomposition::Decomposition;
use crate::lcurve;
use crate::lm::TrainLm;
use crate::orthogonal::{OrthogonalPenalty, PhysicsBasis};
use crate::physics_penalty::{PhysicsPenalty, PhysicsScaling, Regularized, optimized_init};
use crate::problem::NetworkProblem;
use crate::regularization::{LCurve, LCurvePoint, Lambda, Regularization};

/// The candidates of `config` (a regularized PGNN-II) and, for [`Lambda::Auto`], the L-curve.
pub(crate) fn train(
    setup: &Setup,
    config: &TrainConfig,
    progress: &(dyn Fn() + Sync),
) -> (Vec<Candidate>, Option<LCurve>) {
    match config.regularization {
        Regularization::Physics { lambda } => physics(setup, config, lambda, progress),
        Regularization::Orthogonal { beta } => (orthogonal(setup, config, beta, progress), None),
        Regularization::None => unreachable!("plain training is train::train's"),
    }
}

/// The penalty of Bolderman et al. 2022 for this setup at weight `lambda`: `theta*` the friction compensator
/// in normalized units, `MSE*` its normalized training MSE.
pub(crate) fn physics_penalty(setup: &Setup, lambda: f64) -> PhysicsPenalty {
    let t = &setup.template;
    let l = t.layout();
    let physics = setup
        .physics
        .as_ref()
        .expect("PGNN-II has the friction compensator's start");
    let (theta_star, bias) = t.normalized_linear(&physics[..l.inputs]);
    let mut p_star = vec![0.0; l.len()];
    for (i, w) in theta_star.iter().enumerate() {
        p_star[l.wp(i)] = *w;
    }
    p_star[l.b2()] = bias;
    let mse_star = NetworkProblem::mse_on(t, &p_star, &setup.sets.train);
    let scaling = PhysicsScaling::new(&theta_star, mse_star);
    PhysicsPenalty::new(t, scaling, lambda, setup.sets.train.len())
}

/// trainlm for the physics regularization: `min_grad` applies to the gradient of the cost in
/// N^2 ([`crate::physics_penalty`]), i.e. `min_grad / g_u^2` on the normalized one trainlm
/// sees. Why: the optimized initialization starts where the gradient in the output and
/// physics weights is zero and the hidden layer's is scaled by the small output weights, so
/// in normalized units (about 1e-5 N^2 per unit) trainlm would stop at epoch 0 and never
/// train the hidden layer.
fn physics_solver(setup: &Setup, config: &TrainConfig) -> TrainLm {
    let solver = config.solver;
    solver.with_min_grad(solver.min_grad() / setup.to_newton2)
}

fn regularized<'a>(setup: &'a Setup, penalty: &PhysicsPenalty, lambda: f64) -> Regularized<'a> {
    Augmented {
        data: setup.problem(),
        extra: penalty.with_lambda(lambda),
    }
}

fn physics(
    setup: &Setup,
    config: &TrainConfig,
    lambda: Lambda,
    progress: &(dyn Fn() + Sync),
) -> (Vec<Candidate>, Option<LCurve>) {
    let penalty = physics_penalty(setup, 0.0);
    let (lambda, lcurve) = match lambda {
        Lambda::Fixed(x) => (x, None),
        Lambda::Auto => {
            let curve = l_curve(setup, config, &penalty);
            (curve.lambda(), Some(curve))
        }
    };
    let solver = physics_solver(setup, config);
    let candidates = (0..config.restarts)
        .into_par_iter()
        .map(|restart| {
            let problem = regularized(setup, &penalty, lambda);
            let p0 = optimized_init(&problem, setup.initial_weights(config.seed, restart));
            let mut validation = |p: &[f64]| setup.validation_mse(p);
            let report = solver.minimize(&problem, p0, Some(&mut validation));
            let candidate = setup.augmented_candidate(restart, report);
            progress();
            candidate
        })
        .collect();
    (candidates, lcurve)
}

/// One training per `lambda` of [`lcurve::lambdas`], by increasing `lambda`, the first from
/// restart 0's initial weights, each later one warm-started from the previous one's
/// weights; before each, the optimized initialization's solve for the output and physics
/// weights at that `lambda` (with the hidden layer as warm-started: without it, a trainlm
/// that stops on validation at once would leave every point where the first one ended);
/// trainlm with validation stopping as for the restarts.
fn l_curve(setup: &Setup, config: &TrainConfig, penalty: &PhysicsPenalty) -> LCurve {
    let lambdas = lcurve::lambdas();
    let solver = physics_solver(setup, config);
    let mut p = setup.initial_weights(config.seed, 0);
    let mut points = Vec::with_capacity(lambdas.len());
    for &lambda in &lambdas {
        let problem = regularized(setup, penalty, lambda);
        let mut validation = |q: &[f64]| setup.validation_mse(q);
        p = solver
            .minimize(&problem, optimized_init(&problem, p), Some(&mut validation))
            .params;
        points.push(LCurvePoint {
            lambda,
            data_fit: NetworkProblem::mse_on(&setup.template, &p, &setup.sets.train)
                * setup.to_newton2,
            penalty: problem.extra.penalty(&p),
        });
    }
    let chosen = lcurve::corner(&points);
    LCurve { points, chosen }
}

fn orthogonal(
    setup: &Setup,
    config: &TrainConfig,
    beta: f64,
    progress: &(dyn Fn() + Sync),
) -> Vec<Candidate> {
    let split = Decomposition::new(&setup.template);
    let basis = PhysicsBasis::new(&split, &setup.sets.train);
    (0..config.restarts)
        .into_par_iter()
        .map(|restart| {
            let problem = Augmented {
                data: setup.problem(),
                extra: OrthogonalPenalty {
                    net: &setup.template,
                    data: &setup.sets.train,
                    split: split.clone(),
                    basis: &basis,
                    beta,
                },
            };
            let p0 = setup.initial_weights(config.seed, restart);
            let mut validation = |p: &[f64]| setup.validation_mse(p);
            let report = config.solver.minimize(&problem, p0, Some(&mut validation));
            let candidate = setup.augmented_candidate(restart, report);
            progress();
            candidate
        })
        .collect()
}
