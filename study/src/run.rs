//! The study end to end: identification, least-squares baselines, training, closed-loop
//! evaluation, `results.json`, figures and `report.md`.

use std::collections::BTreeMap;
use std::path::Path;
use std::time::{Duration, Instant};

use pgnn_models::{Certificate, FeedforwardModel};
use pgnn_physics::closed_loop::Trace;
use pgnn_physics::feedforward::{
    FrictionCompensator, IdealFeedforward, MassFeedforward, NoFeedforward,
};
use pgnn_physics::identification::{IoData, Split, try_fit_friction, try_fit_mass};

use crate::claims::{self, Claim};
use crate::config::{Simulation, StudyConfig};
use crate::drift::drift;
use crate::error::StudyError;
use crate::evaluation::evaluate;
use crate::extrapolation::{Extrapolation, is_x};
use crate::figures::{Figure, write_figures, write_lcurves, write_tracking_errors};
use crate::models::{Method, NetworkConfig};
use crate::models::{NamedModel, table_order};
use crate::progress::Progress;
use crate::report::{self, ReportInput};
use crate::results::StudyResults;
use crate::results::{GammaChoice, PerReference, RuleChoice, SelectionResult};
use crate::tables::{table_ii, table_iii};
use crate::training::{
    Additions, ClosedLoopSelection, Selection, Trained, TrainingSummary, lowest, train_all,
};
use pgnn_plant_loop::cosim_evaluator::CoSimulation;
use pgnn_plant_loop::evaluator::{Evaluator, InProcess};
use pgnn_plant_loop::io_csv;
use pgnn_plant_loop::motion::Motion;

/// What a study run found and wrote.
#[derive(Debug, Clone)]
pub struct StudyOutcome {
    /// The numbers written to `results.json`.
    pub results: StudyResults,
    /// Model names in table order.
    pub order: Vec<String>,
    /// The paper's claims in the paper's reading.
    pub claims: Vec<Claim>,
    /// The claims with the best configuration of each kind over both sizes.
    pub claims_any_size: Vec<Claim>,
    /// The claims with the x rows in place of the plain PGNNs (empty without them).
    pub claims_extrapolation: Vec<Claim>,
    /// Training statistics per configuration.
    pub training: Vec<TrainingSummary>,
    /// Wall time per part \[s\], ending with the total.
    pub timings: Vec<(String, f64)>,
    /// The figures written, with captions.
    pub figures: Vec<Figure>,
    /// What went wrong without stopping the study (e.g. figures skipped for want of a font).
    pub warnings: Vec<String>,
    /// Wall time of the whole run, report included.
    pub wall_time: Duration,
}

impl StudyOutcome {
    /// Table II (one-step test MSE) as Markdown.
    pub fn table_ii(&self) -> String {
        table_ii(&self.results, &self.order)
    }

    /// Table III (tracking MAE, best and second best marked) as Markdown.
    pub fn table_iii(&self) -> String {
        table_iii(&self.results, &self.order)
    }
}

/// Runs the study `config` describes, reporting progress to `progress`.
pub fn run(config: &StudyConfig, progress: &dyn Progress) -> Result<StudyOutcome, StudyError> {
    let evaluator: Box<dyn Evaluator> = match &config.simulation {
        Simulation::InProcess(plant) => Box::new(InProcess {
            plant: plant.clone(),
            feedback: config.experiment.feedback,
        }),
        Simulation::CoSimulation {
            plant,
            controller,
            topology,
        } => {
            let fmu_dir = config.out.join("fmus");
            create_dir(&fmu_dir)?;
            Box::new(
                CoSimulation::new(plant, controller, topology.clone(), &fmu_dir)?
                    .with_feedback(config.experiment.feedback)
                    .with_sample_time(config.experiment.ts),
            )
        }
    };
    run_with(config, evaluator.as_ref(), progress)
}

