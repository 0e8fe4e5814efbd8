//! Which reference a closed-loop run follows: one of the paper's presets or a custom
//! back-and-forth motion, and how the controller FMU is told.

use pgnn_cosim::Value;
use pgnn_physics::identification::ExperimentConfig;
use pgnn_physics::trajectory::{BackAndForth, MotionLimits, Preset};

use crate::error::LoopError;

/// A reference of the controller FMU's internal trajectory.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Motion {
    /// `nominal`, `fast` or `slow`.
    Preset(Preset),
    /// `custom`, with these limits.
    Custom(MotionLimits),
}

impl Motion {
    /// The reference of the identification experiment `config`.
    pub fn of(config: &ExperimentConfig) -> Self {
        config
            .custom
            .map_or(Motion::Preset(config.preset), Motion::Custom)
    }

    /// The controller FMU's `trajectory` value: `nominal`, ..., `custom`.
    pub fn name(&self) -> &'static str {
        match self {
            Motion::Preset(p) => p.name(),
            Motion::Custom(_) => "custom",
        }
    }

    /// The stroke of one move \[m\].
    pub fn distance(&self) -> f64 {
        match self {
            Motion::Preset(p) => p.limits().distance,
            Motion::Custom(l) => l.distance,
        }
    }

    /// One back-and-forth cycle sampled at `ts`.
    pub fn cycle(&self, ts: f64) -> Result<BackAndForth, LoopError> {
        Ok(match self {
            Motion::Preset(p) => BackAndForth::preset(*p, ts),
            Motion::Custom(l) => BackAndForth::with_limits(*l, ts)?,
        })
    }

    /// The controller FMU's start values that select it.
    pub fn controller_start(&self) -> Vec<(&'static str, Value)> {
        let mut start = vec![("trajectory", Value::String(self.name().into()))];
        if let Motion::Custom(l) = self {
            start.extend([
                ("distance", Value::Real(l.distance)),
                ("max_velocity", Value::Real(l.velocity)),
                ("max_acceleration", Value::Real(l.acceleration)),
                ("max_jerk", Value::Real(l.jerk)),
            ]);
        }
        start
    }
}
