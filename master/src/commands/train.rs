//! `pgnn train`: trains NNARX, PGNN-I or PGNN-II on identification data by trainlm with
//! seeded restarts on all cores, selects with the guard, writes the model file; PGNN-II
//! optionally regularized ([`super::train_regularization`]) and selected by closed-loop
//! tracking on a plant FMU ([`super::train_selection`]).

use std::path::PathBuf;

use indicatif::{ProgressBar, ProgressStyle};
use pgnn_models::FeedforwardModel;
use pgnn_network::{Activation, Kind};
use pgnn_physics::identification::{FitError, IoData, Split, try_fit_friction, try_fit_mass};
use pgnn_training::Regularization;
use pgnn_training::dataset::check_data;
use pgnn_training::prefilter::{Prefilter, prefiltered, record_prefilter};
use pgnn_training::train::{TrainConfig, Training, data_hash, train};

use super::data_file::DataFileArgs;
use super::options::PlantArgs;
use super::train_compliance::{self, ComplianceArgs};
use super::train_regularization::{RegularizationArgs, describe, physics_layer};
use super::train_selection::PlantSelection;

/// Arguments of `pgnn train`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Network: nnarx, pgnn1 or pgnn2; or a least-squares baseline: mass
    /// (mass-acceleration feedforward) or friction (friction compensator), fitted on the
    /// training block of the data as `pgnn baseline` and the study fit them.
    #[arg(long)]
    pub kind: String,
    /// Hidden neurons (1 to 64: the paper's are 2 and 4, and J'J grows as their square).
    #[arg(long, default_value_t = 2, value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(1..=64))]
    pub neurons: usize,
    /// Hidden activation: relu or tanh.
    #[arg(long, default_value = "tanh")]
    pub activation: String,
    /// Restarts from seeded random initial weights (1 to 10000).
    #[arg(long, default_value_t = 50, value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(1..=10_000))]
    pub restarts: usize,
    /// Seed of the initial weights.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Identification data ([`super::data_file`]).
    #[command(flatten)]
    pub data_file: DataFileArgs,
    /// Output model file (JSON).
    #[arg(long)]
    pub out: PathBuf,
    /// Worker threads (default: all cores, at most 1024); the result does not depend on it.
    #[arg(long, value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(1..=1024))]
    pub threads: Option<usize>,
    /// Print one line per restart.
    #[arg(long)]
    pub verbose: bool,
    /// Regularization of PGNN-II.
    #[command(flatten)]
    pub regularization: RegularizationArgs,
    /// Impose the stability certificate (docs/training.md, "Stability certificate of the
    /// recursion"): after every step the weights are
    /// projected onto a Lipschitz bound in u(t-1) of at most 0.99, so that the recursion
    /// is a contraction (the paper's -u(t-1) has bound 1: this gives up that form).
    #[arg(long)]
    pub certify: bool,
    /// Physics compliance on the training points and the operating envelope
    /// ([`super::train_compliance`]).
    #[command(flatten)]
    pub compliance: ComplianceArgs,
    /// Closed-loop selection on a plant FMU ([`super::train_selection`]).
    #[command(flatten)]
    pub plant: PlantArgs,
    /// Zero-phase low-pass filter of u and y before the regressors are built
    /// (docs/measurement.md): `auto` filters at 1000 Hz (at most a fifth of the sample
    /// rate) when the data's estimated position noise exceeds 1e-10 m, as an encoder's
    /// counts or noise make it, and leaves exact data as they are; `none`; or a cutoff in
    /// Hz. The model file records the filter applied.
    #[arg(long, default_value = "auto", value_parser = Prefilter::parse)]
    pub prefilter: Prefilter,
}

/// Parsed settings.
pub fn config(args: &Args) -> Result<TrainConfig, String> {
    let kind = Kind::from_name(&args.kind).ok_or_else(|| {
        format!(
            "unknown --kind `{}`; expected nnarx, pgnn1, pgnn2, mass or friction",
            args.kind
        )
    })?;
    let activation = Activation::from_name(&args.activation).ok_or_else(|| {
        format!(
            "unknown --activation `{}`; expected relu or tanh",
            args.activation
        )
    })?;
    if args.neurons == 0 || args.restarts == 0 {
        return Err("--neurons and --restarts must be at least 1".into());
    }
    let regularization = args.regularization.regularization(kind)?;
    if args.certify && regularization != Regularization::None {
        return Err(
            "--certify applies to the paper's training only, not with --regularization".into(),
        );
    }
    Ok(TrainConfig {
        restarts: args.restarts,
        regularization,
        certify: args
            .certify
            .then_some(pgnn_training::certify::CERTIFY_MAX_LIPSCHITZ),
        ..TrainConfig::paper(kind, activation, args.neurons, args.seed)
    })
}

