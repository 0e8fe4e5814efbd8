//! Training one network configuration: `M` seeded restarts of trainlm across all cores,
//! the spread over restarts, and the selection (best validation MSE among the candidates
//! that pass the [`guard`](crate::guard)).

use pgnn_models::{FeedforwardModel, LearnedModel, TrainingRecord};
use pgnn_network::{Activation, Kind, MinMax, Network};
use pgnn_physics::feedforward::FrictionCompensator;
use pgnn_physics::identification::{IoData, Split};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

use crate::certify::Certified;
use crate::dataset::{Dataset, Normalized};
use crate::guard::{self, GuardResult};
use crate::init;
use crate::lm::{Termination, TrainLm};
use crate::problem::{MassFloor, NetworkProblem};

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
    /// Impose the stability certificate: project the weights onto a Lipschitz bound in
    /// `u(t-1)` of at most this (`pgnn train --certify`, [`crate::certify`]); `None` in
    /// the paper.
    pub certify: Option<f64>,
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
            certify: None,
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

/// The outcome of training one configuration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Training {
    /// Every restart, in restart order.
    pub candidates: Vec<Candidate>,
    /// Index of the selected candidate (best validation among those passing the guard;
    /// best validation overall if none passes).
    pub selected: usize,
    /// Index of the best validation MSE, guard ignored (what plain selection would pick).
    pub best_validation: usize,
    /// SHA-256 of the identification data (inputs and outputs, little-endian bits).
    pub data_hash: String,
}

impl Training {
    /// The model file of the selected candidate.
    pub fn model_file(&self, config: &TrainConfig) -> FeedforwardModel {
        let best = self.best();
        let record = TrainingRecord {
            data_hash: self.data_hash.clone(),
            seed: config.seed,
            restarts: config.restarts,
            restart: best.restart,
            epochs: best.epochs,
            termination: best.termination.name().into(),
            train_mse: best.train_mse,
            validation_mse: best.validation_mse,
            test_mse: best.test_mse,
            guard_passed: best.guard.passed(),
        };
        FeedforwardModel::learned(LearnedModel::new(best.network.clone(), record))
    }

    /// The selected candidate.
    pub fn best(&self) -> &Candidate {
        &self.candidates[self.selected]
    }

    /// How many candidates the guard rejected.
    pub fn rejected(&self) -> usize {
        self.candidates.iter().filter(|c| !c.guard.passed()).count()
    }
}

/// Hash of the data a model was trained on, for its model file.
pub fn data_hash(data: &IoData) -> String {
    let mut h = Sha256::new();
    for x in data.u.iter().chain(&data.y) {
        h.update(x.to_bits().to_le_bytes());
    }
    h.update(data.ts.to_bits().to_le_bytes());
    h.finalize().iter().map(|b| format!("{b:02x}")).collect()
}

struct Sets {
    input_norm: MinMax,
    output_norm: MinMax,
    train: Normalized,
    validation: Normalized,
    test: Normalized,
    max_force: f64,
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

/// Trains `config` on the identification `data`; `friction` is the least-squares friction
/// compensator (PGNN-II's start). `progress` is called once per finished restart.
pub fn train(
    data: &IoData,
    split: &Split,
    config: &TrainConfig,
    friction: &FrictionCompensator,
    progress: &(dyn Fn() + Sync),
) -> Training {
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
    let mass_floor = (config.positive_mass && config.kind.has_physics_layer()).then(|| MassFloor {
        index: template.layout().wp(0),
        min: 1e-6,
    });
    let to_newton2 = s.output_norm.gain(0).powi(2);
    let rest_bound = data.holding_force_bound().unwrap_or(friction.fc.abs());
    let candidates: Vec<Candidate> = (0..config.restarts)
        .into_par_iter()
        .map(|restart| {
            let mut rng = init::rng(config.seed, restart as u64);
            let p0 = init::initial_weights(&template, physics.as_ref().map(|w| &w[..]), &mut rng);
            let problem = NetworkProblem {
                net: &template,
                data: &s.train,
                mass_floor,
            };
            let mut validation = |p: &[f64]| NetworkProblem::mse_on(&template, p, &s.validation);
            let report = match config.certify {
                Some(max_lipschitz) => {
                    let certified = Certified {
                        inner: &problem,
                        net: &template,
                        max_lipschitz,
                    };
                    config
                        .solver
                        .minimize(&certified, p0, Some(&mut validation))
                }
                None => config.solver.minimize(&problem, p0, Some(&mut validation)),
            };
            let network = Network {
                params: report.params.clone(),
                ..template.clone()
            };
            let test_mse = NetworkProblem::mse_on(&network, &network.params, &s.test) * to_newton2;
            let guard = guard::check(&network, data.ts, s.max_force, rest_bound);
            progress();
            Candidate {
                restart,
                epochs: report.epochs,
                termination: report.termination,
                train_mse: report.train_mse * to_newton2,
                validation_mse: report.validation_mse * to_newton2,
                test_mse,
                guard,
                network,
            }
        })
        .collect();
    let by_validation = |a: &&Candidate, b: &&Candidate| {
        a.validation_mse
            .total_cmp(&b.validation_mse)
            .then(a.restart.cmp(&b.restart))
    };
    let best_validation = candidates
        .iter()
        .min_by(by_validation)
        .map_or(0, |c| c.restart);
    let selected = candidates
        .iter()
        .filter(|c| c.guard.passed())
        .min_by(by_validation)
        .map_or(best_validation, |c| c.restart);
    Training {
        candidates,
        selected,
        best_validation,
        data_hash: data_hash(data),
    }
}
