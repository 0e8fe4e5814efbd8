//! `pgnn loop`: the closed loop in process (no FMI), written to CSV: the reference run
//! that the FMUs, the master and other FMI tools are checked against.

use std::path::PathBuf;

use pgnn_models::{FeedforwardKind, FeedforwardModel};
use pgnn_physics::closed_loop::{ClosedLoop, Reference, Trace};
use pgnn_physics::dither::{Dither, DitherConfig};
use pgnn_physics::feedback::FeedbackController;
use pgnn_physics::params::{PlantParams, Ripple, TS};
use pgnn_physics::plant::Plant;
use pgnn_physics::trajectory::{BackAndForth, Preset};

/// Arguments of `pgnn loop`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Feedforward kind: none, mass, friction or ideal.
    #[arg(long, default_value = "friction")]
    feedforward: FeedforwardKind,
    /// Feedforward model file (JSON); default: the baseline identified in process
    /// (the same as the controller FMU's resources).
    #[arg(long)]
    model_file: Option<PathBuf>,
    /// Reference: nominal, fast or slow.
    #[arg(long, default_value = "nominal")]
    trajectory: String,
    /// Back-and-forth cycles.
    #[arg(long, default_value_t = 1)]
    cycles: u64,
    /// Amplitude of the plant's force ripple [N].
    #[arg(long, default_value_t = Ripple::DEFAULT_AMPLITUDE)]
    ripple_amplitude: f64,
    /// Dither standard deviation [N] (0: none).
    #[arg(long, default_value_t = 0.0)]
    dither_std: f64,
    /// Dither seed.
    #[arg(long, default_value_t = 0)]
    dither_seed: u64,
    /// Output CSV: time, r, y, e, u, u_ff, u_fb.
    #[arg(long)]
    out: PathBuf,
}

fn feedforward(args: &Args) -> Result<FeedforwardModel, Box<dyn std::error::Error>> {
    match &args.model_file {
        Some(path) => {
            let dir = path.parent().map(PathBuf::from);
            let name = path
                .file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_default();
            Ok(pgnn_models::load(
                args.feedforward,
                &name,
                dir.as_deref(),
                TS,
            )?)
        }
        None if args.feedforward == FeedforwardKind::None => Ok(FeedforwardModel::None),
        None => pgnn_models::default_baselines()
            .into_iter()
            .find(|m| m.kind() == args.feedforward)
            .ok_or_else(|| {
                format!(
                    "no default model of kind `{}`; give --model-file",
                    args.feedforward
                )
                .into()
            }),
    }
}

/// Writes a trace as CSV with full precision (shortest round-trip representation).
pub fn write_trace(
    path: &std::path::Path,
    trace: &Trace,
) -> Result<(), Box<dyn std::error::Error>> {
    let mut w = csv::Writer::from_path(path)
        .map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    w.write_record(["time", "r", "y", "e", "u", "u_ff", "u_fb"])?;
    for k in 0..trace.len() {
        let row = [
            trace.t[k],
            trace.r[k],
            trace.y[k],
            trace.e[k],
            trace.u[k],
            trace.u_ff[k],
            trace.u_fb[k],
        ];
        w.write_record(row.iter().map(|x| x.to_string()))?;
    }
    w.flush()?;
    Ok(())
}

/// Runs the subcommand.
pub fn run(args: &Args) -> Result<(), Box<dyn std::error::Error>> {
    let preset = Preset::from_name(&args.trajectory).ok_or_else(|| {
        format!(
            "unknown trajectory `{}`; expected nominal, fast or slow",
            args.trajectory
        )
    })?;
    let model = feedforward(args)?;
    let plant = Plant::nominal(PlantParams::with_ripple_amplitude(args.ripple_amplitude))?;
    let reference = Reference::new(BackAndForth::preset(preset, TS).positions(args.cycles));
    let n = reference.len();
    let mut lp = ClosedLoop::new(plant, FeedbackController::pid(TS), model, reference);
    if args.dither_std > 0.0 {
        lp = lp.with_dither(Dither::new(DitherConfig {
            std_dev: args.dither_std,
            hold_samples: 100,
            seed: args.dither_seed,
        })?);
    }
    let trace = lp.run(n);
    write_trace(&args.out, &trace)?;
    println!(
        "{} samples, feedforward {}, MAE {:.3} um -> {}",
        trace.len(),
        args.feedforward,
        trace.mae_um(),
        args.out.display()
    );
    Ok(())
}