/// Trains on `data` and returns the training and the selected model file; data too poor
/// for the friction compensator (the PGNNs' physics) are refused.
pub fn train_model(
    data: &IoData,
    config: &TrainConfig,
    progress: &(dyn Fn() + Sync),
) -> Result<(Training, FeedforwardModel), FitError> {
    let split = Split::paper(data.usable());
    let friction = try_fit_friction(data, split.train.clone())?;
    let training = train(data, &split, config, &friction, progress);
    let model = training.model_file(config);
    Ok((training, model))
}

fn quantiles(mut v: Vec<f64>) -> (f64, f64, f64) {
    v.sort_by(f64::total_cmp);
    (v[0], v[v.len() / 2], v[v.len() - 1])
}

/// The summary printed after training; `by_validation` is the validation rule's restart
/// (the guard's choice, which the closed-loop selection may have replaced).
pub fn summary(t: &Training, config: &TrainConfig, by_validation: usize, verbose: bool) -> String {
    let mut s = describe(&config.regularization, t.lcurve.as_ref());
    if let Some(c) = &config.compliance {
        s += &train_compliance::describe(c);
    }
    if let Some(k) = config.pair_penalty {
        s += &train_compliance::describe_pairs(k);
    }
    if verbose {
        s += "restart  epochs  stop              train MSE   valid MSE    test MSE  guard\n";
        for c in &t.candidates {
            s += &format!(
                "{:>7}  {:>6}  {:<16}{:>10.4}  {:>10.4}  {:>10.4}  {}\n",
                c.restart,
                c.epochs,
                c.termination.name(),
                c.train_mse,
                c.validation_mse,
                c.test_mse,
                if c.guard.passed() {
                    "ok".to_string()
                } else {
                    format!(
                        "rejected (max |u| {:.1} N, at rest {:.2} N)",
                        c.guard.max_force, c.guard.max_rest_force
                    )
                }
            );
        }
    }
    let (vmin, vmed, vmax) = quantiles(t.candidates.iter().map(|c| c.validation_mse).collect());
    let (tmin, tmed, tmax) = quantiles(t.candidates.iter().map(|c| c.test_mse).collect());
    let epochs: usize = t.candidates.iter().map(|c| c.epochs).sum();
    s += &format!(
        "{} restarts, {} epochs in all\n",
        t.candidates.len(),
        epochs
    );
    s += &format!(
        "  validation MSE over restarts: min {vmin:.4}  median {vmed:.4}  max {vmax:.4} N^2\n"
    );
    s += &format!(
        "  test MSE over restarts:       min {tmin:.4}  median {tmed:.4}  max {tmax:.4} N^2\n"
    );
    s += &format!(
        "  guard rejected {} of {}",
        t.rejected(),
        t.candidates.len()
    );
    if by_validation != t.best_validation {
        s += &format!(
            "; it changed the validation rule's choice from restart {} to {}",
            t.best_validation, by_validation
        );
    } else if t.rejected() == t.candidates.len() {
        s += "; none passed, so the best validation MSE is kept (flagged in the model file)";
    }
    let b = t.best();
    s += &format!(
        "\nselected restart {}: {} epochs ({}), train {:.4}, validation {:.4}, test {:.4} N^2\n",
        b.restart,
        b.epochs,
        b.termination.name(),
        b.train_mse,
        b.validation_mse,
        b.test_mse
    );
    if let Some(p) = physics_layer(&b.network) {
        s += &p;
    }
    s
}

/// The least-squares baseline `kind` (`mass` or `friction`) on the training block of
/// `data` (the paper's split, as the study fits them), refusing data too poor for it;
/// `None` for a network's kind.
pub fn fit_baseline(kind: &str, data: &IoData) -> Option<Result<FeedforwardModel, FitError>> {
    let train = Split::paper(data.usable()).train;
    match kind {
        "mass" => Some(try_fit_mass(data, train).map(FeedforwardModel::Mass)),
        "friction" => Some(try_fit_friction(data, train).map(FeedforwardModel::Friction)),
        _ => None,
    }
}

/// `pgnn train --kind mass|friction`: the baseline as a model file, with its one-step MSE
/// on the validation and test blocks (what the networks' summary states).
fn run_baseline(args: &Args) -> Result<(), Box<dyn std::error::Error>> {
    let network_only = [
        (args.plant.plant.is_some(), "--plant"),
        (args.certify, "--certify"),
        (
            args.regularization.regularization != "none"
                || args.regularization.lambda.is_some()
                || args.regularization.beta.is_some(),
            "--regularization",
        ),
        (
            args.compliance.compliance_envelope.is_some()
                || args.compliance.compliance_data.is_some()
                || args.compliance.pair_penalty.is_some(),
            "--compliance-envelope / --compliance-data / --pair-penalty",
        ),
    ];
    if let Some((_, option)) = network_only.iter().find(|(set, _)| *set) {
        return Err(format!(
            "{option} applies to the networks' training, not to the least-squares baseline --kind {}",
            args.kind
        )
        .into());
    }
    let data = args.data_file.read()?;
    check_data(&data).map_err(|e| format!("{}: {e}", args.data_file.data.display()))?;
    let model = fit_baseline(&args.kind, &data)
        .expect("a baseline kind")
        .map_err(|e| format!("{}: {e}", args.data_file.data.display()))?;
    let split = Split::paper(data.usable());
    let (validation, test) = (
        data.mse(&model, split.validation.clone()),
        data.mse(&model, split.test.clone()),
    );
    model
        .write(&args.out)
        .map_err(|e| format!("cannot write {}: {e}", args.out.display()))?;
    println!(
        "{} by least squares on {} training samples of {} s\n  one-step MSE: validation {validation:.4}, test {test:.4} N^2\nmodel -> {}",
        model.describe(),
        split.train.len(),
        data.ts,
        args.out.display()
    );
    Ok(())
}

