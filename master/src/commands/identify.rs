//! `pgnn identify`: the identification experiment in process (the paper's settings of
//! `ExperimentConfig::paper`: four nominal cycles, 80 N dither held 0.01 s, feedback
//! only), written as `time,u,y`.

use std::path::PathBuf;

use pgnn_physics::identification::{ExperimentConfig, run_experiment};
use pgnn_physics::params::{PlantParams, Ripple};
use pgnn_study::io_csv;

/// Arguments of `pgnn identify`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Output CSV (time, u, y).
    #[arg(long)]
    pub out: PathBuf,
    /// Dither seed.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Back-and-forth cycles of the nominal reference (1 to 100: 39,340 samples each).
    #[arg(long, default_value_t = ExperimentConfig::paper(0).cycles, value_parser = clap::value_parser!(u64).range(1..=100))]
    pub cycles: u64,
    /// Amplitude of the plant's force ripple [N].
    #[arg(long, default_value_t = Ripple::DEFAULT_AMPLITUDE)]
    pub ripple_amplitude: f64,
}

/// Runs the subcommand.
pub fn run(args: &Args) -> Result<(), Box<dyn std::error::Error>> {
    let plant = PlantParams::with_ripple_amplitude(args.ripple_amplitude);
    let config = ExperimentConfig {
        cycles: args.cycles,
        ..ExperimentConfig::paper(args.seed)
    };
    let data = run_experiment(&plant, &config)?;
    io_csv::write(&args.out, &data)?;
    println!(
        "{} samples (seed {}) -> {}",
        data.u.len(),
        args.seed,
        args.out.display()
    );
    Ok(())
}
