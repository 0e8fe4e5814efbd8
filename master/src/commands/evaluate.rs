//! `pgnn evaluate`: a controller FMU on a plant FMU in closed loop, no dither, one
//! back-and-forth motion per reference (as the study measures): the tracking MAE and the
//! largest error, printed and optionally written as JSON.

use std::collections::BTreeMap;
use std::path::PathBuf;

use pgnn_plant_loop::controller_fmu::shipped;
use pgnn_plant_loop::{PlantLoop, inspect_plant};
use serde::Serialize;

use super::options::{LimitArgs, PortArgs, require_file};

/// Arguments of `pgnn evaluate`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The plant FMU.
    #[arg(long)]
    pub plant: PathBuf,
    /// The controller FMU (from `pgnn export`, or the study's `fmus/`).
    #[arg(long)]
    pub controller: PathBuf,
    #[command(flatten)]
    pub ports: PortArgs,
    /// References, comma-separated: nominal, fast, slow, custom (--distance,
    /// --max-velocity, --max-acceleration, --max-jerk).
    #[arg(long, value_delimiter = ',', default_value = "nominal,fast,slow")]
    pub trajectory: Vec<String>,
    #[command(flatten)]
    pub limits: LimitArgs,
    /// Also write the results as JSON to this file.
    #[arg(long)]
    pub json: Option<PathBuf>,
}

/// What `pgnn evaluate` measured.
#[derive(Debug, Serialize)]
pub struct Evaluation {
    plant: String,
    controller: String,
    input: String,
    output: String,
    feedforward: String,
    fb_gain: f64,
    fb_bandwidth: f64,
    /// Mean |e| over one back-and-forth motion [um], per reference.
    mae_um: BTreeMap<String, f64>,
    /// Largest |e| over it [um], per reference.
    max_error_um: BTreeMap<String, f64>,
    /// Samples of the motion, per reference.
    samples: BTreeMap<String, usize>,
}

/// Runs the subcommand.
pub fn run(args: &Args) -> Result<(), Box<dyn std::error::Error>> {
    require_file(&args.plant, "the plant FMU")?;
    require_file(&args.controller, "the controller FMU")?;
    let motions = args
        .trajectory
        .iter()
        .map(|name| args.limits.motion(name))
        .collect::<Result<Vec<_>, _>>()?;
    let ports = inspect_plant(
        &args.plant,
        args.ports.input.as_deref(),
        args.ports.output.as_deref(),
    )?;
    let controller = shipped(&args.controller)?;
    let plant_loop = PlantLoop {
        step: controller.ts,
        ..PlantLoop::new(&args.plant, ports.topology.clone())
    };
    let mut e = Evaluation {
        plant: args.plant.display().to_string(),
        controller: args.controller.display().to_string(),
        input: ports.topology.plant_input,
        output: ports.topology.plant_output,
        feedforward: controller.model.describe(),
        fb_gain: controller.feedback.gain,
        fb_bandwidth: controller.feedback.bandwidth,
        mae_um: BTreeMap::new(),
        max_error_um: BTreeMap::new(),
        samples: BTreeMap::new(),
    };
    println!(
        "{} with {} (force input {}, position output {})\n  feedforward: {}\n  feedback: {} N/m at {} Hz\n",
        e.plant, e.controller, e.input, e.output, e.feedforward, e.fb_gain, e.fb_bandwidth
    );
    println!("| trajectory | MAE [um] | max error [um] |\n|---|---:|---:|");
    for motion in &motions {
        let trace = plant_loop.track(&args.controller, motion)?;
        let mae = trace.mae_um();
        let max = trace.e.iter().map(|x| x.abs()).fold(0.0, f64::max) * 1e6;
        println!("| {} | {mae:.3} | {max:.3} |", motion.name());
        e.mae_um.insert(motion.name().into(), mae);
        e.max_error_um.insert(motion.name().into(), max);
        e.samples.insert(motion.name().into(), trace.len());
    }
    if let Some(path) = &args.json {
        let json = serde_json::to_string_pretty(&e)?;
        std::fs::write(path, json)
            .map_err(|err| format!("cannot write {}: {err}", path.display()))?;
    }
    Ok(())
}
