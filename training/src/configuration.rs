//! What a training run is given and what its restarts share: the configuration
//! ([`TrainConfig`]), the normalized data sets, the network template and the guard's bounds
//! every restart of one configuration starts from (`Setup`), and one restart's outcome
//! ([`Candidate`]). The paper's training ([`crate::train`]) and the regularized ones
//! (`regularized`) both build on them.

use pgnn_network::{Activation, Kind, MinMax, Network};
use pgnn_physics::feedforward::FrictionCompensator;
use pgnn_physics::identification::{IoData, Split};
use serde::{Deserialize, Serialize};

use crate::compliance::Compliance;
use crate::dataset::{Dataset, Normalized};
use crate::guard::{self, GuardResult};
use crate::init;
use crate::lm::{Termination, TrainLm, TrainReport};
use crate::problem::{MassFloor, NetworkProblem};
use crate::regularization::Regularization;

/// What to train.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrainConfig {
    /// Network kind.
    pub kind: Kind,
    /// Hidden activation.
    pub activation: Activation,
    /// Hidden neurons.
    pub hidden: usize,
    /// Restarts `M`.
    pub restarts: usize,
    /// Seed of the initial weights.
    pub seed: u64,
    /// The solver.
    pub solver: TrainLm,
    /// PGNN-II: keep the physics layer's mass weight positive.
    pub positive_mass: bool,
    /// PGNN-II: how its weights are regularized (Bolderman et al. 2022, Kon et al. 2022).
    pub regularization: Regularization,
    /// Impose the stability certificate: project the weights onto a Lipschitz bound in
    /// `u(t-1)` of at most this (`pgnn train --certify`, [`crate::certify`]); `None` in
    /// the paper. The paper's training only (not with a regularization).
    pub certify: Option<f64>,
    /// Pull the output towards the least-squares physics on the training points and on
    /// the operating envelope's grid ([`crate::compliance`]); `None` in the paper. With
    /// the paper's training only (not with a regularization).
    pub compliance: Option<Compliance>,
    /// PGNN-II: the weight `kappa` of the penalty on the differences of the collinear pairs'
    /// physical weights ([`crate::pair_penalty`]); `None` in the paper. With the paper's
    /// training only.
    pub pair_penalty: Option<f64>,
}

impl TrainConfig {
    /// The paper's settings: trainlm defaults, 50 restarts.
    pub fn paper(kind: Kind, activation: Activation, hidden: usize, seed: u64) -> Self {
        Self {
            kind,
            activation,
            hidden,
            restarts: 50,
            seed,
            solver: TrainLm::new(),
            positive_mass: true,
            regularization: Regularization::None,
            certify: None,
            compliance: None,
            pair_penalty: None,
        }
    }
}

/// One restart's result.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Candidate {
    /// Restart index.
    pub restart: usize,
    /// Epochs run.
    pub epochs: usize,
    /// Why it stopped.
    pub termination: Termination,
    /// Training MSE [N^2].
    pub train_mse: f64,
    /// Validation MSE [N^2].
    pub validation_mse: f64,
    /// Test MSE [N^2].
    pub test_mse: f64,
    /// The guard's findings.
    pub guard: GuardResult,
    /// The trained network.
    pub network: Network,
}

/// The normalized training, validation and test sets, and the ranges they were normalized
/// with.
pub(crate) struct Sets {
    pub(crate) input_norm: MinMax,
    pub(crate) output_norm: MinMax,
    pub(crate) train: Normalized,
    pub(crate) validation: Normalized,
    pub(crate) test: Normalized,
    pub(crate) max_force: f64,
}

fn sets(data: &IoData, split: &Split, kind: Kind) -> Sets {
    let map = kind.feature_map();
    let train = Dataset::from_io(data, map, split.train.clone());
    let (input_norm, output_norm) = train.ranges();
    let max_force = output_norm.min[0].abs().max(output_norm.max[0].abs());
    let norm = |r: std::ops::Range<usize>| {
        Dataset::from_io(data, map, r).normalized(&input_norm, &output_norm)
    };
    Sets {
        train: train.normalized(&input_norm, &output_norm),
        validation: norm(split.validation.clone()),
        test: norm(split.test.clone()),
        input_norm,
        output_norm,
        max_force,
    }
}

