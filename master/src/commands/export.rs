//! `pgnn export`: a controller FMU that ships a model file as its default feedforward and
//! the feedback settings as its start values, made from the packaged `PgnnController.fmu`
//! by the study's export function (the one that writes the study's FMU per model).

use std::path::PathBuf;

use pgnn_models::FeedforwardModel;
use pgnn_plant_loop::controller_fmu::{export_controller, read_template};

use super::options::{DEFAULT_CONTROLLER, FeedbackArgs, require_file};

/// Arguments of `pgnn export`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The model file: from `pgnn train`, or a baseline the study writes
    /// (`models/mass.json`, `models/friction.json`).
    #[arg(long)]
    pub model: PathBuf,
    #[command(flatten)]
    pub feedback: FeedbackArgs,
    /// The controller FMU to export from (from `cargo xtask fmu`).
    #[arg(long, default_value = DEFAULT_CONTROLLER)]
    pub controller: PathBuf,
    /// The controller FMU to write.
    #[arg(long)]
    pub out: PathBuf,
}

/// Runs the subcommand.
pub fn run(args: &Args) -> Result<(), Box<dyn std::error::Error>> {
    let model = FeedforwardModel::read(&args.model)?;
    let feedback = args.feedback.settings()?;
    require_file(&args.controller, "the controller FMU to export from")?;
    let template = read_template(&args.controller)?;
    let contents = export_controller(&template, &model, &feedback, &args.out)
        .map_err(|e| format!("{}: {e}", args.model.display()))?;
    println!(
        "{} -> {}\n  feedforward: {}\n  feedback: {} N/m at {} Hz\n  GUID {}",
        args.model.display(),
        args.out.display(),
        model.describe(),
        feedback.gain,
        feedback.bandwidth,
        contents.model_description.guid
    );
    Ok(())
}
