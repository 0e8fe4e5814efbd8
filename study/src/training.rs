//! Training every network configuration of the study on the identification data.

use pgnn_physics::feedforward::FrictionCompensator;
use pgnn_physics::identification::{IoData, Split};
use pgnn_training::train::{TrainConfig, train};

use crate::models::{NamedModel, NetworkConfig};
use crate::progress::{Progress, Stage};
use crate::report::TrainingSummary;

/// Trains each of `configs` with `restarts` restarts from initial weights of `seed`, on the
/// `split` of `data` with the friction compensator `friction` identified on its training
/// block (the PGNNs' physics layers start from it); returns the selected models and the
/// training summaries, in `configs` order.
pub fn train_all(
    data: &IoData,
    split: &Split,
    friction: &FrictionCompensator,
    configs: &[NetworkConfig],
    restarts: usize,
    seed: u64,
    progress: &dyn Progress,
) -> (Vec<NamedModel>, Vec<TrainingSummary>) {
    progress.start(Stage::Training, configs.len() as u64);
    let mut models = Vec::new();
    let mut summaries = Vec::new();
    for c in configs {
        let name = c.name();
        let cfg = TrainConfig {
            restarts,
            ..TrainConfig::paper(c.kind, c.activation, c.hidden, seed)
        };
        let stage = Stage::Configuration(&name);
        progress.start(stage, restarts as u64);
        let t = train(data, split, &cfg, friction, &|| progress.advance(stage));
        progress.finish(stage);
        progress.advance(Stage::Training);
        let mut vals: Vec<f64> = t.candidates.iter().map(|x| x.validation_mse).collect();
        vals.sort_by(f64::total_cmp);
        summaries.push(TrainingSummary {
            name: name.clone(),
            restarts,
            median_validation: vals[vals.len() / 2],
            best_validation: vals[0],
            selected_test: t.best().test_mse,
            rejected: t.rejected(),
            guard_changed: t.selected != t.best_validation,
            epochs: t.candidates.iter().map(|x| x.epochs).sum(),
        });
        models.push(NamedModel {
            name,
            model: t.model_file(&cfg),
        });
    }
    progress.finish(Stage::Training);
    (models, summaries)
}
