//! The closed-loop runs: every model on every reference, in parallel. A run that
//! diverges (a learned feedforward extrapolating beyond its data, say) does not stop the
//! study: its MAE is infinite (`null` in results.json, "diverged" in the tables) and the
//! error is kept as a note.

use pgnn_physics::closed_loop::Trace;
use pgnn_physics::trajectory::Preset;
use rayon::prelude::*;

use pgnn_plant_loop::{Evaluator, LoopError};

use crate::error::StudyError;
use crate::models::NamedModel;
use crate::progress::{Progress, Stage};
use crate::results::PerReference;

/// One closed-loop run: model index, reference, MAE [um], the trace if nominal, the
/// tracking error (empty if it diverged), and why it was stopped if it diverged. Only the
/// error of the other references is kept: their traces are up to four times as long.
type Run = (usize, Preset, f64, Option<Trace>, Vec<f64>, Option<String>);

/// What the closed-loop runs gave, in model order.
#[derive(Debug, Clone, Default)]
pub struct Evaluation {
    /// MAE \[um\] per reference (infinite for a run that diverged).
    pub mae: Vec<PerReference>,
    /// The nominal traces (empty for a run that diverged).
    pub nominal: Vec<Trace>,
    /// The tracking errors `e` \[m\] on the references of `Preset::ALL`, in that order
    /// (empty for a run that diverged).
    pub errors: Vec<[Vec<f64>; 3]>,
    /// One line per diverged run: the model, the reference, and the error.
    pub diverged: Vec<String>,
}

/// Evaluates every model on every reference with `evaluator` (after `prepare` of each
/// model, in order).
pub fn evaluate(
    evaluator: &dyn Evaluator,
    models: &[NamedModel],
    progress: &dyn Progress,
) -> Result<Evaluation, StudyError> {
    for m in models {
        evaluator.prepare(&m.name, &m.model)?;
    }
    progress.start(Stage::Evaluation, (models.len() * Preset::ALL.len()) as u64);
    let jobs: Vec<(usize, Preset)> = (0..models.len())
        .flat_map(|i| Preset::ALL.map(|p| (i, p)))
        .collect();
    let runs: Vec<Result<Run, LoopError>> = jobs
        .par_iter()
        .map(|&(i, p)| {
            let run = evaluator.track(&models[i].name, &models[i].model, p);
            progress.advance(Stage::Evaluation);
            let (trace, mae, note) = match run {
                Ok(trace) => {
                    let mae = trace.mae_um();
                    (trace, mae, None)
                }
                Err(e @ LoopError::Diverged { .. }) => (
                    Trace::default(),
                    f64::INFINITY,
                    Some(format!(
                        "{} on the {} reference: {e}",
                        models[i].name,
                        p.name()
                    )),
                ),
                Err(e) => return Err(e),
            };
            let e = trace.e.clone();
            Ok((i, p, mae, (p == Preset::Nominal).then_some(trace), e, note))
        })
        .collect();
    progress.finish(Stage::Evaluation);
    let mut mae = vec![
        PerReference {
            nominal: f64::NAN,
            fast: f64::NAN,
            slow: f64::NAN
        };
        models.len()
    ];
    let mut nominal: Vec<Option<Trace>> = vec![None; models.len()];
    let mut errors: Vec<[Vec<f64>; 3]> = vec![Default::default(); models.len()];
    let mut diverged = Vec::new();
    for run in runs {
        let (i, p, m, trace, e, note) = run?;
        diverged.extend(note);
        match p {
            Preset::Nominal => mae[i].nominal = m,
            Preset::Fast => mae[i].fast = m,
            Preset::Slow => mae[i].slow = m,
        }
        let k = Preset::ALL.iter().position(|&q| q == p).expect("a preset");
        errors[i][k] = e;
        if let Some(t) = trace {
            nominal[i] = Some(t);
        }
    }
    Ok(Evaluation {
        mae,
        nominal: nominal
            .into_iter()
            .map(|t| t.expect("every model ran nominal"))
            .collect(),
        errors,
        diverged,
    })
}
