//! The study's numbers, as written to `results.json`.

use std::collections::BTreeMap;

use serde::Serialize;

use pgnn_models::Certificate;
use pgnn_training::regularization::LCurve;

use crate::drift::Drift;

use crate::training::SelectionRule;

/// MAE per reference \[um\].
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PerReference {
    /// Nominal reference.
    pub nominal: f64,
    /// Fast reference.
    pub fast: f64,
    /// Slow reference.
    pub slow: f64,
}

impl PerReference {
    /// By preset name.
    pub fn get(&self, preset: &str) -> f64 {
        match preset {
            "nominal" => self.nominal,
            "fast" => self.fast,
            _ => self.slow,
        }
    }

    /// Per reference the smaller MAE of `self` and `other`.
    pub fn better_of(&self, other: &PerReference) -> PerReference {
        PerReference {
            nominal: self.nominal.min(other.nominal),
            fast: self.fast.min(other.fast),
            slow: self.slow.min(other.slow),
        }
    }
}

/// One selection rule's choice for one configuration and how that model then does.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RuleChoice {
    /// The restart selected.
    pub restart: usize,
    /// Its closed-loop MAE on the identification reference \[um\], what the closed-loop
    /// rule compares (`None`: not run, e.g. rejected by the guard).
    pub nominal_selection_mae_um: Option<f64>,
    /// Its one-step test MSE [N^2].
    pub test_mse_n2: f64,
    /// Its tracking MAE \[um\] on the three references.
    pub mae_um: PerReference,
}

/// What the two selection rules chose for one configuration.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SelectionResult {
    /// The rule whose choice is in the tables (`mse_n2`, `mae_um`).
    pub rule: SelectionRule,
    /// Best validation MSE among the candidates passing the guard.
    pub by_validation: RuleChoice,
    /// Lowest closed-loop MAE on the identification reference among them (`None`
    /// without a plant).
    pub by_closed_loop: Option<RuleChoice>,
}

/// `{"mse_n2": {MODEL: ..}, "mae_um": {MODEL: {"nominal": .., "fast": .., "slow": ..}},
/// "selection": {CONFIGURATION: {..}}}`.
#[derive(Debug, Clone, PartialEq, Serialize, Default)]
pub struct StudyResults {
    /// One-step test MSE [N^2] per model (`ideal` has none: it is not identified).
    pub mse_n2: BTreeMap<String, f64>,
    /// Tracking MAE \[um\] per model and reference.
    pub mae_um: BTreeMap<String, PerReference>,
    /// Per network configuration, what each selection rule chose.
    #[serde(skip_serializing_if = "BTreeMap::is_empty")]
    pub selection: BTreeMap<String, SelectionResult>,
    /// Per regularized configuration, its L-curve and the lambda chosen (extended study).
    #[serde(skip_serializing_if = "BTreeMap::is_empty")]
    pub lcurves: BTreeMap<String, LCurve>,
    /// The stability certificate of every model's recursion (after Bolderman et al. 2023; extended study).
    #[serde(skip_serializing_if = "BTreeMap::is_empty")]
    pub certificates: BTreeMap<String, Certificate>,
    /// The physics-layer parameters of every PGNN-II beside the true and least-squares
    /// ones (extended study).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub drift: Option<Drift>,
    /// Per x configuration, the `gamma_ZE` values trained and chosen (`--extrapolation`).
    #[serde(skip_serializing_if = "BTreeMap::is_empty")]
    pub gamma: BTreeMap<String, GammaChoice>,
}

/// How an x configuration's `gamma_ZE` was chosen: the closed-loop score over the
/// envelope's motions of the restart selected at each value, and the value kept.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GammaChoice {
    /// The values trained.
    pub gammas: Vec<f64>,
    /// The selected restart's closed-loop score \[um\] at each (`None`: no restart scored).
    pub scores_um: Vec<Option<f64>>,
    /// The value kept.
    pub chosen: f64,
}
