//! The model file of a learned feedforward: the network (kind, activation, weights,
//! normalization, sample time), its input names, and how it was trained.

use pgnn_network::Network;
use serde::{Deserialize, Serialize};

use crate::Certificate;

/// The most hidden neurons a model file may declare: far above any network worth running
/// at 10 kHz (the paper's have 2 and 4), far below sizes whose arithmetic could overflow.
pub const MAX_HIDDEN: usize = 4096;

/// Where a learned model came from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrainingRecord {
    /// SHA-256 of the identification data (`u` and `y` bits, and `ts`).
    pub data_hash: String,
    /// Seed of the initial weights.
    pub seed: u64,
    /// Restarts trained.
    pub restarts: usize,
    /// The restart this model is.
    pub restart: usize,
    /// Its epochs.
    pub epochs: usize,
    /// Why its training stopped.
    pub termination: String,
    /// Training MSE [N^2].
    pub train_mse: f64,
    /// Validation MSE [N^2].
    pub validation_mse: f64,
    /// Test MSE [N^2].
    pub test_mse: f64,
    /// Whether it passed the selection guard (bounded recursion, quiet at rest).
    pub guard_passed: bool,
    /// The regularization it was trained with (PGNN-II; Bolderman et al. 2022, Kon et al. 2022); absent for plain
    /// training, so that files of plain models stay as they were and older files load.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub regularization: Option<RegularizationRecord>,
    /// The physics-compliance regularization it was trained with (docs "Off the training
    /// motion"); absent when none, so that older files load and stay as they were.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub compliance: Option<ComplianceRecord>,
    /// The weight `kappa` of the penalty on the collinear pairs' weight differences it was
    /// trained with (PGNN-II); absent when none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pair_penalty: Option<f64>,
    /// The identification data it was trained on, in words, when they were not the
    /// paper's experiment (e.g. the envelope identification); informative.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub identification: Option<String>,
    /// The zero-phase low-pass filter applied to the identification data before training
    /// (docs/measurement.md); absent when the data were used as they were.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub prefilter: Option<PrefilterRecord>,
}

/// The zero-phase filter a model's training data went through. Informative: inference
/// does not use it (the feedforward sees the reference, not measured data).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PrefilterRecord {
    /// The filter and the signals it filtered.
    pub method: String,
    /// Order of one pass.
    pub order: u32,
    /// Cutoff \[Hz\].
    pub cutoff_hz: f64,
    /// Why it was applied: set by the user, or the automatic rule and what it saw.
    pub rule: String,
}

/// How a model was pulled towards the least-squares physics (PGNN-Toolbox's cost
/// function): the weights of the two blocks and the envelope whose grid is the
/// extrapolation set. Informative: inference does not use it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ComplianceRecord {
    /// `gamma_ZN`: compliance on the training points.
    pub gamma_data: f64,
    /// `gamma_ZE`: compliance on the envelope's grid.
    pub gamma_envelope: f64,
    /// The envelope's speed limit [m/s].
    pub envelope_velocity: f64,
    /// The envelope's acceleration limit [m/s^2].
    pub envelope_acceleration: f64,
    /// The envelope's stroke `[min, max]` \[m\].
    pub envelope_position: [f64; 2],
    /// Grid points per axis (position, velocity, acceleration).
    pub grid_points_per_axis: usize,
}

/// How a regularized PGNN-II was trained: the method and its weight, as the model file
/// records it (`{"method": "physics", "lambda": 0.01, "l_curve": true}` or
/// `{"method": "orthogonal", "beta": 1.0}`). Informative: inference does not use it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "method", rename_all = "snake_case", deny_unknown_fields)]
pub enum RegularizationRecord {
    /// Physics-layer weights towards the least-squares physics, network weights towards
    /// zero (Bolderman et al. 2022).
    Physics {
        /// The weight `lambda` trained with.
        lambda: f64,
        /// Whether `lambda` was chosen at the corner of an L-curve.
        l_curve: bool,
    },
    /// The network's output in the span of the physics regressor penalized (Kon et al.
    /// 2022).
    Orthogonal {
        /// The weight `beta` trained with.
        beta: f64,
    },
}

