//! `pgnn reproduce`: the paper's study end to end (the `pgnn-study` library), through the
//! FMUs by default: `pgnn study` on `ClmPlant.fmu` with the paper's settings (its true
//! parameters known, so the ideal feedforward beside the others). This module parses the
//! arguments; `pgnn study` runs it, shows progress and prints the tables and claims.

use std::path::PathBuf;

use pgnn_physics::identification::ExperimentConfig;
use pgnn_physics::params::PlantParams;
use pgnn_study::extrapolation::Extrapolation;
use pgnn_study::{Simulation, StudyConfig};

use super::study::StudyOptions;

/// Arguments of `pgnn reproduce`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Output folder (report.md, results.json, models/, fmus/, figures).
    #[arg(long, default_value = "out/reproduce")]
    pub out: PathBuf,
    #[command(flatten)]
    pub study: StudyOptions,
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
    let config = args.study.rows(StudyConfig {
        experiment: ExperimentConfig::paper(args.study.seed),
        restarts: args.study.restarts(),
        train_seed: args.study.train_seed,
        quick: args.study.quick,
        ..StudyConfig::paper(&args.out, simulation)
    });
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
pub fn run(args: &Args) -> super::Outcome {
    super::study::execute(&config(args)?, args.study.seeds)
}
