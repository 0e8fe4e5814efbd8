//! Training one network configuration: `M` seeded restarts of trainlm across all cores,
//! the spread over restarts, and the selection (best validation MSE among the candidates
//! that pass the [`guard`](crate::guard)).

use pgnn_models::{FeedforwardModel, LearnedModel, TrainingRecord};
use pgnn_network::Network;
use pgnn_physics::feedforward::FrictionCompensator;
use pgnn_physics::identification::{IoData, Split};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

use crate::augmented::Augmented;
use crate::certify::Certified;
use crate::compliance::{ComplianceResiduals, ComplianceSet};
use crate::configuration::Setup;
pub use crate::configuration::{Candidate, TrainConfig};
use crate::kernel::{ConstantBlock, Exec};
use crate::lm::{LeastSquaresProblem, TrainReport, Validation};
use crate::pair_penalty::PairPenalty;
use crate::prepared::PreparedProblem;
use crate::problem::NetworkProblem;
use crate::regularization::{LCurve, Regularization};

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
    /// The L-curve, when `lambda` was chosen by it ([`Lambda::Auto`](crate::regularization::Lambda::Auto)).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lcurve: Option<LCurve>,
}

impl Training {
    /// The model file of the selected candidate.
    pub fn model_file(&self, config: &TrainConfig) -> FeedforwardModel {
        self.model_file_of(config, self.selected)
    }

