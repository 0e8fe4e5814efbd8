//! `pgnn reproduce`: the paper's study end to end, through the FMUs by default.

use std::path::{Path, PathBuf};
use std::time::Instant;

use indicatif::{MultiProgress, ProgressBar, ProgressStyle};
use pgnn_models::FeedforwardModel;
use pgnn_physics::closed_loop::Trace;
use pgnn_physics::feedforward::{IdealFeedforward, NoFeedforward};
use pgnn_physics::identification::{IoData, Split, fit_friction, fit_mass};
use pgnn_physics::params::{PlantParams, TS};
use pgnn_physics::trajectory::Preset;
use pgnn_training::train::{TrainConfig, train};
use rayon::prelude::*;

use crate::study::claims;
use crate::study::cosim_evaluator::CoSimulation;
use crate::study::evaluator::StudyError;
use crate::study::figures::{self, Series};
use crate::study::models::{BASELINES, paper_configs};
use crate::study::report::{self, ReportInput, TrainingSummary};
use crate::study::results::{PerReference, StudyResults};
use crate::study::tables::{table_ii, table_iii};
use crate::study::{Evaluator, InProcess};

use super::io_csv;

/// Arguments of `pgnn reproduce`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Output folder (report.md, results.json, models/, fmus/, figures).
    #[arg(long, default_value = "out/reproduce")]
    pub out: PathBuf,
    /// Restarts per network configuration (the paper: 50).
    #[arg(long)]
    pub restarts: Option<usize>,
    /// Quick run: 5 restarts per configuration (unless --restarts is given).
    #[arg(long)]
    pub quick: bool,
    /// Dither seed of the identification experiment.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Seed of the networks' initial weights.
    #[arg(long, default_value_t = 1)]
    pub train_seed: u64,
    /// Simulate in process instead of through the FMUs and the master.
    #[arg(long)]
    pub in_process: bool,
    /// Folder with ClmPlant.fmu and PgnnController.fmu (from `cargo xtask fmu`).
    #[arg(long, default_value = "target/fmu")]
    pub fmu_dir: PathBuf,
}

/// A model of the study with its name.
struct Entry {
    name: String,
    model: FeedforwardModel,
}

fn style(template: &str) -> ProgressStyle {
    ProgressStyle::with_template(template)
        .expect("valid template")
        .progress_chars("=> ")
}

fn time<T>(timings: &mut Vec<(String, f64)>, part: &str, f: impl FnOnce() -> T) -> T {
    let start = Instant::now();
    let out = f();
    timings.push((part.to_owned(), start.elapsed().as_secs_f64()));
    out
}

/// Trains the twelve configurations; returns the models and training summaries.
fn train_all(
    data: &IoData,
    restarts: usize,
    seed: u64,
    bars: &MultiProgress,
) -> (Vec<Entry>, Vec<TrainingSummary>) {
    let split = Split::paper(data.usable());
    let friction = fit_friction(data, split.train.clone());
    let configs = paper_configs();
    let overall = bars.add(ProgressBar::new(configs.len() as u64));
    overall.set_style(style(
        "training     [{bar:30}] {pos}/{len} configurations {elapsed}",
    ));
    let mut entries = Vec::new();
    let mut summaries = Vec::new();
    for c in configs {
        let cfg = TrainConfig {
            restarts,
            ..TrainConfig::paper(c.kind, c.activation, c.hidden, seed)
        };
        let bar = bars.add(ProgressBar::new(restarts as u64).with_message(c.name()));
        bar.set_style(style("  {msg:<16} [{bar:30}] {pos}/{len} restarts"));
        let t = train(data, &split, &cfg, &friction, &|| bar.inc(1));
        bar.finish_and_clear();
        overall.inc(1);
        let mut vals: Vec<f64> = t.candidates.iter().map(|x| x.validation_mse).collect();
        vals.sort_by(f64::total_cmp);
        summaries.push(TrainingSummary {
            name: c.name(),
            restarts,
            median_validation: vals[vals.len() / 2],
            best_validation: vals[0],
            selected_test: t.best().test_mse,
            rejected: t.rejected(),
            guard_changed: t.selected != t.best_validation,
            epochs: t.candidates.iter().map(|x| x.epochs).sum(),
        });
        entries.push(Entry {
            name: c.name(),
            model: t.model_file(&cfg),
        });
    }
    overall.finish_and_clear();
    (entries, summaries)
}

/// One closed-loop run: model index, reference, MAE [um], and the trace if nominal.
type Run = (usize, Preset, f64, Option<Trace>);