/// Runs the study with `evaluator` instead of the one `config.simulation` names.
pub fn run_with(
    config: &StudyConfig,
    evaluator: &dyn Evaluator,
    progress: &dyn Progress,
) -> Result<StudyOutcome, StudyError> {
    let out = &config.out;
    create_dir(&out.join("models"))?;
    let mut timings = Vec::new();
    let total = Instant::now();

    let data = time(&mut timings, "identification experiment", || {
        evaluator.identify(&config.experiment)
    })?;
    io_csv::write(&out.join("identification.csv"), &data)?;
    let split = Split::paper(data.usable());
    let mass = try_fit_mass(&data, split.train.clone())?;
    let friction = try_fit_friction(&data, split.train.clone())?;

    let (paper_configs, x_configs): (Vec<NetworkConfig>, Vec<NetworkConfig>) = config
        .configs
        .iter()
        .partition(|c| c.method != Method::Extrapolation);
    let part = format!(
        "training and closed-loop selection ({} configurations)",
        paper_configs.len()
    );
    let motions = [Motion::of(&config.experiment)];
    let selection = ClosedLoopSelection {
        evaluator,
        motions: &motions,
    };
    let mut trained = time(&mut timings, &part, || {
        train_all(
            &data,
            &split,
            &friction,
            &paper_configs,
            config.restarts,
            config.train_seed,
            Some(selection),
            Additions::default(),
            progress,
        )
    })?;
    // The x rows: their own identification over the envelope, baselines and training.
    let x = match &config.extrapolation {
        Some(x) if !x_configs.is_empty() => Some(time(
            &mut timings,
            &format!(
                "envelope identification, training and selection ({} configurations)",
                x_configs.len()
            ),
            || extrapolation_rows(config, x, &x_configs, evaluator, progress),
        )?),
        _ => None,
    };
    if let Some(x) = &x {
        io_csv::write(&out.join("identification-x.csv"), &x.data)?;
        trained.append(x.trained.clone());
    }
    let training = trained.summaries;
    let lcurves = trained.lcurves;
    let mut models = vec![
        named("none", FeedforwardModel::None),
        named("mass", FeedforwardModel::Mass(mass)),
        named("friction", FeedforwardModel::Friction(friction)),
    ];
    if let Some(plant) = &config.ideal {
        models.push(named(
            "ideal",
            FeedforwardModel::Ideal(IdealFeedforward {
                plant: plant.clone(),
                ts: config.experiment.ts,
            }),
        ));
    }
    if let Some(x) = &x {
        models.push(named("mass-x", FeedforwardModel::Mass(x.mass)));
        models.push(named("friction-x", FeedforwardModel::Friction(x.friction)));
    }
    models.extend(trained.models);
    write_models(&out.join("models"), &models)?;
    // The validation rule's choices where the closed-loop rule chose another restart:
    // their own files and FMUs, for the comparison of the rules.
    let by_validation: Vec<NamedModel> = trained
        .by_validation
        .into_iter()
        .map(|m| named(&format!("{}.by-validation", m.name), m.model))
        .collect();
    write_models(&out.join("models"), &by_validation)?;

    let everything: Vec<NamedModel> = models.iter().chain(&by_validation).cloned().collect();
    let mut evaluation = time(&mut timings, "evaluation (closed-loop runs)", || {
        evaluate(evaluator, &everything, progress)
    })?;
    let validation_mae = evaluation.mae.split_off(models.len());
    evaluation.nominal.truncate(models.len());
    evaluation.errors.truncate(models.len());
    let mut results = results(&data, &split, &models, &evaluation.mae);
    // The x rows' one-step test MSE is on the test block of the data they were fitted on.
    let test_mse = |name: &str, model: &FeedforwardModel| match &x {
        Some(x) if is_x(name) => x.data.mse(model, x.split.test.clone()),
        _ => data.mse(model, split.test.clone()),
    };
    for m in models.iter().filter(|m| is_x(&m.name)) {
        results
            .mse_n2
            .insert(m.name.clone(), test_mse(&m.name, &m.model));
    }
    results.lcurves = lcurves.iter().cloned().collect();
    if let Some(x) = &x {
        results.gamma = x.gamma.clone();
    }
    let certificates: BTreeMap<String, Certificate> = models
        .iter()
        .map(|m| (m.name.clone(), m.model.certificate()))
        .collect();
    if config.extended {
        results.certificates = certificates.clone();
        results.drift = Some(drift(&models, config.ideal.as_ref(), &friction));
    }
    results.selection = selection_results(
        &trained.selections,
        &results,
        &by_validation,
        &validation_mae,
        test_mse,
    );
    let traces = evaluation.nominal;
    let path = out.join("results.json");
    let json = serde_json::to_string_pretty(&results).expect("numbers and names serialize");
    std::fs::write(&path, json).map_err(StudyError::file(&path))?;

    let mut warnings: Vec<String> = evaluation
        .diverged
        .iter()
        .map(|d| format!("diverged: {d}"))
        .collect();
    let figures = time(&mut timings, "figures", || {
        let mut f = figures_or_warning(out, &models, &traces, &results, &mut warnings);
        match write_tracking_errors(
            out,
            &models,
            &evaluation.errors,
            &results,
            config.experiment.ts,
        ) {
            Ok(more) => f.push(more),
            Err(e) => warnings.push(e),
        }
        match write_lcurves(out, &lcurves) {
            Ok(more) => f.extend(more),
            Err(e) => warnings.push(e),
        }
        f
    });
    timings.push(("total".into(), total.elapsed().as_secs_f64()));

    let order = table_order(&config.configs);
    let claims = claims::check(&results);
    let claims_any_size = claims::check_any_size(&results);
    let claims_extrapolation = crate::extrapolation::claims(&results);
    let text = report::render(&ReportInput {
        evaluator: evaluator.describe(),
        restarts: config.restarts,
        experiment: &config.experiment,
        train_seed: config.train_seed,
        quick: config.quick,
        paper_plant: config.paper_plant,
        diverged: &evaluation.diverged,
        results: &results,
        order: &order,
        claims: &claims,
        claims_any_size: &claims_any_size,
        claims_extrapolation: &claims_extrapolation,
        extrapolation: config
            .extrapolation
            .filter(|_| x.is_some())
            .map(|e| e.experiment(&config.experiment).describe()),
        training: &training,
        timings: &timings,
        figures: &figures,
        certificates: &certificates,
    });
    let path = out.join("report.md");
    std::fs::write(&path, text).map_err(StudyError::file(&path))?;
    Ok(StudyOutcome {
        results,
        order,
        claims,
        claims_any_size,
        claims_extrapolation,
        training,
        timings,
        figures,
        warnings,
        wall_time: total.elapsed(),
    })
}

