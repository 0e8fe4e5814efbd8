//! Training every network configuration of the study on the identification data, and
//! the selection of one restart per configuration.
//!
//! Two selection rules (after the same group's later papers): the paper's, the best validation MSE among the
//! candidates that pass the guard ([`pgnn_training::guard`]), and the closed-loop rule,
//! the guard's candidates run as feedforward in closed loop on the identification
//! reference (the nominal motion, no dither), the lowest tracking MAE selected. Validation
//! MSE is one step ahead on dithered data, which says little about a recursion that runs
//! on its own output; the closed-loop run measures what the model is for. It never looks
//! at the fast and slow references, which stay the test of extrapolation. Without a plant
//! (no evaluator) the validation rule is the only one.

use pgnn_physics::feedforward::FrictionCompensator;
use pgnn_physics::identification::{IoData, Split};
use pgnn_training::compliance::Compliance;
use pgnn_training::regularization::LCurve;
use pgnn_training::train::{TrainConfig, Training, train};
use rayon::prelude::*;
use serde::Serialize;

use crate::error::StudyError;
use crate::models::{NamedModel, NetworkConfig};
use crate::progress::{Progress, Stage};
use pgnn_plant_loop::evaluator::Evaluator;
use pgnn_plant_loop::motion::Motion;

/// Training statistics of one configuration.
#[derive(Debug, Clone, PartialEq)]
pub struct TrainingSummary {
    /// Configuration name.
    pub name: String,
    /// Restarts.
    pub restarts: usize,
    /// Median validation MSE over restarts [N^2].
    pub median_validation: f64,
    /// Best validation MSE [N^2].
    pub best_validation: f64,
    /// Test MSE of the selected model [N^2].
    pub selected_test: f64,
    /// Candidates the guard rejected.
    pub rejected: usize,
    /// Whether the guard changed the selection.
    pub guard_changed: bool,
    /// Total epochs.
    pub epochs: usize,
}

/// Which rule selects the restart of a configuration.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SelectionRule {
    /// Best validation MSE among the candidates passing the guard (the paper's, plus the
    /// guard).
    Validation,
    /// Lowest closed-loop tracking MAE on the identification reference among the
    /// candidates passing the guard.
    ClosedLoop,
}

impl SelectionRule {
    /// For tables: "validation MSE", "closed-loop MAE".
    pub fn describe(self) -> &'static str {
        match self {
            SelectionRule::Validation => "validation MSE",
            SelectionRule::ClosedLoop => "closed-loop MAE",
        }
    }
}

/// What the x rows add to the paper's training of every configuration: physics
/// compliance, and for PGNN-II the pair penalty.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Additions {
    /// The compliance residuals.
    pub compliance: Option<Compliance>,
    /// `kappa` of the pair penalty (PGNN-II only; ignored for the other kinds).
    pub pair_penalty: Option<f64>,
}

/// The closed-loop selection's plant: the evaluator that runs the candidates and the
/// identification references they run on.
#[derive(Clone, Copy)]
pub struct ClosedLoopSelection<'a> {
    /// Runs the candidates.
    pub evaluator: &'a dyn Evaluator,
    /// The identification references (one back-and-forth motion of each; the score is the
    /// mean of their MAEs): the paper's nominal motion, or the envelope's motions.
    pub motions: &'a [Motion],
}

impl std::fmt::Debug for ClosedLoopSelection<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ClosedLoopSelection")
            .field("evaluator", &self.evaluator.describe())
            .field("motions", &self.motions)
            .finish()
    }
}

/// What each rule selected for one configuration.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Selection {
    /// Configuration name.
    pub name: String,
    /// The rule whose choice is the configuration's model in the tables.
    pub rule: SelectionRule,
    /// The restart the validation rule selects.
    pub by_validation: usize,
    /// The restart the closed-loop rule selects (`None`: no plant, or no candidate passed
    /// the guard and ran without diverging).
    pub by_closed_loop: Option<usize>,
    /// Closed-loop MAE \[um\] on the identification reference per restart (`None` for a
    /// candidate the guard rejected or that was not run; infinite for one that diverged).
    pub nominal_mae_um: Vec<Option<f64>>,
}