/// Evaluates every model on every reference; returns MAEs and the nominal traces.
fn evaluate(
    evaluator: &dyn Evaluator,
    entries: &[Entry],
    bars: &MultiProgress,
) -> Result<(Vec<PerReference>, Vec<Trace>), StudyError> {
    for e in entries {
        evaluator.prepare(&e.name, &e.model)?;
    }
    let bar = bars.add(ProgressBar::new((entries.len() * Preset::ALL.len()) as u64));
    bar.set_style(style(
        "evaluating   [{bar:30}] {pos}/{len} closed-loop runs {elapsed}",
    ));
    let jobs: Vec<(usize, Preset)> = (0..entries.len())
        .flat_map(|i| Preset::ALL.map(|p| (i, p)))
        .collect();
    let runs: Vec<Result<Run, StudyError>> = jobs
        .par_iter()
        .map(|&(i, p)| {
            let trace = evaluator.track(&entries[i].name, &entries[i].model, p)?;
            bar.inc(1);
            let mae = trace.mae(0..trace.len()) * 1e6;
            Ok((i, p, mae, (p == Preset::Nominal).then_some(trace)))
        })
        .collect();
    bar.finish_and_clear();
    let mut mae = vec![
        PerReference {
            nominal: f64::NAN,
            fast: f64::NAN,
            slow: f64::NAN
        };
        entries.len()
    ];
    let mut nominal: Vec<Option<Trace>> = vec![None; entries.len()];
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

fn write_figures(
    dir: &Path,
    entries: &[Entry],
    traces: &[Trace],
    results: &StudyResults,
) -> Result<Vec<(String, String)>, String> {
    let idx = |name: &str| entries.iter().position(|e| e.name == name);
    let mut shown: Vec<(String, usize)> = ["mass", "friction"]
        .iter()
        .filter_map(|n| idx(n).map(|i| (crate::study::models::label(n), i)))
        .collect();
    for kind in ["nnarx", "pgnn1", "pgnn2"] {
        if let Some(best) = claims::best_of(results, kind) {
            if let Some(i) = idx(&best) {
                shown.push((crate::study::models::label(&best), i));
            }
        }
    }
    let t = &traces[0].t;
    let r_mm: Vec<f64> = traces[0].r.iter().map(|x| x * 1e3).collect();
    let e_um: Vec<Vec<f64>> = shown
        .iter()
        .map(|(_, i)| traces[*i].e.iter().map(|x| x * 1e6).collect())
        .collect();
    let ff: Vec<Series<'_>> = shown
        .iter()
        .map(|(n, i)| (n.as_str(), &t[..], &traces[*i].u_ff[..]))
        .collect();
    let mut figs = Vec::new();
    figures::panels(
        &dir.join("feedforward_nominal.png"),
        "Nominal reference and feedforward of the best model of each kind (paper Fig. 5)",
        "time [s]",
        &[
            ("r [mm]", vec![("reference", &t[..], &r_mm[..])]),
            ("u_ff [N]", ff),
        ],
    )?;
    figs.push((
        "feedforward_nominal.png".into(),
        "Reference and feedforward signals on the nominal reference (paper Fig. 5).".into(),
    ));
    let errs: Vec<Series<'_>> = shown
        .iter()
        .zip(&e_um)
        .map(|((n, _), e)| (n.as_str(), &t[..], &e[..]))
        .collect();
    figures::panels(
        &dir.join("tracking_errors_nominal.png"),
        "Tracking error on the nominal reference",
        "time [s]",
        &[("e [um]", errs)],
    )?;
    figs.push((
        "tracking_errors_nominal.png".into(),
        "Tracking errors over time on the nominal reference.".into(),
    ));
    // Fig. 3: the NNARX feedforward during the forward move at constant velocity.
    if let (Some(n), Some(f)) = (
        idx("nnarx-n4-relu").or_else(|| claims::best_of(results, "nnarx").and_then(|b| idx(&b))),
        idx("friction"),
    ) {
        let end = t.iter().position(|&x| x > 1.05).unwrap_or(t.len());
        figures::panels(
            &dir.join("nnarx_constant_velocity.png"),
            "NNARX feedforward during the forward move (paper Fig. 3)",
            "time [s]",
            &[(
                "u_ff [N]",
                vec![
                    (entries[n].name.as_str(), &t[..end], &traces[n].u_ff[..end]),
                    ("friction compensator", &t[..end], &traces[f].u_ff[..end]),
                ],
            )],
        )?;
        figs.push(("nnarx_constant_velocity.png".into(), "NNARX feedforward at constant velocity beside the friction compensator (paper Fig. 3): at constant velocity the force must have the sign of the velocity.".into()));
    }
    Ok(figs)
}

/// Runs the study with `evaluator`; writes everything to `args.out`.
pub fn study(args: &Args, evaluator: &dyn Evaluator) -> Result<StudyResults, StudyError> {
    let restarts = args.restarts.unwrap_or(if args.quick { 5 } else { 50 });
    std::fs::create_dir_all(args.out.join("models"))?;
    let bars = MultiProgress::new();
    let mut timings = Vec::new();
    let total = Instant::now();

    let data = time(&mut timings, "identification experiment", || {
        evaluator.identify(args.seed)
    })?;
    io_csv::write(&args.out.join("identification.csv"), &data).map_err(|e| e.to_string())?;
    let split = Split::paper(data.usable());
    let mass = fit_mass(&data, split.train.clone());
    let friction = fit_friction(&data, split.train.clone());

    let (learned, training) = time(&mut timings, "training (12 configurations)", || {
        train_all(&data, restarts, args.train_seed, &bars)
    });
    let mut entries = vec![
        Entry {
            name: "none".into(),
            model: FeedforwardModel::None,
        },
        Entry {
            name: "mass".into(),
            model: FeedforwardModel::Mass(mass),
        },
        Entry {
            name: "friction".into(),
            model: FeedforwardModel::Friction(friction),
        },
        Entry {
            name: "ideal".into(),
            model: FeedforwardModel::Ideal(IdealFeedforward {
                plant: PlantParams::default(),
                ts: TS,
            }),
        },
    ];
    entries.extend(learned);
    for e in &entries {
        e.model
            .write(&args.out.join("models").join(format!("{}.json", e.name)))?;
    }

    let (mae, traces) = time(&mut timings, "evaluation (closed-loop runs)", || {
        evaluate(evaluator, &entries, &bars)
    })?;
    let mut results = StudyResults::default();
    results
        .mse_n2
        .insert("none".into(), data.mse(&NoFeedforward, split.test.clone()));
    for (e, m) in entries.iter().zip(&mae) {
        results.mae_um.insert(e.name.clone(), *m);
        if e.name != "none" && e.name != "ideal" {
            results
                .mse_n2
                .insert(e.name.clone(), data.mse(&e.model, split.test.clone()));
        }
    }
    std::fs::write(
        args.out.join("results.json"),
        serde_json::to_string_pretty(&results)?,
    )?;

    let figures = time(&mut timings, "figures", || {
        write_figures(&args.out, &entries, &traces, &results)
    });
    let figures = figures.unwrap_or_else(|e| {
        eprintln!("pgnn: warning: {e}");
        Vec::new()
    });
    timings.push(("total".into(), total.elapsed().as_secs_f64()));

    let order: Vec<String> = BASELINES
        .iter()
        .map(|s| s.to_string())
        .chain(paper_configs().iter().map(|c| c.name()))
        .collect();
    let claims = claims::check(&results);
    let claims_any_size = claims::check_any_size(&results);
    let text = report::render(&ReportInput {
        evaluator: evaluator.describe(),
        restarts,
        seed: args.seed,
        train_seed: args.train_seed,
        quick: args.quick,
        results: &results,
        order: &order,
        claims: &claims,
        claims_any_size: &claims_any_size,
        training: &training,
        timings: &timings,
        figures: &figures,
    });
    std::fs::write(args.out.join("report.md"), text)?;

    println!(
        "Table II: one-step test MSE [N^2]\n\n{}",
        table_ii(&results, &order)
    );
    println!(
        "Table III: tracking MAE [um] (best **bold**, second best _italic_)\n\n{}",
        table_iii(&results, &order)
    );
    println!("The paper's claims (PGNN-I, PGNN-II, NNARX: n = 2, activation by nominal tracking):");
    for c in &claims {
        println!(
            "  {} {}: {}",
            if c.holds {
                "holds:        "
            } else {
                "does not hold:"
            },
            c.statement,
            c.detail
        );
    }
    println!("Stricter reading (best nominal configuration of each kind over n = 2 and 4):");
    for c in &claims_any_size {
        println!(
            "  {} {}",
            if c.holds {
                "holds:        "
            } else {
                "does not hold:"
            },
            c.statement
        );
    }
    println!(
        "\nwall time {:.1} s; report, results, models and figures in {}",
        total.elapsed().as_secs_f64(),
        args.out.display()
    );
    Ok(results)
}

/// Runs the subcommand.
pub fn run(args: &Args) -> Result<(), Box<dyn std::error::Error>> {
    let plant = PlantParams::default();
    let evaluator: Box<dyn Evaluator> = if args.in_process {
        Box::new(InProcess { plant })
    } else {
        let (p, c) = (
            args.fmu_dir.join("ClmPlant.fmu"),
            args.fmu_dir.join("PgnnController.fmu"),
        );
        for f in [&p, &c] {
            if !f.exists() {
                return Err(format!("{} not found: build the FMUs with `cargo xtask fmu` first, or pass --fmu-dir or --in-process", f.display()).into());
            }
        }
        let fmu_dir = args.out.join("fmus");
        std::fs::create_dir_all(&fmu_dir)?;
        Box::new(CoSimulation {
            plant: p,
            controller: c,
            fmu_dir,
        })
    };
    study(args, evaluator.as_ref()).map_err(|e| e.to_string())?;
    Ok(())
}
