//! `pgnn batch slurm`: the sets as a Slurm job array. One array task per shard (the
//! task count from the sets still without a result and `--sets-per-task`), every task
//! running `pgnn batch task --shard $SLURM_ARRAY_TASK_ID/N --resume` on a node of the
//! cluster, into the same output folder on the shared file system. What the tasks run is
//! the parsed [`BatchArgs`] serialized into the script (JSON on the task's stdin), not
//! the submitting command's text. The master submits with `sbatch`, waits (`scontrol show
//! job`; `sacct` needs a database a small cluster may not have), gathers `summary.csv`
//! and names each failed task with its Slurm state and log file. Run again, it submits
//! only the sets that have no ok result.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Duration;

use super::child::summaries_dir;
use super::shard::shard_of;
use super::summary::{SetResult, Status};
use super::{BatchArgs, done_before, gather};
use crate::commands::Outcome;
use pgnn_cosim::sets::Set;

/// The options of the job array.
#[derive(Debug, Clone, clap::Args)]
pub struct SlurmArgs {
    /// The partition to submit to (sbatch --partition).
    #[arg(long)]
    pub partition: Option<String>,
    /// Most array tasks running at once (the array's `%K`).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..))]
    pub max_parallel: Option<u32>,
    /// Time limit of each task (sbatch --time, e.g. 00:30:00).
    #[arg(long)]
    pub time: Option<String>,
    /// One more sbatch option for the script, e.g. `--sbatch-arg=--mem=2G`; repeatable.
    #[arg(long, allow_hyphen_values = true, value_name = "ARG")]
    pub sbatch_arg: Vec<String>,
    /// Print the script and submit nothing.
    #[arg(long)]
    pub dry_run: bool,
    /// Submit and return at once (gather later with `pgnn batch gather DIR`).
    #[arg(long)]
    pub no_wait: bool,
    /// Sets per array task (the task count is the sets to run over this, rounded up);
    /// default 1, or as many as keep the array within 1000 tasks (Slurm's default
    /// MaxArraySize is 1001).
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..))]
    pub sets_per_task: Option<u64>,
}

/// Most array tasks without `--sets-per-task`.
const MAX_TASKS: u64 = 1000;

/// The array's task count for `sets` sets.
fn task_count(sets: u64, sets_per_task: Option<u64>) -> u64 {
    let per_task = sets_per_task.unwrap_or_else(|| sets.div_ceil(MAX_TASKS).max(1));
    sets.div_ceil(per_task)
}

/// One shell word, quoted (single quotes; a quote inside as '\'').
fn quote(word: &str) -> String {
    format!("'{}'", word.replace('\'', r"'\''"))
}

/// The line after which the script holds the batch's description, and which ends it
/// (the description is one line of JSON, which starts with `{`).
const END: &str = "END_OF_BATCH";

/// What the script is made of.
#[derive(Debug)]
pub struct Script<'a> {
    pub tasks: u64,
    pub slurm: &'a SlurmArgs,
    /// The pgnn binary and its working folder.
    pub exe: PathBuf,
    pub cwd: PathBuf,
    /// What every task runs: [`BatchArgs`] as JSON.
    pub description: String,
    pub log_dir: PathBuf,
}

impl Script<'_> {
    pub fn text(&self) -> String {
        let mut s = String::from("#!/bin/bash\n");
        s.push_str("#SBATCH --job-name=pgnn-batch\n");
        let throttle = self
            .slurm
            .max_parallel
            .map_or_else(String::new, |k| format!("%{k}"));
        s.push_str(&format!("#SBATCH --array=1-{}{throttle}\n", self.tasks));
        s.push_str(&format!(
            "#SBATCH --output={}\n",
            self.log_dir.join("task-%a.log").display()
        ));
        s.push_str(&format!("#SBATCH --chdir={}\n", self.cwd.display()));
        if let Some(p) = &self.slurm.partition {
            s.push_str(&format!("#SBATCH --partition={p}\n"));
        }
        if let Some(t) = &self.slurm.time {
            s.push_str(&format!("#SBATCH --time={t}\n"));
        }
        for a in &self.slurm.sbatch_arg {
            s.push_str(&format!("#SBATCH {a}\n"));
        }
        s.push_str("# One shard of the sets per array task; the sets with a result are skipped.\n");
        s.push_str("# The batch (system, sets, output folder, options) follows as JSON.\n");
        s.push_str("set -eu\n");
        s.push_str(&format!(
            "exec {} batch task --shard \"${{SLURM_ARRAY_TASK_ID}}/{}\" --resume <<'{END}'\n",
            quote(&self.exe.display().to_string()),
            self.tasks
        ));
        s.push_str(&self.description);
        s.push_str(&format!("\n{END}\n"));
        s
    }
}

