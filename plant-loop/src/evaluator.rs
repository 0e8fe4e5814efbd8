//! How the study simulates: the identification experiment and the tracking runs, behind
//! one trait so the study does not know whether a loop runs through FMUs or in process.

use pgnn_models::FeedforwardModel;
use pgnn_physics::closed_loop::{ClosedLoop, Reference, Trace};
use pgnn_physics::feedback::{FeedbackController, FeedbackSettings};
use pgnn_physics::identification::{ExperimentConfig, IoData, run_experiment};
use pgnn_physics::params::{PlantParams, TS};
use pgnn_physics::plant::Plant;
use pgnn_physics::trajectory::{BackAndForth, Preset};

use crate::error::LoopError;
use crate::motion::Motion;
use crate::plant_loop::PlantLoop;

/// Runs the study's simulations.
pub trait Evaluator: Sync {
    /// A short description for the report ("FMUs co-simulated by the pgnn master").
    fn describe(&self) -> String;

    /// The identification experiment: the closed loop with feedback only and the dither of
    /// `config` on the plant input; returns the sampled plant input and output.
    fn identify(&self, config: &ExperimentConfig) -> Result<IoData, LoopError>;

    /// Makes whatever `track` needs for the model `name` (e.g. its controller FMU). Called
    /// once per model, before any `track` of it; the tracking runs may then go in parallel.
    fn prepare(&self, _name: &str, _model: &FeedforwardModel) -> Result<(), LoopError> {
        Ok(())
    }

    /// One back-and-forth motion of `preset` with feedforward `model`, no dither.
    /// `name` names the model (for FMU files and messages).
    fn track(
        &self,
        name: &str,
        model: &FeedforwardModel,
        preset: Preset,
    ) -> Result<Trace, LoopError>;

    /// The closed-loop selection's score of a candidate `model` (named `name` in files
    /// and messages, no `prepare` needed): its tracking MAE \[um\] over one
    /// back-and-forth motion of `motion`, the identification reference, no dither;
    /// infinite when the run diverges.
    fn score(
        &self,
        name: &str,
        model: &FeedforwardModel,
        motion: &Motion,
    ) -> Result<f64, LoopError>;
}

/// The MAE \[um\] of a finished run, infinite for one that diverged; other errors stay
/// errors.
pub fn mae_or_diverged(run: Result<Trace, LoopError>) -> Result<f64, LoopError> {
    match run {
        Ok(trace) => Ok(trace.mae_um()),
        Err(LoopError::Diverged { .. }) => Ok(f64::INFINITY),
        Err(e) => Err(e),
    }
}

/// The in-process closed loop of `pgnn-physics` (no FMI).
#[derive(Debug, Clone)]
pub struct InProcess {
    /// The plant.
    pub plant: PlantParams,
    /// The feedback of the tracking runs (the identification takes its own from its
    /// [`ExperimentConfig`]).
    pub feedback: FeedbackSettings,
}

impl Evaluator for InProcess {
    fn describe(&self) -> String {
        "the in-process closed loop (pgnn-physics, no FMI)".into()
    }

    fn identify(&self, config: &ExperimentConfig) -> Result<IoData, LoopError> {
        Ok(run_experiment(&self.plant, config)?)
    }

    fn track(
        &self,
        _name: &str,
        model: &FeedforwardModel,
        preset: Preset,
    ) -> Result<Trace, LoopError> {
        self.run(model, BackAndForth::preset(preset, TS))
    }

    fn score(
        &self,
        _name: &str,
        model: &FeedforwardModel,
        motion: &Motion,
    ) -> Result<f64, LoopError> {
        let trace = self.run(model, motion.cycle(TS)?)?;
        // The co-simulation stops a run whose error leaves the divergence bound; here the
        // run goes on, so the same bound is applied to the finished trace.
        let bound = PlantLoop::bound(motion.distance());
        if trace.e.iter().any(|e| !(e.abs() <= bound)) {
            return Ok(f64::INFINITY);
        }
        mae_or_diverged(Ok(trace))
    }
}

impl InProcess {
    fn run(&self, model: &FeedforwardModel, cycle: BackAndForth) -> Result<Trace, LoopError> {
        let reference = Reference::new(cycle.positions(1));
        let n = reference.len();
        let plant = Plant::nominal(self.plant.clone())?;
        let feedback = FeedbackController::new(&self.feedback, TS)?;
        Ok(ClosedLoop::new(plant, feedback, model.clone(), reference).run(n))
    }
}