/// What every restart of a configuration shares: the normalized data, the network
/// template, the physics-layer start, the constraint and the guard's bounds.
pub(crate) struct Setup {
    pub(crate) sets: Sets,
    pub(crate) template: Network,
    pub(crate) physics: Option<[f64; pgnn_network::MAX_FEATURES]>,
    pub(crate) mass_floor: Option<MassFloor>,
    pub(crate) to_newton2: f64,
    pub(crate) rest_bound: f64,
    pub(crate) ts: f64,
}

impl Setup {
    pub(crate) fn new(
        data: &IoData,
        split: &Split,
        config: &TrainConfig,
        friction: &FrictionCompensator,
    ) -> Self {
        let s = sets(data, split, config.kind);
        let template = Network {
            kind: config.kind,
            activation: config.activation,
            hidden: config.hidden,
            input_norm: s.input_norm.clone(),
            output_norm: s.output_norm.clone(),
            ts: data.ts,
            params: vec![0.0; config.kind.layout(config.hidden).len()],
        };
        let physics = config.kind.feature_map().friction_compensator_weights(
            friction.m,
            friction.fv,
            friction.fc,
        );
        let mass_floor =
            (config.positive_mass && config.kind.has_physics_layer()).then(|| MassFloor {
                index: template.layout().wp(0),
                min: 1e-6,
            });
        Self {
            to_newton2: s.output_norm.gain(0).powi(2),
            rest_bound: data.holding_force_bound().unwrap_or(friction.fc.abs()),
            sets: s,
            template,
            physics,
            mass_floor,
            ts: data.ts,
        }
    }

    /// The plain data problem on the training block.
    pub(crate) fn problem(&self) -> NetworkProblem<'_> {
        NetworkProblem {
            net: &self.template,
            data: &self.sets.train,
            mass_floor: self.mass_floor,
        }
    }

    /// Restart `restart`'s initial weights (Nguyen-Widrow, physics layer at the friction
    /// compensator).
    pub(crate) fn initial_weights(&self, seed: u64, restart: usize) -> Vec<f64> {
        let mut rng = init::rng(seed, restart as u64);
        init::initial_weights(
            &self.template,
            self.physics.as_ref().map(|w| &w[..]),
            &mut rng,
        )
    }

    /// Validation MSE (normalized units) of weights `p`.
    pub(crate) fn validation_mse(&self, p: &[f64]) -> f64 {
        NetworkProblem::mse_on(&self.template, p, &self.sets.validation)
    }

    /// The candidate of a trainlm run on the data residuals with extra residuals beside
    /// them: its training MSE is the data's alone, not the augmented cost trainlm reports.
    pub(crate) fn augmented_candidate(&self, restart: usize, report: TrainReport) -> Candidate {
        let train_mse = NetworkProblem::mse_on(&self.template, &report.params, &self.sets.train);
        self.candidate(restart, report, train_mse)
    }

    /// The candidate of a finished trainlm run; `train_mse` in normalized units.
    pub(crate) fn candidate(
        &self,
        restart: usize,
        report: TrainReport,
        train_mse: f64,
    ) -> Candidate {
        let network = Network {
            params: report.params,
            ..self.template.clone()
        };
        let test_mse =
            NetworkProblem::mse_on(&network, &network.params, &self.sets.test) * self.to_newton2;
        let guard = guard::check(&network, self.ts, self.sets.max_force, self.rest_bound);
        Candidate {
            restart,
            epochs: report.epochs,
            termination: report.termination,
            train_mse: train_mse * self.to_newton2,
            validation_mse: report.validation_mse * self.to_newton2,
            test_mse,
            guard,
            network,
        }
    }
}
