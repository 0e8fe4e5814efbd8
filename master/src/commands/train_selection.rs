//! `pgnn train --plant PLANT.fmu` (docs/training.md, "Models, solver, restarts and
//! selection"): the closed-loop selection of the
//! study for one configuration. The candidates that pass the guard run as the feedforward
//! of the packaged controller FMU on the user's plant FMU, in closed loop on the
//! identification reference (one back-and-forth motion, no dither), and the restart that
//! tracks best is written; without `--plant` the validation MSE selects, as in the paper.

use std::path::PathBuf;

use pgnn_plant_loop::{CoSimulation, Motion, inspect_plant};
use pgnn_study::training::{ClosedLoopSelection, Selection, select};
use pgnn_training::train::{TrainConfig, Training};

use super::options::{PlantArgs, require_file};

/// The closed-loop selection's setting, checked before any training.
#[derive(Debug)]
pub struct PlantSelection {
    sim: CoSimulation,
    motion: Motion,
    plant: PathBuf,
    feedback: pgnn_physics::feedback::FeedbackSettings,
    /// Holds the candidates' model files while they run; removed on drop.
    _scratch: tempfile::TempDir,
}

impl PlantSelection {
    /// The closed-loop selection `args` ask for (`None` without `--plant`); options that
    /// only mean something with a plant are refused without one.
    pub fn from_args(args: &PlantArgs) -> Result<Option<Self>, Box<dyn std::error::Error>> {
        let Some(plant) = &args.plant else {
            args.refuse_loop_options("the feedback of the closed-loop selection")?;
            return Ok(None);
        };
        require_file(plant, "the plant FMU")?;
        require_file(&args.controller, "the controller FMU")?;
        let motion = args.motion()?;
        let ports = inspect_plant(
            plant,
            args.ports.input.as_deref(),
            args.ports.output.as_deref(),
        )?;
        let scratch = tempfile::Builder::new()
            .prefix("pgnn-train-")
            .tempdir()
            .map_err(|e| format!("cannot make a folder for the candidates: {e}"))?;
        let feedback = args.feedback.settings()?;
        let sim = CoSimulation::new(plant, &args.controller, ports.topology, scratch.path())?
            .with_feedback(feedback);
        Ok(Some(Self {
            sim,
            motion,
            plant: plant.clone(),
            feedback,
            _scratch: scratch,
        }))
    }

    /// Runs the candidates with the controller sampling at `ts` \[s\] (the data's), with
    /// the feedback checked against it.
    pub fn at_sample_time(&mut self, ts: f64) -> Result<(), String> {
        self.feedback
            .validate(ts)
            .map_err(|e| format!("at the data's sample time {ts} s: {e}"))?;
        self.sim = self.sim.clone().with_sample_time(ts);
        Ok(())
    }

    /// Selects the restart of `training` (trained with `config`) by closed-loop tracking
    /// and makes it the training's selected one.
    pub fn apply(
        &self,
        name: &str,
        training: &mut Training,
        config: &TrainConfig,
    ) -> Result<Selection, Box<dyn std::error::Error>> {
        let cl = ClosedLoopSelection {
            evaluator: &self.sim,
            motions: std::slice::from_ref(&self.motion),
        };
        let selection = select(name, training, config, Some(cl))?;
        training.selected = selection.selected();
        Ok(selection)
    }

    /// What the selection chose, for the summary (`verbose`: every restart's MAE).
    pub fn describe(&self, selection: &Selection, verbose: bool) -> String {
        let mae = |i: usize| match selection.nominal_mae_um.get(i).copied().flatten() {
            Some(x) if x.is_finite() => format!("{x:.3} um"),
            Some(_) => "diverged".into(),
            None => "not run (rejected by the guard)".into(),
        };
        let ran = selection.nominal_mae_um.iter().flatten().count();
        let diverged = selection
            .nominal_mae_um
            .iter()
            .flatten()
            .filter(|x| !x.is_finite())
            .count();
        let mut s = format!(
            "closed-loop selection on the {} reference of {}: {ran} candidates run, {diverged} diverged\n",
            self.motion.name(),
            self.plant.display()
        );
        if verbose {
            for i in 0..selection.nominal_mae_um.len() {
                s += &format!("  restart {i:>4}: {}\n", mae(i));
            }
        }
        match selection.by_closed_loop {
            Some(c) => {
                s += &format!("  closed-loop rule: restart {c}, MAE {}\n", mae(c));
                s += &format!(
                    "  validation rule:  restart {}, MAE {}{}\n",
                    selection.by_validation,
                    mae(selection.by_validation),
                    if c == selection.by_validation {
                        " (the same)"
                    } else {
                        ""
                    }
                );
            }
            None => {
                s += &format!(
                    "  no candidate tracked without diverging: the validation rule's restart {} is kept\n",
                    selection.by_validation
                );
            }
        }
        s
    }
}
