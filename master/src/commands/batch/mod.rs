//! `pgnn batch`: one system (SSP, SSD, unpacked folder or single FMU), many parameter
//! sets (rows of a CSV), one result CSV per set and one `summary.csv`.
//!
//! - the sets file: `pgnn_cosim::sets` (read within `--max-text-size`, names checked
//!   unique and usable, at most a million sets).
//! - [`shard`]: `--shard I/N`, a fixed hash of the set name.
//! - [`summary`]: `--summary` reductions (an observer), per-set results, `summary.csv`.
//! - [`run`]: every set in a child process, so a crash or hang fails that set only.
//! - [`child`]: the child side (`--one-set`, hidden).
//! - [`gather`]: `--gather DIR`, the per-set results merged.
//! - [`slurm`]: `--slurm`, the shards as a Slurm job array.
//! - [`plot`]: `--plot summary.csv`, a heat map of one column over two others.

mod child;
mod gather;
mod plot;
mod run;
mod shard;
mod slurm;
mod summary;

use std::path::{Path, PathBuf};
use std::sync::atomic::Ordering;
use std::time::{Duration, Instant};

use super::options::positive_seconds;
use super::simulate::{RunArgs, interrupt_flag};
use child::summaries_dir;
use pgnn_cosim::sets::{Set, read_sets};
use shard::Shard;
use summary::{SetResult, Status, SummarySpec, result_path};

/// Arguments of `pgnn batch`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The system (`.ssp`, `.ssd`, unpacked directory, or a single `.fmu`, whose variables
    /// the sets file and `--summary` then name bare, as `pgnn simulate X.fmu` does).
    #[arg(required_unless_present_any = ["gather", "plot"])]
    pub system: Option<PathBuf>,
    /// Parameter sets: a CSV whose header names `component.variable` columns (and
    /// optionally a `name` column, used for the result file); one run per row.
    #[arg(long = "sets", value_name = "SETS.CSV", required_unless_present_any = ["gather", "plot"])]
    pub sets_file: Option<PathBuf>,
    /// Directory for the result CSVs (`<name>.csv`, or `set-<row>.csv`), the per-set
    /// results (`summaries/<name>.json`) and `summary.csv`.
    #[arg(long, required_unless_present_any = ["gather", "plot"])]
    pub out_dir: Option<PathBuf>,
    /// Run only shard I of N (1 <= I <= N): the sets whose name hashes there. Shards
    /// together give what one run gives; merge them with `--gather DIR`.
    #[arg(long, value_name = "I/N")]
    pub shard: Option<Shard>,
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
    /// Skip the sets that already have an ok result in the output folder with the same
    /// parameters (a rerun runs only what failed or never ran).
    #[arg(long)]
    pub resume: bool,
    /// Merge the per-set results in DIR (shards, a Slurm array) into DIR/summary.csv.
    #[arg(long, value_name = "DIR", conflicts_with_all = ["system", "sets_file", "out_dir", "shard", "plot"])]
    pub gather: Option<PathBuf>,
    /// Run this one set in this process (how the batch runs each set).
    #[arg(long, hide = true)]
    pub one_set: Option<String>,
    #[command(flatten)]
    pub slurm: slurm::SlurmArgs,
    #[command(flatten)]
    pub plot: plot::PlotArgs,
    #[command(flatten)]
    pub run: RunArgs,
}

/// The parts every mode but `--gather` needs.
fn required(args: &Args) -> Result<(&Path, &Path, &Path), String> {
    match (&args.system, &args.sets_file, &args.out_dir) {
        (Some(system), Some(sets), Some(out)) => Ok((system, sets, out)),
        _ => Err("give SYSTEM, --sets and --out-dir (or --gather DIR)".into()),
    }
}

pub fn run(args: &Args) -> Result<(), Box<dyn std::error::Error>> {
    if let Some(dir) = &args.gather {
        return gather::run(dir);
    }
    if args.plot.plot.is_some() {
        return plot::run(&args.plot);
    }
    let (system, sets_file, out_dir) = required(args)?;
    if let Some(name) = &args.one_set {
        return child::run_one(args, system, name);
    }
    // The arguments are checked before anything runs or is written.
    args.run.options()?;
    let sets = read_sets(sets_file, args.run.max_text_size)?;
    if args.slurm.slurm {
        if args.shard.is_some() {
            return Err("--slurm makes the shards itself; leave out --shard".into());
        }
        return slurm::run(args, out_dir, &sets);
    }
    run_local(args, out_dir, &sets)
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

/// Runs the sets of this shard (all without `--shard`) on this machine.
fn run_local(args: &Args, out_dir: &Path, sets: &[Set]) -> Result<(), Box<dyn std::error::Error>> {
    let flag = interrupt_flag()?;
    std::fs::create_dir_all(out_dir).map_err(|e| format!("{}: {e}", out_dir.display()))?;
    let mut kept = Vec::new();
    let mut todo: Vec<&Set> = Vec::new();
    for set in sets {
        if args.shard.is_some_and(|s| !s.contains(&set.name)) {
            continue;
        }
        match args.resume.then(|| done_before(out_dir, set)).flatten() {
            Some(previous) => kept.push(previous),
            None => todo.push(set),
        }
    }
    let jobs = args.jobs.map_or_else(default_jobs, usize::from);
    let runner = run::Runner {
        out_dir,
        argv: std::env::args_os().skip(2).collect(),
        timeout: args.timeout,
        jobs,
        interrupt: std::sync::Arc::clone(&flag),
    };
    let wall = Instant::now();
    let results = runner.run(&todo)?;
    let mut failed = 0;
    for r in &results {
        if r.status == Status::Ok {
            let trace = if args.no_traces {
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
    match args.shard {
        None => {
            let mut all = kept;
            all.extend(results.iter().cloned());
            gather::write_and_report(out_dir, &all)?;
        }
        Some(shard) => println!(
            "shard {shard}: {} of {} sets; merge the shards with `pgnn batch --gather {}`",
            results.len() + kept.len(),
            sets.len(),
            out_dir.display()
        ),
    }
    let signal = flag.load(Ordering::Relaxed);
    if signal != 0 {
        eprintln!(
            "pgnn: error: interrupted by {}",
            pgnn_cosim::simulate::signal_name(signal)
        );
        std::process::exit(128 + i32::try_from(signal).unwrap_or(0));
    }
    if failed > 0 {
        return Err(format!("{failed} of {} runs failed", results.len()).into());
    }
    Ok(())
}