/// A Slurm state in which a job or task is over.
fn is_final(state: &str) -> bool {
    !matches!(
        state,
        "PENDING"
            | "RUNNING"
            | "CONFIGURING"
            | "COMPLETING"
            | "REQUEUED"
            | "RESIZING"
            | "SUSPENDED"
    )
}

/// One array task as `scontrol -o show job` gives it.
#[derive(Debug, Clone, PartialEq)]
pub struct TaskState {
    /// `None` for the line of tasks not started yet (`ArrayTaskId=2-4`).
    pub task: Option<u64>,
    pub state: String,
    pub exit_code: String,
    pub log: String,
}

/// Parses `scontrol -o show job J`: one line per job record, `Key=Value` words.
pub fn parse_scontrol(text: &str) -> Vec<TaskState> {
    text.lines()
        .filter(|l| l.contains("JobId="))
        .map(|line| {
            let field = |key: &str| {
                line.split_whitespace()
                    .find_map(|w| w.strip_prefix(key).and_then(|v| v.strip_prefix('=')))
                    .unwrap_or("")
                    .to_owned()
            };
            TaskState {
                task: field("ArrayTaskId").parse().ok(),
                state: field("JobState"),
                exit_code: field("ExitCode"),
                log: field("StdOut"),
            }
        })
        .collect()
}

fn command_output(cmd: &mut Command) -> Result<String, Box<dyn std::error::Error>> {
    let o = cmd
        .output()
        .map_err(|e| format!("{:?}: {e} (is Slurm installed here?)", cmd.get_program()))?;
    if !o.status.success() {
        return Err(format!(
            "{:?} failed: {}",
            cmd.get_program(),
            String::from_utf8_lossy(&o.stderr).trim()
        )
        .into());
    }
    Ok(String::from_utf8_lossy(&o.stdout).into_owned())
}

/// Waits until every task of job `job` is over and returns them.
fn wait_for(job: &str) -> Result<Vec<TaskState>, Box<dyn std::error::Error>> {
    loop {
        let o = Command::new("scontrol")
            .args(["-o", "show", "job", job])
            .output()?;
        let text = String::from_utf8_lossy(&o.stdout);
        let tasks = parse_scontrol(&text);
        if !o.status.success() && tasks.is_empty() {
            // Purged (past MinJobAge): over, states unknown.
            return Ok(tasks);
        }
        if tasks.iter().all(|t| t.task.is_some() && is_final(&t.state)) {
            return Ok(tasks);
        }
        std::thread::sleep(Duration::from_millis(500));
    }
}

/// The `slurm` command.
pub fn run(batch: &BatchArgs, slurm: &SlurmArgs, sets: &[Set]) -> Outcome {
    let out_dir = batch.out_dir.as_path();
    let todo: Vec<&Set> = sets
        .iter()
        .filter(|s| done_before(out_dir, s).is_none())
        .collect();
    let names: Vec<&str> = sets.iter().map(|s| s.name.as_str()).collect();
    if todo.is_empty() {
        println!("every set has a result; nothing to submit");
        return finish(out_dir, &names, &[], 0);
    }
    let tasks = task_count(todo.len() as u64, slurm.sets_per_task);
    let log_dir = std::path::absolute(out_dir.join("slurm"))?;
    let script = Script {
        tasks,
        slurm,
        exe: std::env::current_exe()?,
        cwd: std::env::current_dir()?,
        description: batch.to_json()?,
        log_dir: log_dir.clone(),
    };
    let text = script.text();
    if slurm.dry_run {
        print!("{text}");
        return Ok(());
    }
    std::fs::create_dir_all(&log_dir).map_err(|e| format!("{}: {e}", log_dir.display()))?;
    let results = summaries_dir(out_dir);
    std::fs::create_dir_all(&results)?;
    // The old failures of the sets submitted again go: a task that dies before a set's
    // new result then leaves no stale reason behind, but a row that says it died.
    for set in &todo {
        let _ = std::fs::remove_file(super::summary::result_path(&results, &set.name));
    }
    let path = log_dir.join("batch.sbatch");
    std::fs::write(&path, &text).map_err(|e| format!("{}: {e}", path.display()))?;
    let submitted = command_output(Command::new("sbatch").arg("--parsable").arg(&path))?;
    let job = submitted.trim().split(';').next().unwrap_or("").to_owned();
    println!(
        "submitted job {job}: {tasks} array tasks for {} sets ({} of {} without a result), logs in {}",
        todo.len(),
        todo.len(),
        sets.len(),
        log_dir.display()
    );
    if slurm.no_wait {
        println!("when it is done: pgnn batch gather {}", out_dir.display());
        return Ok(());
    }
    let states = wait_for(&job)?;
    write_tasks_csv(&log_dir.join(format!("tasks-{job}.csv")), &job, &states)?;
    finish(
        out_dir,
        &names,
        &todo_with_tasks(&todo, tasks, &states),
        states.len(),
    )
}