impl Selection {
    /// The restart in the tables.
    pub fn selected(&self) -> usize {
        match self.rule {
            SelectionRule::Validation => self.by_validation,
            SelectionRule::ClosedLoop => self.by_closed_loop.unwrap_or(self.by_validation),
        }
    }

    /// Whether the two rules choose different restarts.
    pub fn rules_differ(&self) -> bool {
        self.by_closed_loop.is_some_and(|c| c != self.by_validation)
    }
}

/// The trained configurations.
#[derive(Debug, Clone, Default)]
pub struct Trained {
    /// The selected model of each configuration, in `configs` order.
    pub models: Vec<NamedModel>,
    /// The validation rule's model of each configuration where the closed-loop rule chose
    /// another restart (named as the configuration), for the comparison of the rules.
    pub by_validation: Vec<NamedModel>,
    /// Training statistics, in `configs` order.
    pub summaries: Vec<TrainingSummary>,
    /// What each rule selected, in `configs` order.
    pub selections: Vec<Selection>,
    /// The L-curves of the configurations whose lambda was chosen by one.
    pub lcurves: Vec<(String, LCurve)>,
}

impl Trained {
    /// Configuration `i` alone (its model, its validation rule's model if the rules
    /// differ, summary, selection and L-curve).
    pub fn configuration(&self, i: usize) -> Trained {
        let name = &self.models[i].name;
        Trained {
            models: vec![self.models[i].clone()],
            by_validation: self
                .by_validation
                .iter()
                .filter(|m| &m.name == name)
                .cloned()
                .collect(),
            summaries: vec![self.summaries[i].clone()],
            selections: vec![self.selections[i].clone()],
            lcurves: self
                .lcurves
                .iter()
                .filter(|(n, _)| n == name)
                .cloned()
                .collect(),
        }
    }

    /// The closed-loop score of configuration `i`'s selected restart (`None` without one).
    pub fn selected_score(&self, i: usize) -> Option<f64> {
        let s = &self.selections[i];
        s.nominal_mae_um.get(s.selected()).copied().flatten()
    }

    /// Adds `other`'s configurations after these.
    pub fn append(&mut self, other: Trained) {
        self.models.extend(other.models);
        self.by_validation.extend(other.by_validation);
        self.summaries.extend(other.summaries);
        self.selections.extend(other.selections);
        self.lcurves.extend(other.lcurves);
    }
}

/// Trains each of `configs` with `restarts` restarts from initial weights of `seed`, on the
/// `split` of `data` with the friction compensator `friction` identified on its training
/// block (the PGNNs' physics layers start from it), and selects one restart of each: by
/// closed-loop tracking when `closed_loop` gives a plant, else by validation MSE.
/// `additions` (the x rows') apply to every configuration.
#[allow(clippy::too_many_arguments)]
pub fn train_all(
    data: &IoData,
    split: &Split,
    friction: &FrictionCompensator,
    configs: &[NetworkConfig],
    restarts: usize,
    seed: u64,
    closed_loop: Option<ClosedLoopSelection<'_>>,
    additions: Additions,
    progress: &dyn Progress,
) -> Result<Trained, StudyError> {
    progress.start(Stage::Training, configs.len() as u64);
    let mut out = Trained::default();
    for c in configs {
        let name = c.name();
        let cfg = TrainConfig {
            restarts,
            regularization: c.method.regularization(),
            certify: c.method.certify(),
            compliance: additions.compliance,
            pair_penalty: additions
                .pair_penalty
                .filter(|_| c.kind.has_physics_layer()),
            ..TrainConfig::paper(c.kind, c.activation, c.hidden, seed)
        };
        let stage = Stage::Configuration(&name);
        progress.start(stage, restarts as u64);
        let mut t = train(data, split, &cfg, friction, &|| progress.advance(stage));
        progress.finish(stage);
        progress.advance(Stage::Training);
        let selection = select(&name, &t, &cfg, closed_loop)?;
        let mut vals: Vec<f64> = t.candidates.iter().map(|x| x.validation_mse).collect();
        vals.sort_by(f64::total_cmp);
        if selection.rules_differ() {
            out.by_validation.push(NamedModel {
                name: name.clone(),
                model: t.model_file(&cfg),
            });
        }
        t.selected = selection.selected();
        out.summaries.push(TrainingSummary {
            name: name.clone(),
            restarts,
            median_validation: vals[vals.len() / 2],
            best_validation: vals[0],
            selected_test: t.best().test_mse,
            rejected: t.rejected(),
            guard_changed: selection.by_validation != t.best_validation,
            epochs: t.candidates.iter().map(|x| x.epochs).sum(),
        });
        let model = t.model_file(&cfg);
        if let Some(curve) = t.lcurve.take() {
            out.lcurves.push((name.clone(), curve));
        }
        out.models.push(NamedModel { name, model });
        out.selections.push(selection);
    }
    progress.finish(Stage::Training);
    Ok(out)
}

