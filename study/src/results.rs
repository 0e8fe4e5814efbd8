//! The study's numbers, as written to `results.json`.

use std::collections::BTreeMap;

use serde::Serialize;

/// MAE per reference [um].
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
}

/// `{"mse_n2": {MODEL: ..}, "mae_um": {MODEL: {"nominal": .., "fast": .., "slow": ..}}}`.
#[derive(Debug, Clone, PartialEq, Serialize, Default)]
pub struct StudyResults {
    /// One-step test MSE [N^2] per model (`ideal` has none: it is not identified).
    pub mse_n2: BTreeMap<String, f64>,
    /// Tracking MAE [um] per model and reference.
    pub mae_um: BTreeMap<String, PerReference>,
}
