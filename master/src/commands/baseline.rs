//! `pgnn baseline`: the identification experiment in process, the least-squares
//! baselines, their one-step test MSE and their tracking MAE on the three references.

use pgnn_physics::ParameterError;
use pgnn_physics::evaluation::tracking_mae;
use pgnn_physics::feedforward::{
    FrictionCompensator, IdealFeedforward, InverseModel, MassFeedforward, NoFeedforward,
};
use pgnn_physics::identification::{
    ExperimentConfig, Split, fit_friction, fit_mass, run_experiment,
};
use pgnn_physics::params::{PlantParams, Ripple, TS};
use pgnn_physics::trajectory::Preset;
use serde::Serialize;

/// Arguments of `pgnn baseline`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Amplitude of the plant's force ripple [N] (fundamental at a 0.03 m pitch).
    #[arg(long, default_value_t = Ripple::DEFAULT_AMPLITUDE)]
    ripple_amplitude: f64,
    /// Seed of the identification dither.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Print one JSON object instead of tables.
    #[arg(long)]
    json: bool,
}

/// MAE per reference [um].
#[derive(Debug, Clone, Copy, Serialize)]
pub struct PerReference {
    nominal: f64,
    fast: f64,
    slow: f64,
}

/// Tracking MAE per feedforward [um].
#[derive(Debug, Serialize)]
pub struct MaeTable {
    none: PerReference,
    mass: PerReference,
    friction: PerReference,
    ideal: PerReference,
}

/// One-step test MSE per identified model [N^2].
#[derive(Debug, Serialize)]
pub struct MseTable {
    none: f64,
    mass: f64,
    friction: f64,
}

/// Identified parameters and the settings they came from.
#[derive(Debug, Serialize)]
pub struct Params {
    mass: MassParams,
    friction: FrictionParams,
    plant: PlantParams,
    seed: u64,
    samples: usize,
}

#[derive(Debug, Serialize)]
struct MassParams {
    m: f64,
}

#[derive(Debug, Serialize)]
struct FrictionParams {
    m: f64,
    fv: f64,
    fc: f64,
}

/// Everything `pgnn baseline` reports.
#[derive(Debug, Serialize)]
pub struct Report {
    mae_um: MaeTable,
    mse_n2: MseTable,
    params: Params,
}

fn per_reference<M: InverseModel + Clone>(
    plant: &PlantParams,
    model: &M,
) -> Result<PerReference, ParameterError> {
    let mae = |p| tracking_mae(plant, model.clone(), p, TS).map(|m| m * 1e6);
    Ok(PerReference {
        nominal: mae(Preset::Nominal)?,
        fast: mae(Preset::Fast)?,
        slow: mae(Preset::Slow)?,
    })
}

/// Identifies and evaluates the baselines.
pub fn compute(ripple_amplitude: f64, seed: u64) -> Result<Report, ParameterError> {
    let plant = PlantParams::with_ripple_amplitude(ripple_amplitude);
    plant.validate()?;
    let data = run_experiment(&plant, &ExperimentConfig::paper(seed))?;
    let split = Split::paper(data.usable());
    let mass: MassFeedforward = fit_mass(&data, split.train.clone());
    let friction: FrictionCompensator = fit_friction(&data, split.train.clone());
    let ideal = IdealFeedforward {
        plant: plant.clone(),
        ts: TS,
    };
    Ok(Report {
        mae_um: MaeTable {
            none: per_reference(&plant, &NoFeedforward)?,
            mass: per_reference(&plant, &mass)?,
            friction: per_reference(&plant, &friction)?,
            ideal: per_reference(&plant, &ideal)?,
        },
        mse_n2: MseTable {
            none: data.mse(&NoFeedforward, split.test.clone()),
            mass: data.mse(&mass, split.test.clone()),
            friction: data.mse(&friction, split.test.clone()),
        },
        params: Params {
            mass: MassParams { m: mass.m },
            friction: FrictionParams {
                m: friction.m,
                fv: friction.fv,
                fc: friction.fc,
            },
            plant,
            seed,
            samples: data.u.len(),
        },
    })
}

/// Human-readable tables.
pub fn render(r: &Report) -> String {
    let p = &r.params;
    let mut s = String::new();
    s += &format!(
        "Identification: {} samples, {} (seed {}), ripple {} N\n\n",
        p.samples,
        ExperimentConfig::paper(p.seed).describe(),
        p.seed,
        p.plant.ripple.bound()
    );
    s += "Identified parameters (least squares, training block)\n";
    s += &format!("  mass-acceleration     m = {:.4} kg\n", p.mass.m);
    s += &format!(
        "  friction compensator  m = {:.4} kg   fv = {:.3} N/(m/s)   fc = {:.4} N\n",
        p.friction.m, p.friction.fv, p.friction.fc
    );
    s += &format!(
        "  true (Table I)        m = {:.4} kg   fv = {:.3} N/(m/s)   fc = {:.4} N\n\n",
        p.plant.mass, p.plant.friction.fv, p.plant.friction.fc
    );
    s += "One-step test MSE [N^2]\n";
    s += &format!("  {:<22}{:>12.4e}\n", "none", r.mse_n2.none);
    s += &format!("  {:<22}{:>12.4e}\n", "mass-acceleration", r.mse_n2.mass);
    s += &format!(
        "  {:<22}{:>12.4e}\n\n",
        "friction compensator", r.mse_n2.friction
    );
    s += "Tracking MAE over one back-and-forth motion [um]\n";
    s += &format!(
        "  {:<22}{:>10}{:>10}{:>10}\n",
        "feedforward", "nominal", "fast", "slow"
    );
    let rows = [
        ("none", r.mae_um.none),
        ("mass-acceleration", r.mae_um.mass),
        ("friction compensator", r.mae_um.friction),
        ("ideal (true friction)", r.mae_um.ideal),
    ];
    for (name, m) in rows {
        s += &format!(
            "  {:<22}{:>10.3}{:>10.3}{:>10.3}\n",
            name, m.nominal, m.fast, m.slow
        );
    }
    s
}

/// Runs the subcommand.
pub fn run(args: &Args) -> Result<(), Box<dyn std::error::Error>> {
    let report = compute(args.ripple_amplitude, args.seed)?;
    if args.json {
        println!("{}", serde_json::to_string(&report)?);
    } else {
        print!("{}", render(&report));
    }
    Ok(())
}