    /// The model file of candidate `index` (a restart another rule selects, say).
    pub fn model_file_of(&self, config: &TrainConfig, index: usize) -> FeedforwardModel {
        let best = &self.candidates[index];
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
            regularization: config
                .regularization
                .record(self.lcurve.as_ref().map(LCurve::lambda)),
            compliance: config.compliance.map(|c| c.record()),
            pair_penalty: config.pair_penalty,
            identification: None,
            prefilter: None,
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

    /// Why the selected candidate must not become a model file, if it must not: a
    /// non-finite training, validation or test MSE (JSON has no NaN: it would be written
    /// as null and never load again).
    pub fn non_finite_loss(&self) -> Option<String> {
        let best = self.best();
        [
            ("training", best.train_mse),
            ("validation", best.validation_mse),
            ("test", best.test_mse),
        ]
        .into_iter()
        .find(|(_, x)| !x.is_finite())
        .map(|(what, x)| {
            format!(
                "the selected restart {} has a non-finite {what} MSE ({x})",
                best.restart
            )
        })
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

/// Indices of the selected candidate (best validation among those passing the guard, best
/// validation overall if none passes) and of the best validation MSE.
pub(crate) fn select(candidates: &[Candidate]) -> (usize, usize) {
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
    (selected, best_validation)
}

/// Trains `config` on the identification `data`; `friction` is the least-squares friction
/// compensator (PGNN-II's start). `progress` is called once per finished restart.
///
/// # Panics
/// If `config.regularization` does not fit the kind or has an unusable weight
/// ([`Regularization::validate`]; check it first).
pub fn train(
    data: &IoData,
    split: &Split,
    config: &TrainConfig,
    friction: &FrictionCompensator,
    progress: &(dyn Fn() + Sync),
) -> Training {
    if let Err(e) = config.regularization.validate(config.kind) {
        panic!("{e}");
    }
    if let Some(Err(e)) = config.compliance.map(|c| c.validate()) {
        panic!("{e}");
    }
    if let Some(kappa) = config.pair_penalty {
        assert!(
            kappa >= 0.0 && kappa.is_finite() && config.kind.has_physics_layer(),
            "the pair penalty needs PGNN-II and a finite kappa >= 0, got {kappa} for {}",
            config.kind.name()
        );
    }
    let extra = config.compliance.is_some() || config.pair_penalty.is_some();
    assert!(
        !extra || config.regularization == Regularization::None,
        "compliance and the pair penalty go with the paper's training only"
    );
    let setup = Setup::new(data, split, config, friction);
    let (candidates, lcurve) = match config.regularization {
        Regularization::None if extra => {
            let set = config.compliance.map(|c| {
                ComplianceSet::new(
                    &c,
                    config.kind.feature_map(),
                    (&setup.sets.input_norm, &setup.sets.output_norm),
                    data,
                    split.train.clone(),
                    friction,
                )
            });
            (augmented(&setup, config, set.as_ref(), progress), None)
        }
        Regularization::None => (plain(&setup, config, progress), None),
        _ => crate::regularized::train(&setup, config, progress),
    };
    let (selected, best_validation) = select(&candidates);
    Training {
        candidates,
        selected,
        best_validation,
        data_hash: data_hash(data),
        lcurve,
    }
}

/// The paper's restarts.
fn plain(setup: &Setup, config: &TrainConfig, progress: &(dyn Fn() + Sync)) -> Vec<Candidate> {
    // At least as many restarts as threads: one restart per thread, each pass over the
    // data serial (no synchronisation inside an epoch); fewer: passes split over threads.
    // Either way the sums are added in the same chunk order, so the bits are the same.
    let exec = if config.restarts >= rayon::current_num_threads() {
        Exec::Serial
    } else {
        Exec::Parallel
    };
    // PGNN-II's physics block of J'J (its columns are the inputs) is the same every epoch.
    let constant = setup
        .template
        .layout()
        .linear
        .then(|| ConstantBlock::new(&setup.sets.train.columns, Exec::Parallel));
    (0..config.restarts)
        .into_par_iter()
        .with_max_len(1)
        .map(|restart| {
            let p0 = setup.initial_weights(config.seed, restart);
            let problem = PreparedProblem {
                problem: setup.problem(),
                exec,
                constant: constant.as_ref(),
            };
            let mut validation = |p: &[f64]| {
                NetworkProblem::mse_on_with(&setup.template, p, &setup.sets.validation, exec)
            };
            let report = minimize(config, &setup.template, &problem, p0, &mut validation);
            let train_mse = report.train_mse;
            let candidate = setup.candidate(restart, report, train_mse);
            progress();
            candidate
        })
        .collect()
}

/// The restarts with extra residuals beside the data's: the compliance ([`crate::compliance`])
/// on `set`, the pair penalty ([`crate::pair_penalty`]) when `config.pair_penalty` says so;
/// certified as the plain ones when `config.certify` says so.
fn augmented(
    setup: &Setup,
    config: &TrainConfig,
    set: Option<&ComplianceSet>,
    progress: &(dyn Fn() + Sync),
) -> Vec<Candidate> {
    (0..config.restarts)
        .into_par_iter()
        .with_max_len(1)
        .map(|restart| {
            let p0 = setup.initial_weights(config.seed, restart);
            let compliance = set.map(|set| ComplianceResiduals {
                net: &setup.template,
                set,
            });
            let pairs = config
                .pair_penalty
                .map(|kappa| PairPenalty::new(&setup.template, kappa, setup.sets.train.len()));
            let problem = Augmented {
                data: setup.problem(),
                extra: (compliance, pairs),
            };
            let mut validation = |p: &[f64]| setup.validation_mse(p);
            let report = minimize(config, &setup.template, &problem, p0, &mut validation);
            let candidate = setup.augmented_candidate(restart, report);
            progress();
            candidate
        })
        .collect()
}

/// trainlm on `problem` from `p0` with validation stopping, the weights projected onto the
/// stability certificate after every step when `config.certify` says so.
fn minimize<P: LeastSquaresProblem>(
    config: &TrainConfig,
    net: &Network,
    problem: &P,
    p0: Vec<f64>,
    validation: Validation<'_>,
) -> TrainReport {
    match config.certify {
        Some(max_lipschitz) => {
            let certified = Certified {
                inner: problem,
                net,
                max_lipschitz,
            };
            config.solver.minimize(&certified, p0, Some(validation))
        }
        None => config.solver.minimize(problem, p0, Some(validation)),
    }
}
