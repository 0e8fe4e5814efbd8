//! The child side of a batch: `pgnn batch one-set NAME` (hidden), the batch described
//! on stdin, runs one set in this process, with the summary observer beside the CSV, and leaves its report in
//! `<out-dir>/summaries/.<name>.report.json` for the parent. The parent runs every set
//! this way, so an FMU that crashes, aborts or hangs takes only its own set with it.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use pgnn_cosim::sets::read_sets;
use pgnn_cosim::simulate::simulate_ssp_observed;
use pgnn_cosim::single_fmu::{instance_name, simulate_fmu_observed};
use serde::{Deserialize, Serialize};

use super::BatchArgs;
use super::summary::SummaryObserver;
use crate::commands::Outcome;
use crate::commands::simulate::{interrupt_flag, interrupted_exit, is_fmu};

/// What a child that finished tells its parent.
#[derive(Debug, Serialize, Deserialize)]
pub struct Report {
    /// The run's summary line (steps, time, speed).
    pub summary: String,
    /// `variable:reduction` and its value.
    pub reductions: Vec<(String, String)>,
}

/// The folder of the per-set files (`<name>.json`, and the children's reports).
pub fn summaries_dir(out_dir: &Path) -> PathBuf {
    out_dir.join("summaries")
}

/// Where the child of set `name` leaves its report.
pub fn report_path(out_dir: &Path, name: &str) -> PathBuf {
    summaries_dir(out_dir).join(format!(".{name}.report.json"))
}

/// Runs set `name` of the batch `args` in this process.
pub fn run_one(args: &BatchArgs, name: &str) -> Outcome {
    let (system, sets_file, out_dir) = (&args.system, &args.sets_file, &args.out_dir);
    let set = read_sets(sets_file, args.run.max_text_size)?
        .into_iter()
        .find(|s| s.name == name)
        .ok_or_else(|| format!("{}: no set named \"{name}\"", sets_file.display()))?;
    let mut options = args.run.options()?;
    options.sets.extend(set.values.iter().cloned());
    let flag = interrupt_flag()?;
    options.interrupt = Some(Arc::clone(&flag));
    let single_fmu = is_fmu(system);
    let prefix = if single_fmu {
        format!("{}.", instance_name(system))
    } else {
        String::new()
    };
    let mut observer = SummaryObserver::new(args.summary.clone(), prefix);
    let out = out_dir.join(format!("{name}.csv"));
    let out = (!args.no_traces).then_some(out.as_path());
    let result = if single_fmu {
        simulate_fmu_observed(system, None, out, &options, None, &mut [&mut observer])
    } else {
        simulate_ssp_observed(system, out, &options, None, &mut [&mut observer])
    };
    let summary = match result {
        Ok(summary) => summary,
        Err(e) => {
            if let Some(exit) = interrupted_exit(&e, &flag) {
                return Err(exit.into());
            }
            return Err(e.into());
        }
    };
    let report = Report {
        summary: summary.to_string(),
        reductions: observer.results(),
    };
    let path = report_path(out_dir, name);
    std::fs::write(&path, serde_json::to_vec(&report)?)
        .map_err(|e| format!("{}: {e}", path.display()))?;
    Ok(())
}
