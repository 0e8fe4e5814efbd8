//! `pgnn identify`: the identification experiment, written as CSV.
//!
//! Without `--plant`, in process on the built-in motor (the paper's settings of
//! `ExperimentConfig::paper`: four nominal cycles, 80 N dither held 0.01 s, feedback only),
//! as `time,u,y`. With `--plant PLANT.fmu`, the same experiment on the user's plant FMU:
//! co-simulated with the controller FMU (feedforward none, dither on) by the master,
//! Gauss-Seidel, written as `time,u,y,r`. `--quantization` and `--position-noise` put an
//! encoder's counts and noise on the measured position (in process, or through a sensor
//! between the plant FMU and the controller FMU), docs/measurement.md.

use std::path::PathBuf;

use pgnn_physics::dither::DitherConfig;
use pgnn_physics::identification::{ExperimentConfig, run_experiment};
use pgnn_physics::measurement::Measurement;
use pgnn_physics::params::{PlantParams, Ripple, TS};
use pgnn_plant_loop::io_csv;
use pgnn_plant_loop::{CoSimulation, Motion, inspect_plant};

use super::options::{PlantArgs, positive_sample_time, require_file};

/// Arguments of `pgnn identify`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Output CSV (time, u, y; plus r with --plant).
    #[arg(long)]
    pub out: PathBuf,
    /// Dither seed.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Back-and-forth cycles of the reference (1 to 100: 39,340 samples each on the
    /// nominal one).
    #[arg(long, default_value_t = ExperimentConfig::paper(0).cycles, value_parser = clap::value_parser!(u64).range(1..=100))]
    pub cycles: u64,
    /// Amplitude of the built-in plant's force ripple [N] (without --plant).
    #[arg(long, default_value_t = Ripple::DEFAULT_AMPLITUDE, conflicts_with = "plant")]
    pub ripple_amplitude: f64,
    #[command(flatten)]
    pub plant: PlantArgs,
    /// Standard deviation of the dither [N] (with --plant).
    #[arg(long, default_value_t = DitherConfig::paper(0).std_dev, requires = "plant")]
    pub dither_std: f64,
    /// How long each dither value is held [s] (with --plant).
    #[arg(long, default_value_t = ExperimentConfig::paper(0).dither_hold_time(), requires = "plant")]
    pub dither_hold: f64,
    /// Sample time of the controller FMU [s] (its `ts` parameter; with --plant): the
    /// reference is planned on its grid, and the data are sampled at it unless --step is
    /// longer. Any positive time (1.25e-4 for 8 kHz, 5e-5 for 20 kHz).
    #[arg(long, default_value_t = TS, requires = "plant", value_parser = positive_sample_time)]
    pub ts: f64,
    /// Communication step [s]: a whole number of samples of --ts (default one sample); the
    /// data are sampled at it (with --plant).
    #[arg(long, requires = "plant")]
    pub step: Option<f64>,
    #[command(flatten)]
    pub measurement: MeasurementArgs,
}

/// The encoder's quantization and noise on the measured position (docs/measurement.md).
#[derive(Debug, Clone, Default, clap::Args)]
pub struct MeasurementArgs {
    /// Encoder count [m]: the measured position (which the feedback sees and the data
    /// record) is rounded to whole counts, e.g. 1e-9, 1e-8, 1e-7 (default: exact).
    #[arg(long, value_parser = metres)]
    pub quantization: Option<f64>,
    /// Standard deviation of white Gaussian noise on the measured position [m], added
    /// before the rounding of --quantization (default: none).
    #[arg(long, value_parser = metres)]
    pub position_noise: Option<f64>,
    /// Seed of the position noise.
    #[arg(long, default_value_t = 0)]
    pub noise_seed: u64,
}

impl MeasurementArgs {
    /// The measurement, `None` without --quantization and --position-noise.
    pub fn measurement(&self) -> Option<Measurement> {
        if self.quantization.is_none() && self.position_noise.is_none() {
            return None;
        }
        Some(Measurement {
            quantization: self.quantization.unwrap_or(0.0),
            noise_std: self.position_noise.unwrap_or(0.0),
            seed: self.noise_seed,
        })
    }
}

/// A length in metres for the command line: a finite number >= 0.
pub fn metres(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(x) if x >= 0.0 && x.is_finite() => Ok(x),
        Ok(x) => Err(format!("{x} is not a finite number of metres >= 0")),
        Err(e) => Err(format!("`{s}`: {e}")),
    }
}

/// The experiment on the user's plant from the arguments.
pub fn plant_experiment(args: &Args) -> Result<ExperimentConfig, Box<dyn std::error::Error>> {
    let paper = ExperimentConfig::paper(args.seed);
    let ts = args.ts;
    let hold = (args.dither_hold / ts).round();
    if !(hold >= 1.0 && hold <= f64::from(u32::MAX) && args.dither_std >= 0.0) {
        return Err(format!(
            "--dither-hold {} s must be at least one sample of {ts} s and --dither-std {} N not negative",
            args.dither_hold, args.dither_std
        )
        .into());
    }
    let motion = args.plant.motion()?;
    let (preset, custom) = match motion {
        Motion::Preset(p) => (p, None),
        Motion::Custom(l) => (paper.preset, Some(l)),
    };
    Ok(ExperimentConfig {
        preset,
        custom,
        cycles: args.cycles,
        dither: DitherConfig {
            std_dev: args.dither_std,
            hold_samples: hold as u32,
            ..paper.dither
        },
        feedback: args.plant.feedback.settings_at(ts)?,
        ts,
        measurement: args.measurement.measurement(),
        ..paper
    })
}

fn on_plant(args: &Args, plant: &std::path::Path) -> Result<(), Box<dyn std::error::Error>> {
    require_file(plant, "the plant FMU")?;
    require_file(&args.plant.controller, "the controller FMU")?;
    let config = plant_experiment(args)?;
    let ports = inspect_plant(
        plant,
        args.plant.ports.input.as_deref(),
        args.plant.ports.output.as_deref(),
    )?;
    let topology = ports.topology;
    let sim = CoSimulation::identification(plant, &args.plant.controller, topology.clone())?
        .with_step(args.step.unwrap_or(args.ts));
    let (data, r) = sim.identify_with_reference(&config)?;
    io_csv::write_with_reference(&args.out, &data, &r)?;
    println!(
        "{} samples of {} s: {} (force input {}, position output {}), {}, feedback {} N/m at {} Hz, seed {} -> {}",
        data.u.len(),
        data.ts,
        plant.display(),
        topology.plant_input,
        topology.plant_output,
        config.describe(),
        config.feedback.gain,
        config.feedback.bandwidth,
        args.seed,
        args.out.display()
    );
    Ok(())
}

/// Runs the subcommand.
pub fn run(args: &Args) -> Result<(), Box<dyn std::error::Error>> {
    if let Some(plant) = &args.plant.plant {
        return on_plant(args, plant);
    }
    args.plant
        .refuse_loop_options("the controller FMU's feedback")?;
    let plant = PlantParams::with_ripple_amplitude(args.ripple_amplitude);
    let config = ExperimentConfig {
        cycles: args.cycles,
        measurement: args.measurement.measurement(),
        ..ExperimentConfig::paper(args.seed)
    };
    let data = run_experiment(&plant, &config)?;
    io_csv::write(&args.out, &data)?;
    let measured = config.measurement.map_or(String::new(), |m| {
        format!(", position measured with {}", m.describe())
    });
    println!(
        "{} samples (seed {}{measured}) -> {}",
        data.u.len(),
        args.seed,
        args.out.display()
    );
    Ok(())
}
