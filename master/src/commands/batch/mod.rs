//! `pgnn batch`: one system (SSP, SSD, unpacked folder or single FMU), many parameter
//! sets (rows of a CSV), one result CSV per set and one `summary.csv`.
//!
//! - the sets file: `pgnn_cosim::sets` (read within `--max-text-size`, names checked
//!   unique and usable, at most a million sets).
//! - [`BatchArgs`]: what every set runs with; `batch run` and `batch slurm` parse it, and
//!   it goes serialized (JSON on stdin) to each set's process and to each Slurm task.
//! - [`shard`]: `--shard I/N`, a fixed hash of the set name.
//! - [`summary`]: `--summary` reductions (an observer), per-set results, `summary.csv`.
//! - [`run`]: every set in a child process, so a crash or hang fails that set only.
//! - [`child`]: the child side (`batch one-set`, hidden).
//! - [`gather`]: `batch gather DIR`, the per-set results merged.
//! - [`slurm`]: `batch slurm`, the shards as a Slurm job array (`batch task`, hidden).
//! - [`plot`]: `batch plot summary.csv`, a heat map of one column over two others.

mod child;
mod gather;
mod plot;
mod run;
mod shard;
mod slurm;
mod summary;

use std::io::Read;
use std::path::{Path, PathBuf};
use std::sync::atomic::Ordering;
use std::time::{Duration, Instant};

use serde::{Deserialize, Serialize};

use super::options::positive_seconds;
use super::simulate::{RunArgs, interrupt_flag};
use super::{Exit, Outcome, signal_name};
use child::summaries_dir;
use pgnn_cosim::sets::{Set, read_sets};
use shard::Shard;
use summary::{SetResult, Status, SummarySpec, result_path};

/// Arguments of `pgnn batch`.
#[derive(Debug, clap::Args)]
#[command(subcommand_required = true, arg_required_else_help = true)]
pub struct Args {
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands of `pgnn batch`.
#[derive(Debug, clap::Subcommand)]
pub enum Command {
    /// Run every set (or one shard of them) on this machine, each in its own process, and
    /// write summary.csv.
    Run(RunCommand),
    /// Run the sets as a Slurm job array (one task per shard), wait, and gather
    /// summary.csv; run again, it submits only the sets without an ok result.
    Slurm(SlurmCommand),
    /// Merge the per-set results in DIR (shards, a Slurm array) into DIR/summary.csv.
    Gather(gather::GatherArgs),
    /// Draw a heat map of one column of a batch's summary.csv over two others.
    Plot(plot::PlotArgs),
    /// One array task of `batch slurm`: the shard of the batch described on stdin (JSON).
    #[command(hide = true)]
    Task(TaskArgs),
    /// Runs one set of the batch described on stdin (JSON) in this process (how the batch
    /// runs each set).
    #[command(hide = true)]
    OneSet {
        /// The set's name.
        name: String,
    },
}

/// What every set of a batch runs with: the system, the sets, the output folder, the
/// summaries and the run options. Each set's process and each Slurm task get it as JSON,
/// so a new option here reaches them with nothing else to change.
#[derive(Debug, Clone, clap::Args, Serialize, Deserialize)]
pub struct BatchArgs {
    /// The system (`.ssp`, `.ssd`, unpacked directory, or a single `.fmu`, whose variables
    /// the sets file and `--summary` then name bare, as `pgnn simulate X.fmu` does).
    pub system: PathBuf,
    /// Parameter sets: a CSV whose header names `component.variable` columns (and
    /// optionally a `name` column, used for the result file); one run per row.
    #[arg(long = "sets", value_name = "SETS.CSV")]
    pub sets_file: PathBuf,
    /// Directory for the result CSVs (`<name>.csv`, or `set-<row>.csv`), the per-set
    /// results (`summaries/<name>.json`) and `summary.csv`.
    #[arg(long)]
    pub out_dir: PathBuf,
    /// Reduce a variable while the run goes, e.g. `controller.e:mae,maxabs,rms` or
    /// `plant.y:final` (reductions: final, mean, min, max, maxabs, mae, rms); repeatable.
    #[arg(long = "summary", value_name = "VARIABLE:REDUCTIONS")]
    pub summary: Vec<SummarySpec>,
    /// Write no trace CSVs (only the summaries).
    #[arg(long)]
    pub no_traces: bool,
    /// Kill a set that has not finished after this many seconds (SIGTERM, then SIGKILL).
    #[arg(long, value_name = "SECONDS", value_parser = positive_seconds)]
    pub timeout: Option<Duration>,
    /// Sets run at once (default: the number of cores, or in a Slurm job the CPUs it
    /// has on its node).
    #[arg(long, value_parser = clap::value_parser!(u16).range(1..))]
    pub jobs: Option<u16>,
    #[command(
        flatten,
        next_help_heading = "Simulation options (as for pgnn simulate)"
    )]
    pub run: RunArgs,
}

impl BatchArgs {
    /// The batch as the JSON its sets' processes and Slurm tasks read.
    fn to_json(&self) -> Result<String, String> {
        serde_json::to_string(self).map_err(|e| format!("cannot describe the batch: {e}"))
    }

    /// The batch a parent process or a Slurm script gives on stdin.
    fn from_stdin() -> Result<Self, String> {
        // The description is a few KiB; the bound keeps a wrong stdin from filling memory.
        const MOST: u64 = 64 << 20;
        let mut text = Vec::new();
        std::io::stdin()
            .lock()
            .take(MOST)
            .read_to_end(&mut text)
            .map_err(|e| format!("reading the batch description from stdin: {e}"))?;
        serde_json::from_slice(&text)
            .map_err(|e| format!("the batch description on stdin (JSON): {e}"))
    }
}

