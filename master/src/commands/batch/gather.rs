//! `pgnn batch gather DIR`: merges the per-set results a batch left in
//! `DIR/summaries/` (from one run, from shards, from a Slurm array and its reruns) into
//! `DIR/summary.csv`, one row per set in the order of the sets file.

use std::path::{Path, PathBuf};

use super::child::summaries_dir;
use super::summary::{SetResult, Status, write_summary_csv};

/// Arguments of `pgnn batch gather`.
#[derive(Debug, clap::Args)]
pub struct GatherArgs {
    /// The output folder of the batch (its `--out-dir`): reads DIR/summaries/, writes
    /// DIR/summary.csv.
    #[arg(value_name = "DIR")]
    pub dir: PathBuf,
}

/// Every `summaries/<name>.json` of `out_dir` (the hidden files are the children's).
pub fn read_results(out_dir: &Path) -> Result<Vec<SetResult>, Box<dyn std::error::Error>> {
    let dir = summaries_dir(out_dir);
    let entries = std::fs::read_dir(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let mut results = Vec::new();
    for entry in entries {
        let entry = entry?;
        let file = entry.file_name();
        let file = file.to_string_lossy();
        if file.starts_with('.') || !file.ends_with(".json") {
            continue;
        }
        results.push(SetResult::read(&entry.path())?);
    }
    results.sort_by(|a, b| (a.row, &a.name).cmp(&(b.row, &b.name)));
    Ok(results)
}

/// Writes `summary.csv` of `results` into `out_dir` and says what failed; the number of
/// sets that are not ok.
pub fn write_and_report(
    out_dir: &Path,
    results: &[SetResult],
) -> Result<usize, Box<dyn std::error::Error>> {
    let path = out_dir.join("summary.csv");
    write_summary_csv(&path, results)?;
    let failed: Vec<&SetResult> = results.iter().filter(|r| r.status != Status::Ok).collect();
    for r in &failed {
        eprintln!("{}: {}: {}", r.name, r.status.name(), r.reason);
    }
    println!(
        "{} sets ({} not ok) -> {}",
        results.len(),
        failed.len(),
        path.display()
    );
    Ok(failed.len())
}

/// The `gather DIR` command.
pub fn run(dir: &Path) -> crate::commands::Outcome {
    let results = read_results(dir)?;
    if results.is_empty() {
        return Err(format!("{}: no set results", summaries_dir(dir).display()).into());
    }
    let failed = write_and_report(dir, &results)?;
    if failed > 0 {
        return Err(format!("{failed} of {} sets did not complete", results.len()).into());
    }
    Ok(())
}
