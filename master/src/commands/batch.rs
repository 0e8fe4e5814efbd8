//! `pgnn batch`: one SSP system, many parameter sets (rows of a CSV), run across all
//! cores, one result CSV per set.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::Ordering;
use std::time::Instant;

use rayon::prelude::*;

use pgnn_cosim::simulate::simulate_ssp;

use super::simulate::{RunArgs, interrupt_flag};

/// Arguments of `pgnn batch`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The system (`.ssp`, `.ssd` or unpacked directory).
    pub system: PathBuf,
    /// Parameter sets: a CSV whose header names `component.variable` columns (and
    /// optionally a `name` column, used for the result file); one run per row.
    #[arg(long = "sets", value_name = "SETS.CSV")]
    pub sets_file: PathBuf,
    /// Directory for the result CSVs (`<name>.csv`, or `set-<row>.csv`).
    #[arg(long)]
    pub out_dir: PathBuf,
    #[command(flatten)]
    pub run: RunArgs,
}

/// One row of the sets file.
#[derive(Debug)]
struct Set {
    name: String,
    values: Vec<(String, String)>,
}

fn read_sets(path: &Path) -> Result<Vec<Set>, Box<dyn std::error::Error>> {
    let mut reader =
        csv::Reader::from_path(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let header: Vec<String> = reader
        .headers()?
        .iter()
        .map(|h| h.trim().to_owned())
        .collect();
    let mut sets = Vec::new();
    for (row, record) in reader.records().enumerate() {
        let record = record.map_err(|e| format!("{}: {e}", path.display()))?;
        let mut set = Set {
            name: format!("set-{:04}", row + 1),
            values: Vec::new(),
        };
        for (column, field) in header.iter().zip(record.iter()) {
            if column == "name" {
                set.name = field.trim().to_owned();
            } else {
                set.values.push((column.clone(), field.to_owned()));
            }
        }
        if set.name.is_empty() || set.name.contains(['/', '\\']) || set.name.starts_with('.') {
            return Err(format!(
                "{}: row {}: unusable name \"{}\"",
                path.display(),
                row + 1,
                set.name
            )
            .into());
        }
        sets.push(set);
    }
    if sets.is_empty() {
        return Err(format!("{}: no parameter sets", path.display()).into());
    }
    // Each name is a result file: two sets of one name would write one CSV at once.
    let mut rows: HashMap<&str, usize> = HashMap::new();
    for (row, set) in sets.iter().enumerate() {
        if let Some(first) = rows.insert(&set.name, row + 1) {
            return Err(format!(
                "{}: rows {first} and {} are both named \"{}\"; set names must be unique (each names a result file)",
                path.display(),
                row + 1,
                set.name
            )
            .into());
        }
    }
    Ok(sets)
}

pub fn run(args: &Args) -> Result<(), Box<dyn std::error::Error>> {
    let mut base = args.run.options()?;
    let sets = read_sets(&args.sets_file)?;
    let flag = interrupt_flag()?;
    base.interrupt = Some(Arc::clone(&flag));
    std::fs::create_dir_all(&args.out_dir)
        .map_err(|e| format!("{}: {e}", args.out_dir.display()))?;
    let wall = Instant::now();
    let results: Vec<(String, Result<String, String>)> = sets
        .par_iter()
        .map(|set| {
            // After a signal, the sets not started yet are not started.
            if flag.load(Ordering::Relaxed) != 0 {
                return (
                    set.name.clone(),
                    Err("not run: the batch was interrupted".into()),
                );
            }
            let mut options = base.clone();
            options.sets.extend(set.values.iter().cloned());
            let out = args.out_dir.join(format!("{}.csv", set.name));
            let result = simulate_ssp(&args.system, &out, &options, None)
                .map(|summary| format!("{summary} -> {}", out.display()))
                .map_err(|e| e.to_string());
            (set.name.clone(), result)
        })
        .collect();
    let mut failed = 0;
    for (name, result) in &results {
        match result {
            Ok(line) => println!("{name}: {line}"),
            Err(err) => {
                failed += 1;
                eprintln!("{name}: error: {err}");
            }
        }
    }
    println!(
        "{} runs ({} failed) in {:.3} s on {} threads",
        results.len(),
        failed,
        wall.elapsed().as_secs_f64(),
        rayon::current_num_threads()
    );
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
