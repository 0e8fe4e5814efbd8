//! `pgnn reproduce`: the paper's study end to end (the `pgnn-study` library), through the
//! FMUs by default: `pgnn study` on `ClmPlant.fmu` with the paper's settings (its true
//! parameters known, so the ideal feedforward beside the others). This module parses the
//! arguments; `pgnn study` runs it, shows progress and prints the tables and claims.

use std::path::PathBuf;

use pgnn_physics::identification::ExperimentConfig;
use pgnn_physics::params::PlantParams;
use pgnn_study::extrapolation::Extrapolation;
use pgnn_study::{Simulation, StudyConfig};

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
    /// Repeat the study for K pairs of seeds (--seed + i, --train-seed + i), each into
    /// OUT/seeds-<seed>-<train seed>/, and write how often each claim holds to
    /// OUT/seeds.md and seeds.json.
    #[arg(long, value_name = "K", value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(1..=1000))]
    pub seeds: Option<usize>,
    /// Add the regularized and orthogonal-projection PGNN-II (pgnn2r-*, pgnn2o-*), the
    /// parameter drift and the stability certificates to the tables (beyond the paper).
    #[arg(long)]
    pub extended: bool,
    /// Also train PGNN-I and PGNN-II with the stability certificate imposed (pgnn1c-*,
    /// pgnn2c-*: after every trainlm step the weights are projected onto a Lipschitz bound
    /// in u(t-1) of at most 0.99, SPEC 6c), beside the others (beyond the paper).
    #[arg(long)]
    pub certify: bool,
    /// Add the x rows (pgnn1x-*, pgnn2x-*, mass-x, friction-x; beyond the paper): identified
    /// over the envelope the study declares for the paper's motor (0.25 m/s, 20 m/s^2, the
    /// 0.05 m stroke) and trained with physics compliance on its grid; their claims beside
    /// the paper's (docs/extrapolation.md).
    #[arg(long)]
    pub extrapolation: bool,
    /// With --extrapolation: gamma_ZE of the x rows' physics compliance, a number >= 0 (0:
    /// envelope identification alone) or `auto`, the default (per configuration the best of
    /// 0.01, 0.1 and 1 by the closed-loop score over the envelope's motions).
    #[arg(long, default_value = "auto", allow_negative_numbers = true)]
    pub compliance_envelope: String,
    /// With --extrapolation: identification motions per round (0.25 m/s halved per
    /// level); 0 keeps the paper's identification, so the x rows differ from the plain
    /// ones by the compliance alone (for comparison).
    #[arg(long, default_value_t = 4)]
    pub envelope_levels: u32,
    /// With --extrapolation: also penalize the differences of the collinear pairs'
    /// physical weights in the x rows' PGNN-II physics layer with weight KAPPA (off by
    /// default; docs/extrapolation.md).
    #[arg(long, value_name = "KAPPA")]
    pub pair_penalty: Option<f64>,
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
    let config = StudyConfig {
        experiment: ExperimentConfig::paper(args.seed),
        restarts: super::study::restarts(args.restarts, args.quick),
        train_seed: args.train_seed,
        quick: args.quick,
        ..StudyConfig::paper(&args.out, simulation)
    };
    let config = if args.extended {
        config.extended()
    } else {
        config
    };
    let config = if args.certify {
        config.certified()
    } else {
        config
    };
    if let Some(k) = args.pair_penalty {
        if !(args.extrapolation && k >= 0.0 && k.is_finite()) {
            return Err(format!(
                "--pair-penalty takes a finite number >= 0 (got {k}) and goes with --extrapolation"
            ));
        }
    }
    Ok(if args.extrapolation {
        config.with_extrapolation(Extrapolation {
            gamma: super::study::gamma(&args.compliance_envelope)?,
            levels: args.envelope_levels,
            pair_penalty: args.pair_penalty,
            ..Extrapolation::paper()
        })
    } else {
        config
    })
}

/// Runs the subcommand: `pgnn study` on `ClmPlant.fmu` with the paper's settings.
pub fn run(args: &Args) -> Result<(), Box<dyn std::error::Error>> {
    super::study::execute(&config(args)?, args.seeds)
}