/// What the x rows were identified on and trained to.
struct XRows {
    data: IoData,
    split: Split,
    mass: MassFeedforward,
    friction: FrictionCompensator,
    trained: Trained,
    gamma: BTreeMap<String, GammaChoice>,
}

/// The envelope identification of `x` beside the study's experiment, its least-squares
/// baselines, and the x configurations trained on it with the envelope's compliance and
/// selected by closed-loop tracking over the envelope's motions.
fn extrapolation_rows(
    config: &StudyConfig,
    x: &Extrapolation,
    configs: &[NetworkConfig],
    evaluator: &dyn Evaluator,
    progress: &dyn Progress,
) -> Result<XRows, StudyError> {
    let experiment = x.experiment(&config.experiment);
    let data = evaluator.identify(&experiment)?;
    let split = Split::paper(data.usable());
    let mass = try_fit_mass(&data, split.train.clone())?;
    let friction = try_fit_friction(&data, split.train.clone())?;
    let motions = Extrapolation::selection_motions(&experiment);
    let selection = ClosedLoopSelection {
        evaluator,
        motions: &motions,
    };
    // One training of every configuration per gamma; per configuration the gamma whose
    // selected restart scores best (the first on a tie, or without any score).
    let gammas = x.gamma.values();
    let per_gamma = gammas
        .iter()
        .map(|&g| {
            train_all(
                &data,
                &split,
                &friction,
                configs,
                config.restarts,
                config.train_seed,
                Some(selection),
                Additions {
                    compliance: Some(x.compliance(g)),
                    pair_penalty: x.pair_penalty,
                },
                progress,
            )
        })
        .collect::<Result<Vec<Trained>, StudyError>>()?;
    let mut trained = Trained::default();
    let mut choices = BTreeMap::new();
    for (i, c) in configs.iter().enumerate() {
        let scores: Vec<Option<f64>> = per_gamma.iter().map(|t| t.selected_score(i)).collect();
        let k = lowest(&scores).unwrap_or(0);
        trained.append(per_gamma[k].configuration(i));
        choices.insert(
            c.name(),
            GammaChoice {
                gammas: gammas.clone(),
                scores_um: scores,
                chosen: gammas[k],
            },
        );
    }
    // The model files say what they were identified on (their data hash is of these data).
    for m in trained.models.iter_mut().chain(&mut trained.by_validation) {
        if let Some(learned) = m.model.learned_mut() {
            learned.training.identification = Some(experiment.describe());
        }
    }
    Ok(XRows {
        data,
        split,
        mass,
        friction,
        trained,
        gamma: choices,
    })
}

