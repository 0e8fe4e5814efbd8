//! The closed-loop runs: every model on every reference, in parallel.

use pgnn_physics::closed_loop::Trace;
use pgnn_physics::trajectory::Preset;
use rayon::prelude::*;

use crate::error::StudyError;
use crate::evaluator::Evaluator;
use crate::models::NamedModel;
use crate::progress::{Progress, Stage};
use crate::results::PerReference;

/// One closed-loop run: model index, reference, MAE [um], and the trace if nominal.
type Run = (usize, Preset, f64, Option<Trace>);

/// Evaluates every model on every reference with `evaluator` (after `prepare` of each
/// model, in order); returns the MAEs [um] and the nominal traces, in model order.
pub fn evaluate(
    evaluator: &dyn Evaluator,
    models: &[NamedModel],
    progress: &dyn Progress,
) -> Result<(Vec<PerReference>, Vec<Trace>), StudyError> {
    for m in models {
        evaluator.prepare(&m.name, &m.model)?;
    }
    progress.start(Stage::Evaluation, (models.len() * Preset::ALL.len()) as u64);
    let jobs: Vec<(usize, Preset)> = (0..models.len())
        .flat_map(|i| Preset::ALL.map(|p| (i, p)))
        .collect();
    let runs: Vec<Result<Run, StudyError>> = jobs
        .par_iter()
        .map(|&(i, p)| {
            let trace = evaluator.track(&models[i].name, &models[i].model, p)?;
            progress.advance(Stage::Evaluation);
            let mae = trace.mae(0..trace.len()) * 1e6;
            Ok((i, p, mae, (p == Preset::Nominal).then_some(trace)))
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
    for run in runs {
        let (i, p, m, trace) = run?;
        match p {
            Preset::Nominal => mae[i].nominal = m,
            Preset::Fast => mae[i].fast = m,
            Preset::Slow => mae[i].slow = m,
        }
        if let Some(t) = trace {
            nominal[i] = Some(t);
        }
    }
    Ok((
        mae,
        nominal
            .into_iter()
            .map(|t| t.expect("every model ran nominal"))
            .collect(),
    ))
}
