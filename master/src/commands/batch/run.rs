//! The parent side of a batch: every set runs as a child process (`pgnn batch one-set
//! NAME`, the batch described on its stdin), so a set whose FMU segfaults, aborts, exits or
//! hangs fails alone: its exit status, signal or `--timeout` becomes its status and
//! reason, the rows it wrote are kept as `<name>.csv.partial`, and the other sets run on.

use std::collections::VecDeque;
use std::io::{Read, Write};
use std::os::unix::process::{CommandExt, ExitStatusExt};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, ExitStatus, Stdio};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use rayon::prelude::*;

use super::child::{Report, report_path, summaries_dir};
use super::summary::{SetResult, Status};
use crate::commands::signal_name;
use pgnn_cosim::sets::Set;

/// How a batch runs its sets.
#[derive(Debug)]
pub struct Runner<'a> {
    pub out_dir: &'a Path,
    /// The batch as JSON ([`super::BatchArgs`]), written to each child's stdin.
    pub description: String,
    pub timeout: Option<Duration>,
    pub jobs: usize,
    pub interrupt: Arc<AtomicUsize>,
}

/// How long a child has, after SIGTERM, to finish its row and exit before SIGKILL.
const GRACE: Duration = Duration::from_secs(2);

/// Lines of a child's stderr kept for its reason (all of it is echoed as it comes).
const KEPT_LINES: usize = 20;

/// Longest line kept or echoed whole (an FMU may write anything to stderr).
const MAX_LINE: usize = 4096;

impl Runner<'_> {
    /// Runs `sets` on `jobs` threads, one child each, and writes each set's
    /// `summaries/<name>.json`.
    pub fn run(&self, sets: &[&Set]) -> Result<Vec<SetResult>, Box<dyn std::error::Error>> {
        let dir = summaries_dir(self.out_dir);
        std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(self.jobs.max(1))
            .build()?;
        // Each result is written as soon as its set ends, so a batch killed midway (a
        // Slurm time limit) keeps the results of the sets it finished.
        let results: Result<Vec<SetResult>, String> = pool.install(|| {
            sets.par_iter()
                .map(|set| {
                    let result = self.run_set(set);
                    result.write(&dir).map_err(|e| e.to_string())?;
                    Ok(result)
                })
                .collect()
        });
        Ok(results?)
    }

    fn run_set(&self, set: &Set) -> SetResult {
        let start = Instant::now();
        let mut result = SetResult {
            row: set.row,
            name: set.name.clone(),
            parameters: set.values.clone(),
            status: Status::Ok,
            reason: String::new(),
            reductions: Vec::new(),
            wall_time_s: 0.0,
            summary: String::new(),
        };
        // After a signal, the sets not started yet are not started.
        if self.interrupt.load(Ordering::Relaxed) != 0 {
            result.status = Status::Interrupted;
            result.reason = "not run: the batch was interrupted".into();
            return result;
        }
        match self.run_child(set) {
            Ok((ending, log)) => self.judge(&mut result, ending, &log),
            Err(e) => {
                result.status = Status::Failed;
                result.reason = format!("could not run: {e}");
            }
        }
        result.wall_time_s = start.elapsed().as_secs_f64();
        if result.status != Status::Ok {
            self.keep_partial(&set.name);
        }
        result
    }

    /// Starts the child of `set` in its own temporary folder (whatever a crash leaves
    /// there goes with it) and waits for it, killing it after the timeout or forwarding
    /// an interrupt.
    fn run_child(&self, set: &Set) -> Result<(Ending, Vec<String>), Box<dyn std::error::Error>> {
        let tmp = tempfile::Builder::new().prefix("pgnn-set-").tempdir()?;
        let report = report_path(self.out_dir, &set.name);
        let _ = std::fs::remove_file(&report);
        let mut command = Command::new(std::env::current_exe()?);
        // Its own process group: a terminal's Ctrl-C reaches the batch only, which passes
        // it on once (a second SIGINT would end the child at once, without its last
        // rows); and SIGTERM when the batch dies, so no child outlives it.
        command.process_group(0);
        // SAFETY: prctl is async-signal-safe and touches no memory of the parent.
        unsafe {
            command.pre_exec(|| {
                if libc::prctl(libc::PR_SET_PDEATHSIG, libc::SIGTERM) != 0 {
                    return Err(std::io::Error::last_os_error());
                }
                Ok(())
            });
        }
        let mut child = command
            .args(["batch", "one-set"])
            .arg(&set.name)
            .env("TMPDIR", tmp.path())
            .stdin(Stdio::piped())
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()?;
        if let Some(mut stdin) = child.stdin.take() {
            // The child reads it whole before anything else; one that died first gets its
            // ending judged below, whatever this write says.
            let _ = stdin.write_all(self.description.as_bytes());
        }
        let log = Arc::new(Mutex::new(VecDeque::new()));
        let echo = child.stderr.take().map(|stderr| {
            let log = Arc::clone(&log);
            let name = set.name.clone();
            std::thread::spawn(move || echo_lines(stderr, &name, &log))
        });
        let ending = self.wait(&mut child)?;
        if let Some(echo) = echo {
            let _ = echo.join();
        }
        let lines = log
            .lock()
            .map(|l| l.iter().cloned().collect())
            .unwrap_or_default();
        Ok((ending, lines))
    }

    fn wait(&self, child: &mut Child) -> std::io::Result<Ending> {
        let start = Instant::now();
        let mut signalled: Option<Instant> = None;
        let mut timed_out = false;
        loop {
            if let Some(status) = child.try_wait()? {
                return Ok(if timed_out {
                    Ending::Timeout
                } else {
                    Ending::Exited(status)
                });
            }
            let interrupt = self.interrupt.load(Ordering::Relaxed);
            let overdue = self.timeout.is_some_and(|t| start.elapsed() >= t);
            match signalled {
                None if interrupt != 0 || overdue => {
                    timed_out = interrupt == 0;
                    let signal = if interrupt != 0 {
                        i32::try_from(interrupt).unwrap_or(libc::SIGTERM)
                    } else {
                        libc::SIGTERM
                    };
                    send(child, signal);
                    signalled = Some(Instant::now());
                }
                // A child stuck inside an FMU never sees SIGTERM's flag.
                Some(at) if at.elapsed() >= GRACE => {
                    let _ = child.kill();
                }
                _ => {}
            }
            // Short runs are common in sweeps: poll fast at first, then at 10 ms.
            let pause = if start.elapsed() < Duration::from_millis(100) {
                1
            } else {
                10
            };
            std::thread::sleep(Duration::from_millis(pause));
        }
    }

    /// The status and reason of a set from how its child ended.
    fn judge(&self, result: &mut SetResult, ending: Ending, log: &[String]) {
        let last_error = log
            .iter()
            .rev()
            .find_map(|l| l.strip_prefix("pgnn: error: "))
            .or_else(|| log.last().map(String::as_str))
            .map(|l| self.without_out_dir(l));
        match ending {
            Ending::Timeout => {
                result.status = Status::Timeout;
                result.reason = format!(
                    "no result after the timeout of {} s: killed",
                    self.timeout.map_or(0.0, |t| t.as_secs_f64())
                );
            }
            Ending::Exited(status) => match (status.code(), status.signal()) {
                (Some(0), _) => match read_report(&report_path(self.out_dir, &result.name)) {
                    Ok(report) => {
                        result.reductions = report.reductions;
                        result.summary = report.summary;
                    }
                    Err(e) => {
                        result.status = Status::Failed;
                        result.reason = format!("no report: {e}");
                    }
                },
                (Some(code @ (130 | 143)), _) => {
                    result.status = Status::Interrupted;
                    result.reason = format!("interrupted (exit status {code})");
                }
                (Some(code), _) => {
                    result.status = Status::Failed;
                    result.reason = last_error.unwrap_or_else(|| format!("exit status {code}"));
                }
                (None, Some(signal)) => {
                    result.status = Status::Crashed;
                    result.reason = format!("killed by {}", signal_name(signal));
                    if status.core_dumped() {
                        result.reason.push_str(" (core dumped)");
                    }
                }
                (None, None) => {
                    result.status = Status::Failed;
                    result.reason = format!("ended with {status}");
                }
            },
        }
    }

    /// Messages name files in the output folder relative to it, so that the same sets
    /// give the same `summary.csv` in any folder (a local run, a cluster's).
    fn without_out_dir(&self, line: &str) -> String {
        let mut dir = self.out_dir.display().to_string();
        if !dir.ends_with('/') {
            dir.push('/');
        }
        line.replace(&dir, "")
    }

    /// A child killed mid-run leaves its rows in the result file's temporary
    /// `.<name>.csv.XXXXXX.tmp`: it becomes `<name>.csv.partial`, as a failed run's does.
    fn keep_partial(&self, name: &str) {
        let Ok(entries) = std::fs::read_dir(self.out_dir) else {
            return;
        };
        let prefix = format!(".{name}.csv.");
        for entry in entries.flatten() {
            let file = entry.file_name();
            let Some(file) = file.to_str() else { continue };
            let random = file
                .strip_prefix(&prefix)
                .and_then(|rest| rest.strip_suffix(".tmp"));
            if random.is_some_and(|r| !r.is_empty() && r.chars().all(|c| c.is_ascii_alphanumeric()))
            {
                let partial: PathBuf = self.out_dir.join(format!("{name}.csv.partial"));
                let _ = std::fs::rename(entry.path(), partial);
            }
        }
    }
}

