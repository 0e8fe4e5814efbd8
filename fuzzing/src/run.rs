//! The stable-Rust driver: every seed of a target's corpus, every seed with each of its
//! numbers at each edge value ([`edge_values`]), then a number of deterministic random
//! mutants, each input fed to the target; a panic or an input that takes longer than
//! [`HANG`] fails the run, naming the input and saving it for a regression test.

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use crate::Target;
use crate::mutate::{Rng, edge_values, mutant};

/// An input that takes longer than this is reported as a hang (a bound for a loaded
/// machine, against loops that never end; the slowest seed takes milliseconds).
pub const HANG: Duration = Duration::from_secs(20);

/// What a run did.
#[derive(Debug, Clone)]
pub struct Report {
    pub target: String,
    pub seeds: usize,
    /// Inputs fed: the seeds, their edge-value variants and the random mutants.
    pub executions: u64,
    /// Of which edge-value variants.
    pub edge_values: u64,
    pub elapsed: Duration,
    /// The longest single input.
    pub slowest: Duration,
}

impl std::fmt::Display for Report {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{}: {} executions ({} seeds, {} edge values) in {:.2} s, {:.0} per second, slowest \
             input {:.1} ms",
            self.target,
            self.executions,
            self.seeds,
            self.edge_values,
            self.elapsed.as_secs_f64(),
            self.executions as f64 / self.elapsed.as_secs_f64().max(1e-9),
            self.slowest.as_secs_f64() * 1e3
        )
    }
}

/// The corpus of `target`: the files of `fuzzing/fuzz/corpus/<target>/` in name order.
pub fn corpus(target: &str) -> Vec<(PathBuf, Vec<u8>)> {
    let dir = corpus_dir().join(target);
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("the corpus {}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_file())
        .collect();
    files.sort();
    files
        .into_iter()
        .map(|p| {
            let bytes = std::fs::read(&p).unwrap();
            (p, bytes)
        })
        .collect()
}

/// `fuzzing/fuzz/corpus`: the corpus of the cargo-fuzz crate inside this one, where
/// `cargo fuzz` looks for it.
pub fn corpus_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("fuzz")
        .join("corpus")
}

/// Runs `target` over its corpus and then `mutants` mutants (seeded by the target's name).
/// `Err` describes the first input that panicked or hung; it is saved under `failures`.
pub fn run(name: &str, target: Target, mutants: u64, failures: &Path) -> Result<Report, String> {
    let seeds: Vec<Vec<u8>> = corpus(name).into_iter().map(|(_, b)| b).collect();
    assert!(!seeds.is_empty(), "the corpus of {name} is empty");
    let current = Arc::new(Mutex::new((Instant::now(), Vec::new())));
    let finished = Arc::new(AtomicBool::new(false));
    let worker = {
        let (current, finished, seeds) = (current.clone(), finished.clone(), seeds.clone());
        let seed = name.bytes().fold(0xcbf2_9ce4_8422_2325_u64, |h, b| {
            (h ^ u64::from(b)).wrapping_mul(0x100_0000_01b3)
        });
        std::thread::spawn(move || {
            let mut rng = Rng::new(seed);
            let mut slowest = Duration::ZERO;
            let mut executions = 0;
            let swept = seeds.iter().flat_map(|s| edge_values(s));
            let random = (0..mutants).map(|_| mutant(&mut rng, &seeds));
            let inputs = seeds.iter().cloned().chain(swept).chain(random);
            let result = (|| {
                for input in inputs {
                    let started = Instant::now();
                    *current.lock().unwrap() = (started, input.clone());
                    catch_unwind(AssertUnwindSafe(|| target(&input))).map_err(|payload| {
                        let message = payload
                            .downcast_ref::<String>()
                            .cloned()
                            .or_else(|| payload.downcast_ref::<&str>().map(|s| (*s).to_owned()))
                            .unwrap_or_default();
                        (input, message)
                    })?;
                    slowest = slowest.max(started.elapsed());
                    executions += 1;
                }
                Ok::<_, (Vec<u8>, String)>(())
            })();
            finished.store(true, Ordering::SeqCst);
            result.map(|()| (executions, slowest))
        })
    };
    let started = Instant::now();
    while !finished.load(Ordering::SeqCst) {
        std::thread::sleep(Duration::from_millis(50));
        let (since, input) = current.lock().unwrap().clone();
        if !finished.load(Ordering::SeqCst) && since.elapsed() > HANG {
            // The worker is stuck; the process ends it when the test binary exits.
            return Err(failure(name, &input, "hang", failures));
        }
    }
    match worker.join().expect("the worker catches every panic") {
        Ok((executions, slowest)) => Ok(Report {
            target: name.to_owned(),
            seeds: seeds.len(),
            edge_values: seeds.iter().map(|s| edge_values(s).count() as u64).sum(),
            executions,
            elapsed: started.elapsed(),
            slowest,
        }),
        Err((input, message)) => Err(failure(
            name,
            &input,
            &format!("panic: {message}"),
            failures,
        )),
    }
}

/// Saves a failing input and describes it.
fn failure(name: &str, input: &[u8], what: &str, failures: &Path) -> String {
    std::fs::create_dir_all(failures).unwrap();
    let hash = input.iter().fold(0xcbf2_9ce4_8422_2325_u64, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x100_0000_01b3)
    });
    let path = failures.join(format!("{name}-{hash:016x}"));
    std::fs::write(&path, input).unwrap();
    let shown: String = String::from_utf8_lossy(&input[..input.len().min(400)])
        .escape_debug()
        .collect();
    format!(
        "{name}: {what}\n  input ({} bytes) saved to {}\n  starts: \"{shown}\"",
        input.len(),
        path.display()
    )
}