/// Both rules on the training `t` of configuration `name` (trained with `cfg`): the
/// closed-loop rule's choice when `closed_loop` gives a plant, the validation rule's
/// always.
pub fn select(
    name: &str,
    t: &Training,
    cfg: &TrainConfig,
    closed_loop: Option<ClosedLoopSelection<'_>>,
) -> Result<Selection, StudyError> {
    let Some(cl) = closed_loop else {
        return Ok(Selection {
            name: name.into(),
            rule: SelectionRule::Validation,
            by_validation: t.selected,
            by_closed_loop: None,
            nominal_mae_um: vec![None; t.candidates.len()],
        });
    };
    let scores: Vec<Option<f64>> = t
        .candidates
        .par_iter()
        .map(|c| {
            if !c.guard.passed() {
                return Ok(None);
            }
            let model = t.model_file_of(cfg, c.restart);
            let mut sum = 0.0;
            for m in cl.motions {
                sum += cl
                    .evaluator
                    .score(&format!("{name}-r{}", c.restart), &model, m)?;
            }
            Ok(Some(sum / cl.motions.len().max(1) as f64))
        })
        .collect::<Result<_, StudyError>>()?;
    Ok(Selection {
        name: name.into(),
        rule: SelectionRule::ClosedLoop,
        by_validation: t.selected,
        by_closed_loop: lowest(&scores),
        nominal_mae_um: scores,
    })
}

/// The restart with the lowest finite score (the earlier restart on a tie).
pub fn lowest(scores: &[Option<f64>]) -> Option<usize> {
    scores
        .iter()
        .enumerate()
        .filter_map(|(i, s)| s.filter(|x| x.is_finite()).map(|x| (i, x)))
        .min_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)))
        .map(|(i, _)| i)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_lowest_finite_score_wins_and_ties_go_to_the_earlier_restart() {
        let s = [None, Some(3.0), Some(f64::INFINITY), Some(2.0), Some(2.0)];
        assert_eq!(lowest(&s), Some(3));
        assert_eq!(lowest(&[None, Some(f64::INFINITY), Some(f64::NAN)]), None);
        assert_eq!(lowest(&[]), None);
    }

    #[test]
    fn without_a_closed_loop_choice_the_validation_rule_is_in_force() {
        let sel = Selection {
            name: "pgnn2-n2-tanh".into(),
            rule: SelectionRule::ClosedLoop,
            by_validation: 2,
            by_closed_loop: None,
            nominal_mae_um: vec![None; 3],
        };
        assert_eq!(sel.selected(), 2);
        assert!(!sel.rules_differ());
        let chosen = Selection {
            by_closed_loop: Some(1),
            ..sel.clone()
        };
        assert_eq!(chosen.selected(), 1);
        assert!(chosen.rules_differ());
        let paper = Selection {
            rule: SelectionRule::Validation,
            ..chosen
        };
        assert_eq!(paper.selected(), 2);
    }
}
