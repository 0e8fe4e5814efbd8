//! Tracking evaluation of a feedforward: one back-and-forth motion of a preset in the
//! closed loop without dither, and its mean absolute error (the paper's MAE).

use crate::closed_loop::{ClosedLoop, Reference, Trace};
use crate::error::ParameterError;
use crate::feedback::{FeedbackController, FeedbackSettings};
use crate::feedforward::InverseModel;
use crate::params::PlantParams;
use crate::plant::{IntegratorConfig, Plant, PlantState};
use crate::trajectory::{BackAndForth, Preset};

/// Runs `cycles` back-and-forth motions of `preset` with feedforward `model` and the
/// feedback of `feedback`.
pub fn track<M: InverseModel>(
    plant: &PlantParams,
    integrator: IntegratorConfig,
    feedback: &FeedbackSettings,
    model: M,
    preset: Preset,
    cycles: u64,
    ts: f64,
) -> Result<Trace, ParameterError> {
    let cycle = BackAndForth::preset(preset, ts);
    let reference = Reference::new(cycle.positions(cycles));
    let n = reference.len();
    let plant = Plant::new(plant.clone(), integrator, ts, PlantState { y: 0.0, v: 0.0 })?;
    let feedback = FeedbackController::new(feedback, ts)?;
    let mut lp = ClosedLoop::new(plant, feedback, model, reference);
    Ok(lp.run(n))
}

/// Mean absolute tracking error over one back-and-forth motion of `preset` with the
/// paper's feedback \[m\].
pub fn tracking_mae<M: InverseModel>(
    plant: &PlantParams,
    model: M,
    preset: Preset,
    ts: f64,
) -> Result<f64, ParameterError> {
    let trace = track(
        plant,
        IntegratorConfig::default(),
        &FeedbackSettings::PAPER,
        model,
        preset,
        1,
        ts,
    )?;
    Ok(trace.mae(0..trace.len()))
}