/// How a child ended.
#[derive(Debug, Clone, Copy)]
enum Ending {
    Exited(ExitStatus),
    Timeout,
}

fn send(child: &Child, signal: i32) {
    if let Ok(pid) = i32::try_from(child.id()) {
        // SAFETY: kill(2) on our own child's pid; the child is not reaped yet (try_wait
        // returned None), so the pid is still its.
        unsafe {
            libc::kill(pid, signal);
        }
    }
}

fn read_report(path: &Path) -> Result<Report, Box<dyn std::error::Error>> {
    let text = std::fs::read(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let report = serde_json::from_slice(&text)?;
    let _ = std::fs::remove_file(path);
    Ok(report)
}

/// Echoes a child's stderr line by line as `<name>: <line>` and keeps the last lines;
/// lines are cut at [`MAX_LINE`] bytes, so no output of an FMU grows memory.
fn echo_lines(mut from: impl Read, name: &str, log: &Mutex<VecDeque<String>>) {
    let mut buf = [0u8; 8192];
    let mut line: Vec<u8> = Vec::new();
    let emit = |line: &mut Vec<u8>| {
        let text = String::from_utf8_lossy(line).into_owned();
        eprintln!("{name}: {text}");
        if let Ok(mut log) = log.lock() {
            if log.len() == KEPT_LINES {
                log.pop_front();
            }
            log.push_back(text);
        }
        line.clear();
    };
    loop {
        let n = match from.read(&mut buf) {
            Ok(0) | Err(_) => break,
            Ok(n) => n,
        };
        for &b in &buf[..n] {
            if b == b'\n' {
                emit(&mut line);
            } else if line.len() < MAX_LINE {
                line.push(b);
            }
        }
    }
    if !line.is_empty() {
        emit(&mut line);
    }
}