fn named(name: &str, model: FeedforwardModel) -> NamedModel {
    NamedModel {
        name: name.into(),
        model,
    }
}

fn write_models(dir: &Path, models: &[NamedModel]) -> Result<(), StudyError> {
    for m in models {
        let path = dir.join(format!("{}.json", m.name));
        m.model.write(&path).map_err(StudyError::file(&path))?;
    }
    Ok(())
}

/// What each rule selected per configuration, with the numbers of the selected models:
/// the tables' model for the rule in force, the `*.by-validation` model (evaluated in
/// `validation_mae`) where the rules differ.
fn selection_results(
    selections: &[Selection],
    results: &StudyResults,
    by_validation: &[NamedModel],
    validation_mae: &[PerReference],
    test_mse: impl Fn(&str, &FeedforwardModel) -> f64,
) -> BTreeMap<String, SelectionResult> {
    selections
        .iter()
        .map(|s| {
            let in_tables = RuleChoice {
                restart: s.selected(),
                nominal_selection_mae_um: s.nominal_mae_um[s.selected()],
                test_mse_n2: results.mse_n2[&s.name],
                mae_um: results.mae_um[&s.name],
            };
            let validation = match by_validation
                .iter()
                .position(|m| m.name == format!("{}.by-validation", s.name))
            {
                Some(i) => RuleChoice {
                    restart: s.by_validation,
                    nominal_selection_mae_um: s.nominal_mae_um[s.by_validation],
                    test_mse_n2: test_mse(&s.name, &by_validation[i].model),
                    mae_um: validation_mae[i],
                },
                None => RuleChoice {
                    restart: s.by_validation,
                    ..in_tables
                },
            };
            let closed_loop = s.by_closed_loop.map(|_| in_tables);
            (
                s.name.clone(),
                SelectionResult {
                    rule: s.rule,
                    by_validation: validation,
                    by_closed_loop: closed_loop,
                },
            )
        })
        .collect()
}

fn create_dir(dir: &Path) -> Result<(), StudyError> {
    std::fs::create_dir_all(dir).map_err(StudyError::file(dir))
}

fn time<T>(timings: &mut Vec<(String, f64)>, part: &str, f: impl FnOnce() -> T) -> T {
    let start = Instant::now();
    let out = f();
    timings.push((part.to_owned(), start.elapsed().as_secs_f64()));
    out
}

/// The one-step test MSE of every identified model (`ideal` is not identified) and the
/// tracking MAE of every model.
fn results(
    data: &IoData,
    split: &Split,
    models: &[NamedModel],
    mae: &[PerReference],
) -> StudyResults {
    let mut results = StudyResults::default();
    results
        .mse_n2
        .insert("none".into(), data.mse(&NoFeedforward, split.test.clone()));
    for (m, e) in models.iter().zip(mae) {
        results.mae_um.insert(m.name.clone(), *e);
        if m.name != "none" && m.name != "ideal" {
            results
                .mse_n2
                .insert(m.name.clone(), data.mse(&m.model, split.test.clone()));
        }
    }
    results
}

/// The figures, or none and a warning when they cannot be drawn.
fn figures_or_warning(
    out: &Path,
    models: &[NamedModel],
    traces: &[Trace],
    results: &StudyResults,
    warnings: &mut Vec<String>,
) -> Vec<Figure> {
    write_figures(out, models, traces, results).unwrap_or_else(|e| {
        warnings.push(e);
        Vec::new()
    })
}