/// Each set run by this submission, with the state of the task that ran it.
fn todo_with_tasks<'a>(
    todo: &[&'a Set],
    tasks: u64,
    states: &[TaskState],
) -> Vec<(&'a Set, u64, Option<TaskState>)> {
    todo.iter()
        .map(|set| {
            let task = shard_of(&set.name, tasks);
            let state = states.iter().find(|t| t.task == Some(task)).cloned();
            (*set, task, state)
        })
        .collect()
}

fn write_tasks_csv(
    path: &Path,
    job: &str,
    states: &[TaskState],
) -> Result<(), Box<dyn std::error::Error>> {
    let mut w = csv::Writer::from_path(path)?;
    w.write_record(["job", "task", "state", "exit_code", "log"])?;
    for t in states {
        let task = t.task.map_or_else(String::new, |n| n.to_string());
        w.write_record([job, &task, &t.state, &t.exit_code, &t.log])?;
    }
    w.flush()?;
    Ok(())
}

/// Names the failed tasks, records a set whose task left no result, and writes
/// `summary.csv` of the sets of the file.
fn finish(
    out_dir: &Path,
    names: &[&str],
    ran: &[(&Set, u64, Option<TaskState>)],
    task_count: usize,
) -> Outcome {
    let dir = summaries_dir(out_dir);
    let mut reported = Vec::new();
    for (set, task, state) in ran {
        let (state_name, log) = state
            .as_ref()
            .map_or(("unknown", ""), |t| (t.state.as_str(), t.log.as_str()));
        let result = SetResult::read(&super::summary::result_path(&dir, &set.name)).ok();
        let ok = result.as_ref().is_some_and(|r| r.status == Status::Ok);
        if ok {
            continue;
        }
        if !reported.contains(task) {
            eprintln!("array task {task}: {state_name}, log {log}");
            reported.push(*task);
        }
        match result {
            Some(r) => eprintln!("  {}: {}: {}", r.name, r.status.name(), r.reason),
            None => {
                // The task died before the set's result was written (Slurm's time limit,
                // a node failure): a row that says so.
                let r = SetResult {
                    row: set.row,
                    name: set.name.clone(),
                    parameters: set.values.clone(),
                    status: Status::Failed,
                    reason: format!("no result: Slurm array task {task} ended {state_name}"),
                    reductions: Vec::new(),
                    wall_time_s: 0.0,
                    summary: String::new(),
                };
                eprintln!("  {}: {}", r.name, r.reason);
                r.write(&dir)?;
            }
        }
    }
    if task_count > 0 {
        println!("{task_count} array tasks over, {} failed", reported.len());
    }
    let results: Vec<SetResult> = gather::read_results(out_dir)?
        .into_iter()
        .filter(|r| names.contains(&r.name.as_str()))
        .collect();
    let failed = gather::write_and_report(out_dir, &results)?;
    if failed > 0 {
        return Err(format!(
            "{failed} of {} sets have no ok result; run the same command again to resubmit only those",
            names.len()
        )
        .into());
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    use clap::Parser;

    /// `pgnn batch` as the binary parses it.
    #[derive(Debug, Parser)]
    struct Batch {
        #[command(subcommand)]
        command: super::super::Command,
    }

    fn parse_slurm(argv: &[&str]) -> (BatchArgs, SlurmArgs) {
        let all = std::iter::once("batch").chain(argv.iter().copied());
        match Batch::try_parse_from(all).unwrap().command {
            super::super::Command::Slurm(c) => (c.batch, c.slurm),
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn every_option_of_the_batch_reaches_the_tasks_and_no_slurm_one() {
        let (batch, slurm) = parse_slurm(&[
            "slurm",
            "sys.ssp",
            "--sets",
            "s.csv",
            "--out-dir",
            "out",
            "--partition",
            "p",
            "--max-parallel=2",
            "--time",
            "00:10:00",
            "--sbatch-arg=--mem=1G",
            "--sbatch-arg",
            "--exclusive",
            "--dry-run",
            "--sets-per-task",
            "4",
            "--no-wait",
            "--summary",
            "a.y:final,rms",
            "--summary",
            "b.e:maxabs",
            "--no-traces",
            "--timeout",
            "2.5",
            "--jobs",
            "3",
            "--step",
            "0.01",
            "--start-time",
            "0.5",
            "--stop-time",
            "2",
            "--algorithm",
            "jacobi",
            "--parallel",
            "--set",
            "a.label=it's",
            "--record",
            "a.y",
            "--decimation",
            "3",
            "--fmu-log",
            "--lenient",
            "--allow-outside-paths",
            "--max-unpacked-size",
            "2G",
            "--max-entries",
            "7",
            "--max-ratio",
            "9",
            "--max-text-size",
            "1K",
        ]);
        assert_eq!(slurm.sbatch_arg, ["--mem=1G", "--exclusive"]);
        let json = batch.to_json().unwrap();
        let task: BatchArgs = serde_json::from_str(&json).unwrap();
        assert_eq!(format!("{task:?}"), format!("{batch:?}"));
        assert!(
            json.contains(r#""summary":["a.y:final,rms","b.e:maxabs"]"#),
            "{json}"
        );
        assert!(json.contains(r#""algorithm":"jacobi""#), "{json}");
        for slurm_only in ["partition", "sbatch", "dry_run", "no_wait", "sets_per_task"] {
            assert!(!json.contains(slurm_only), "{slurm_only} in {json}");
        }
        // The defaults go as they are, too.
        let (plain, _) = parse_slurm(&["slurm", "sys.ssp", "--sets", "s.csv", "--out-dir", "o"]);
        let task: BatchArgs = serde_json::from_str(&plain.to_json().unwrap()).unwrap();
        assert_eq!(format!("{task:?}"), format!("{plain:?}"));
    }

    #[test]
    fn the_script_runs_one_shard_per_task() {
        let (batch, slurm) = parse_slurm(&[
            "slurm",
            "sys.ssp",
            "--sets",
            "s.csv",
            "--out-dir",
            "out",
            "--set",
            "a.label=it's",
            "--partition",
            "debug",
            "--max-parallel",
            "2",
            "--time",
            "00:05:00",
            "--sbatch-arg=--mem=1G",
        ]);
        let description = batch.to_json().unwrap();
        let script = Script {
            tasks: 4,
            slurm: &slurm,
            exe: "/opt/pgnn/bin/pgnn".into(),
            cwd: "/shared/study".into(),
            description: description.clone(),
            log_dir: "/shared/study/out/slurm".into(),
        };
        let text = script.text();
        assert_eq!(
            text,
            format!(
                "#!/bin/bash\n\
                 #SBATCH --job-name=pgnn-batch\n\
                 #SBATCH --array=1-4%2\n\
                 #SBATCH --output=/shared/study/out/slurm/task-%a.log\n\
                 #SBATCH --chdir=/shared/study\n\
                 #SBATCH --partition=debug\n\
                 #SBATCH --time=00:05:00\n\
                 #SBATCH --mem=1G\n\
                 # One shard of the sets per array task; the sets with a result are skipped.\n\
                 # The batch (system, sets, output folder, options) follows as JSON.\n\
                 set -eu\n\
                 exec '/opt/pgnn/bin/pgnn' batch task --shard \"${{SLURM_ARRAY_TASK_ID}}/4\" --resume <<'END_OF_BATCH'\n\
                 {description}\n\
                 END_OF_BATCH\n"
            )
        );
        // One line of JSON, which no shell expands (the quoted delimiter) and which
        // cannot end the here-document early.
        assert!(!description.contains('\n') && description.starts_with('{'));
        assert!(
            description.contains(r#""sets":["a.label=it's"]"#),
            "{description}"
        );
    }

    #[test]
    fn the_task_count_follows_the_sets() {
        assert_eq!(task_count(16, Some(4)), 4);
        assert_eq!(task_count(17, Some(4)), 5);
        assert_eq!(task_count(1, Some(4)), 1);
        assert_eq!(task_count(16, None), 16);
        assert_eq!(task_count(1000, None), 1000);
        // 2500 sets: 3 per task, 834 tasks.
        assert_eq!(task_count(2500, None), 834);
    }

    #[test]
    fn scontrol_lines_give_the_task_states() {
        let text = "JobId=12 ArrayJobId=10 ArrayTaskId=2 JobName=pgnn-batch JobState=FAILED Reason=NonZeroExitCode ExitCode=1:0 StdOut=/o/slurm/task-2.log\n\
                    JobId=10 ArrayJobId=10 ArrayTaskId=3-4 JobState=PENDING ExitCode=0:0 StdOut=/o/slurm/task-%a.log\n";
        let t = parse_scontrol(text);
        assert_eq!(
            t[0],
            TaskState {
                task: Some(2),
                state: "FAILED".into(),
                exit_code: "1:0".into(),
                log: "/o/slurm/task-2.log".into()
            }
        );
        assert_eq!(t[1].task, None);
        assert!(is_final("FAILED") && is_final("COMPLETED") && is_final("TIMEOUT"));
        assert!(!is_final("PENDING") && !is_final("RUNNING"));
    }
}