impl TrainingRecord {
    /// The record of weights that were set rather than trained (examples, tests, what-if
    /// studies of a certificate or a drift): no data (`data_hash` empty), no restart or
    /// epoch, termination `set by hand`, MSEs 0 (not measured), guard not run (`false`).
    pub fn set_by_hand() -> Self {
        Self {
            data_hash: String::new(),
            seed: 0,
            restarts: 0,
            restart: 0,
            epochs: 0,
            termination: "set by hand".into(),
            train_mse: 0.0,
            validation_mse: 0.0,
            test_mse: 0.0,
            guard_passed: false,
            regularization: None,
            compliance: None,
            pair_penalty: None,
            identification: None,
            prefilter: None,
        }
    }
}

/// A trained network and its record.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LearnedModel {
    /// The inputs, by name, in order (informative; checked against the kind on load).
    pub features: Vec<String>,
    /// The network.
    pub network: Network,
    /// How it was trained.
    pub training: TrainingRecord,
    /// The stability certificate of its recursion (after Bolderman et al. 2023), for people and other tools
    /// reading the file. Optional, so files from before it load; never trusted: on load
    /// it is recomputed from the weights and a file whose claim differs is refused
    /// ([`LearnedModel::check`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub certificate: Option<Certificate>,
}

impl LearnedModel {
    /// A model file entry for `network`.
    pub fn new(network: Network, training: TrainingRecord) -> Self {
        let features = network
            .kind
            .feature_map()
            .names()
            .iter()
            .map(|s| (*s).to_owned())
            .collect();
        let certificate = Some(Certificate::of_network(&network));
        Self {
            features,
            network,
            training,
            certificate,
        }
    }

    /// Checks the network against its declared kind and inputs. The sizes come from the
    /// file, so they are bounded and counted with checked arithmetic before the network's
    /// own validation computes with them (a `hidden` near 2^63 would wrap the parameter
    /// count to a small number and pass). A stored certificate must be the one the
    /// weights give: a file that claims another bound, or certifies a model that is not,
    /// is refused rather than warned about, since a wrong stability claim means the file
    /// was edited or written by something broken, and other tools read the claim.
    pub fn check(&self, kind: &str) -> Result<(), String> {
        let hidden = self.network.hidden;
        if hidden > MAX_HIDDEN {
            return Err(format!(
                "{hidden} hidden neurons, more than the {MAX_HIDDEN} a model file may have"
            ));
        }
        let expected = self.network.layout().checked_len();
        if expected != Some(self.network.params.len()) {
            return Err(format!(
                "{} network with {hidden} hidden neurons needs {} parameters, got {}",
                self.network.kind.name(),
                expected.map_or("more than usize::MAX".into(), |n| n.to_string()),
                self.network.params.len()
            ));
        }
        self.network.validate().map_err(|e| e.to_string())?;
        if self.network.kind.name() != kind {
            return Err(format!(
                "the file's kind is `{kind}` but its network is `{}`",
                self.network.kind.name()
            ));
        }
        let names = self.network.kind.feature_map().names();
        if self.features.len() != names.len()
            || self.features.iter().zip(names).any(|(a, b)| a != b)
        {
            return Err(format!(
                "inputs {:?} do not match the {kind} inputs {names:?}",
                self.features
            ));
        }
        if let Some(stored) = &self.certificate {
            let actual = Certificate::of_network(&self.network);
            if !actual.matches(stored) {
                return Err(format!(
                    "its certificate claims L = {} ({}), but its weights give L = {} ({}); \
                     remove the `certificate` field to load the weights anyway",
                    stored.lipschitz_u_prev,
                    verdict(stored.certified),
                    actual.lipschitz_u_prev,
                    verdict(actual.certified)
                ));
            }
        }
        Ok(())
    }
}

fn verdict(certified: bool) -> &'static str {
    if certified {
        "certified"
    } else {
        "not certified"
    }
}