/// Runs the subcommand.
pub fn run(args: &Args) -> Result<(), Box<dyn std::error::Error>> {
    if matches!(args.kind.as_str(), "mass" | "friction") {
        return run_baseline(args);
    }
    let mut config = config(args)?;
    // Before any training: a plant that cannot run is an error now, not after an hour.
    let mut plant = PlantSelection::from_args(&args.plant)?;
    let data = args.data_file.read()?;
    // Before any fit: data no solver could converge on is an error, not a hang.
    check_data(&data).map_err(|e| format!("{}: {e}", args.data_file.data.display()))?;
    let raw_hash = data_hash(&data);
    let (data, chosen) = prefiltered(data, &args.prefilter)
        .map_err(|e| format!("{}: --prefilter: {e}", args.data_file.data.display()))?;
    config.compliance = args.compliance.compliance(&data)?;
    config.pair_penalty = args.compliance.pair_penalty_for(config.kind)?;
    if (config.compliance.is_some() || config.pair_penalty.is_some())
        && config.regularization != Regularization::None
    {
        return Err(
            "--compliance-envelope / --compliance-data / --pair-penalty go with the paper's training, not with --regularization"
                .into(),
        );
    }
    // The candidates run the controller at the data's sample time.
    if let Some(plant) = &mut plant {
        plant
            .at_sample_time(data.ts)
            .map_err(|e| format!("{}: {e}", args.data_file.data.display()))?;
    }
    let lcurve_first = match config.regularization {
        pgnn_training::Regularization::Physics {
            lambda: pgnn_training::Lambda::Auto,
        } => " (after the L-curve)",
        _ => "",
    };
    let bar = ProgressBar::new(config.restarts as u64).with_message(format!(
        "training {}-n{}-{}{lcurve_first}",
        args.kind, args.neurons, args.activation
    ));
    bar.set_style(
        ProgressStyle::with_template("{msg} [{bar:30}] {pos}/{len} restarts {elapsed}")
            .expect("valid template")
            .progress_chars("=> "),
    );
    let name = format!("{}-n{}-{}", args.kind, args.neurons, args.activation);
    let work = || -> Result<_, String> {
        let (mut training, mut model) = train_model(&data, &config, &|| bar.inc(1))
            .map_err(|e| format!("{}: {e}", args.data_file.data.display()))?;
        let Some(plant) = &plant else {
            return Ok((training, model, None));
        };
        bar.set_message(format!("{name}: closed-loop selection"));
        let selection = plant
            .apply(&name, &mut training, &config)
            .map_err(|e| format!("closed-loop selection: {e}"))?;
        model = training.model_file(&config);
        Ok((training, model, Some(selection)))
    };
    let (training, mut model, selection) = match args.threads {
        Some(n) => rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()?
            .install(work),
        None => work(),
    }?;
    bar.finish_and_clear();
    if let Some(why) = training.non_finite_loss() {
        return Err(format!("{why}: no model written to {}", args.out.display()).into());
    }
    record_prefilter(&mut model, &chosen, &raw_hash);
    model
        .write(&args.out)
        .map_err(|e| format!("cannot write {}: {e}", args.out.display()))?;
    if let (Some(path), Some(curve)) = (&args.regularization.lcurve, &training.lcurve) {
        std::fs::write(path, curve.to_csv())
            .map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    }
    let by_validation = selection
        .as_ref()
        .map_or(training.selected, |s| s.by_validation);
    print!(
        "{}",
        summary(&training, &config, by_validation, args.verbose)
    );
    if let (Some(plant), Some(selection)) = (&plant, &selection) {
        print!("{}", plant.describe(selection, args.verbose));
    }
    match &chosen {
        Some((f, rule)) => println!(
            "prefilter: {} Hz, order {} forward and backward, on u and y ({rule})",
            f.cutoff, f.order
        ),
        None => println!("prefilter: none (the data as they are)"),
    }
    // The stability certificate: whether the model's recursion on its own u(t-1) is proven stable.
    println!("certificate: {}", model.certificate().describe());
    println!("model -> {}", args.out.display());
    Ok(())
}
