//! `pgnn reproduce`: the paper's study end to end (the `pgnn-study` library), through the
//! FMUs by default; this module parses the arguments, shows progress bars and prints the
//! tables and claims.

use std::path::PathBuf;
use std::sync::Mutex;

use indicatif::{MultiProgress, ProgressBar, ProgressStyle};
use pgnn_physics::identification::ExperimentConfig;
use pgnn_physics::params::PlantParams;
use pgnn_study::claims::Claim;
use pgnn_study::{Progress, Simulation, Stage, StudyConfig, StudyOutcome};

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

/// The study's settings from the arguments.
pub fn config(args: &Args) -> Result<StudyConfig, String> {
    let simulation = if args.in_process {
        Simulation::InProcess(PlantParams::default())
    } else {
        let simulation = Simulation::clm_fmus(&args.fmu_dir);
        if let Simulation::CoSimulation {
            plant, controller, ..
        } = &simulation
        {
            for f in [plant, controller] {
                if !f.exists() {
                    return Err(format!(
                        "{} not found: build the FMUs with `cargo xtask fmu` first, or pass --fmu-dir or --in-process",
                        f.display()
                    ));
                }
            }
        }
        simulation
    };
    let quick_or_paper = if args.quick {
        StudyConfig::QUICK_RESTARTS
    } else {
        StudyConfig::PAPER_RESTARTS
    };
    Ok(StudyConfig {
        experiment: ExperimentConfig::paper(args.seed),
        restarts: args.restarts.unwrap_or(quick_or_paper),
        train_seed: args.train_seed,
        quick: args.quick,
        ..StudyConfig::paper(&args.out, simulation)
    })
}

/// The study's progress as indicatif bars: all configurations, the current one's
/// restarts, and the closed-loop runs.
struct Bars {
    multi: MultiProgress,
    /// The bar of each stage while it runs: training, configuration, evaluation.
    bars: Mutex<[Option<ProgressBar>; 3]>,
}

impl Bars {
    fn new() -> Self {
        Self {
            multi: MultiProgress::new(),
            bars: Mutex::new([None, None, None]),
        }
    }

    fn slot(stage: Stage<'_>) -> usize {
        match stage {
            Stage::Training => 0,
            Stage::Configuration(_) => 1,
            Stage::Evaluation => 2,
        }
    }

    fn bar(&self, stage: Stage<'_>) -> Option<ProgressBar> {
        self.bars.lock().ok()?[Self::slot(stage)].clone()
    }
}

fn style(template: &str) -> ProgressStyle {
    ProgressStyle::with_template(template)
        .expect("valid template")
        .progress_chars("=> ")
}

impl Progress for Bars {
    fn start(&self, stage: Stage<'_>, total: u64) {
        let bar = self.multi.add(ProgressBar::new(total));
        match stage {
            Stage::Training => bar.set_style(style(
                "training     [{bar:30}] {pos}/{len} configurations {elapsed}",
            )),
            Stage::Configuration(name) => {
                bar.set_message(name.to_owned());
                bar.set_style(style("  {msg:<16} [{bar:30}] {pos}/{len} restarts"));
            }
            Stage::Evaluation => bar.set_style(style(
                "evaluating   [{bar:30}] {pos}/{len} closed-loop runs {elapsed}",
            )),
        }
        if let Ok(mut bars) = self.bars.lock() {
            bars[Self::slot(stage)] = Some(bar);
        }
    }

    fn advance(&self, stage: Stage<'_>) {
        if let Some(bar) = self.bar(stage) {
            bar.inc(1);
        }
    }

    fn finish(&self, stage: Stage<'_>) {
        let bar = self
            .bars
            .lock()
            .ok()
            .and_then(|mut bars| bars[Self::slot(stage)].take());
        if let Some(bar) = bar {
            bar.finish_and_clear();
        }
    }
}

fn print_claims(claims: &[Claim], with_detail: bool) {
    for c in claims {
        let verdict = if c.holds {
            "holds:        "
        } else {
            "does not hold:"
        };
        if with_detail {
            println!("  {verdict} {}: {}", c.statement, c.detail);
        } else {
            println!("  {verdict} {}", c.statement);
        }
    }
}

/// Prints Tables II and III and the claims.
fn print(outcome: &StudyOutcome, config: &StudyConfig) {
    println!(
        "Table II: one-step test MSE [N^2]\n\n{}",
        outcome.table_ii()
    );
    println!(
        "Table III: tracking MAE [um] (best **bold**, second best _italic_)\n\n{}",
        outcome.table_iii()
    );
    println!("The paper's claims (PGNN-I, PGNN-II, NNARX: n = 2, activation by nominal tracking):");
    print_claims(&outcome.claims, true);
    println!("Stricter reading (best nominal configuration of each kind over n = 2 and 4):");
    print_claims(&outcome.claims_any_size, false);
    println!(
        "\nwall time {:.1} s; report, results, models and figures in {}",
        outcome.wall_time.as_secs_f64(),
        config.out.display()
    );
}

/// Runs the subcommand.
pub fn run(args: &Args) -> Result<(), Box<dyn std::error::Error>> {
    let config = config(args)?;
    let outcome = pgnn_study::run(&config, &Bars::new())?;
    for w in &outcome.warnings {
        eprintln!("pgnn: warning: {w}");
    }
    print(&outcome, &config);
    Ok(())
}