/// Arguments of `pgnn batch run`.
#[derive(Debug, clap::Args)]
pub struct RunCommand {
    /// Run only shard I of N (1 <= I <= N): the sets whose name hashes there. Shards
    /// together give what one run gives; merge them with `pgnn batch gather DIR`.
    #[arg(long, value_name = "I/N")]
    pub shard: Option<Shard>,
    /// Skip the sets that already have an ok result in the output folder with the same
    /// parameters (a rerun runs only what failed or never ran).
    #[arg(long)]
    pub resume: bool,
    #[command(flatten)]
    pub batch: BatchArgs,
}

/// Arguments of `pgnn batch slurm`.
#[derive(Debug, clap::Args)]
pub struct SlurmCommand {
    #[command(flatten)]
    pub batch: BatchArgs,
    #[command(flatten, next_help_heading = "Slurm options")]
    pub slurm: slurm::SlurmArgs,
}

/// Arguments of the hidden `pgnn batch task` (the batch itself on stdin).
#[derive(Debug, clap::Args)]
pub struct TaskArgs {
    /// The shard this task runs.
    #[arg(long, value_name = "I/N")]
    pub shard: Shard,
    /// Skip the sets that already have an ok result.
    #[arg(long)]
    pub resume: bool,
}

pub fn run(args: &Args) -> Outcome {
    match &args.command {
        Command::Run(run) => {
            let sets = checked_sets(&run.batch)?;
            run_local(&run.batch, run.shard, run.resume, &sets)
        }
        Command::Slurm(cmd) => {
            let sets = checked_sets(&cmd.batch)?;
            slurm::run(&cmd.batch, &cmd.slurm, &sets)
        }
        Command::Gather(gather) => gather::run(&gather.dir),
        Command::Plot(plot) => plot::run(plot),
        Command::Task(task) => {
            let batch = BatchArgs::from_stdin()?;
            let sets = checked_sets(&batch)?;
            run_local(&batch, Some(task.shard), task.resume, &sets)
        }
        Command::OneSet { name } => child::run_one(&BatchArgs::from_stdin()?, name),
    }
}

/// The sets of the batch, its options checked before anything runs or is written.
fn checked_sets(batch: &BatchArgs) -> Result<Vec<Set>, Box<dyn std::error::Error>> {
    batch.run.options()?;
    Ok(read_sets(&batch.sets_file, batch.run.max_text_size)?)
}

/// The earlier ok result of `set` in `out_dir`, if its parameters are the same.
fn done_before(out_dir: &Path, set: &Set) -> Option<SetResult> {
    let previous = SetResult::read(&result_path(&summaries_dir(out_dir), &set.name)).ok()?;
    (previous.status == Status::Ok && previous.parameters == set.values).then_some(previous)
}

/// The sets run at once without `--jobs`: the CPUs Slurm gave this job on its node
/// (`SLURM_CPUS_ON_NODE`, in an array task), else the cores of the machine.
fn default_jobs() -> usize {
    std::env::var("SLURM_CPUS_ON_NODE")
        .ok()
        .and_then(|n| n.trim().parse::<usize>().ok())
        .filter(|&n| n > 0)
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
}

/// Runs the sets of `shard` (all without one) on this machine.
fn run_local(batch: &BatchArgs, shard: Option<Shard>, resume: bool, sets: &[Set]) -> Outcome {
    let out_dir = batch.out_dir.as_path();
    let description = batch.to_json()?;
    let flag = interrupt_flag()?;
    std::fs::create_dir_all(out_dir).map_err(|e| format!("{}: {e}", out_dir.display()))?;
    let mut kept = Vec::new();
    let mut todo: Vec<&Set> = Vec::new();
    for set in sets {
        if shard.is_some_and(|s| !s.contains(&set.name)) {
            continue;
        }
        match resume.then(|| done_before(out_dir, set)).flatten() {
            Some(previous) => kept.push(previous),
            None => todo.push(set),
        }
    }
    let jobs = batch.jobs.map_or_else(default_jobs, usize::from);
    let runner = run::Runner {
        out_dir,
        description,
        timeout: batch.timeout,
        jobs,
        interrupt: std::sync::Arc::clone(&flag),
    };
    let wall = Instant::now();
    let results = runner.run(&todo)?;
    let mut failed = 0;
    for r in &results {
        if r.status == Status::Ok {
            let trace = if batch.no_traces {
                String::new()
            } else {
                format!(" -> {}", out_dir.join(format!("{}.csv", r.name)).display())
            };
            println!("{}: {}{trace}", r.name, r.summary);
        } else {
            failed += 1;
            eprintln!("{}: error: {}: {}", r.name, r.status.name(), r.reason);
        }
    }
    if !kept.is_empty() {
        println!("{} sets kept from an earlier run (--resume)", kept.len());
    }
    println!(
        "{} runs ({} failed) in {:.3} s on {} jobs",
        results.len(),
        failed,
        wall.elapsed().as_secs_f64(),
        jobs
    );
    match shard {
        None => {
            let mut all = kept;
            all.extend(results.iter().cloned());
            gather::write_and_report(out_dir, &all)?;
        }
        Some(shard) => println!(
            "shard {shard}: {} of {} sets; merge the shards with `pgnn batch gather {}`",
            results.len() + kept.len(),
            sets.len(),
            out_dir.display()
        ),
    }
    let signal = flag.load(Ordering::Relaxed);
    if signal != 0 {
        let name = signal_name(i32::try_from(signal).unwrap_or(0));
        return Err(Exit::signal(signal, format!("error: interrupted by {name}")).into());
    }
    if failed > 0 {
        return Err(format!("{failed} of {} runs failed", results.len()).into());
    }
    Ok(())
}
