//! A long call as a job: the work runs on a thread of its own without the GIL while the
//! calling (main) thread waits for it with the GIL released, wakes every 50 ms to pass the
//! work's progress to the Python callback and to run Python's signal handlers, and on
//! Ctrl-C (KeyboardInterrupt) or a failing callback tells the work to stop and returns the
//! exception at once.
//!
//! The work stops at its next checkpoint: a co-simulation after the current communication
//! point (the interrupt flag its run loop polls), a training or a study at its next
//! progress report (the report unwinds the work, [`Reporter::checkpoint`]).

use std::panic::{AssertUnwindSafe, catch_unwind, resume_unwind};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc::{self, Receiver, RecvTimeoutError, Sender};
use std::time::Duration;

use pyo3::prelude::*;

use crate::errors::Failure;

/// How often the waiting thread wakes for progress and signals.
const POLL: Duration = Duration::from_millis(50);

/// How long an interrupted call waits for the work to wind down (free its FMUs and
/// temporary folders) before it returns anyway.
const WIND_DOWN: Duration = Duration::from_millis(500);

/// SIGINT's number, set in a run loop's interrupt flag.
const SIGINT: usize = 2;

/// One progress report: `done` of `total` units of `stage`.
#[derive(Debug, Clone)]
pub struct Event {
    pub stage: String,
    pub done: u64,
    pub total: u64,
}

/// The payload a cancelled job unwinds with.
#[derive(Debug)]
struct Cancelled;

/// What the work sees of the job: where progress goes, and whether to stop.
#[derive(Debug, Clone)]
pub struct Reporter {
    events: Sender<Event>,
    cancel: Arc<AtomicBool>,
    /// The interrupt flag of a co-simulation run loop (a signal number; 0: run on).
    pub interrupt: Arc<AtomicUsize>,
}

impl Reporter {
    /// Reports progress (and stops the work here if the call was interrupted).
    pub fn report(&self, stage: &str, done: u64, total: u64) {
        self.checkpoint();
        self.notify(stage, done, total);
    }

    /// Reports progress without stopping here (a run loop that stops on its flag).
    pub fn notify(&self, stage: &str, done: u64, total: u64) {
        let _ = self.events.send(Event {
            stage: stage.to_owned(),
            done,
            total,
        });
    }

    /// Unwinds the work if the call was interrupted (no panic message: the unwinding is
    /// caught by the job and is no error).
    pub fn checkpoint(&self) {
        if self.cancel.load(Ordering::Relaxed) {
            resume_unwind(Box::new(Cancelled));
        }
    }
}

type Outcome<T> = std::thread::Result<Result<T, Failure>>;

/// Waits up to `timeout` for the outcome, without the GIL.
fn wait<T: Send>(
    py: Python<'_>,
    done: Receiver<Outcome<T>>,
    timeout: Duration,
) -> (Receiver<Outcome<T>>, Result<Outcome<T>, RecvTimeoutError>) {
    py.detach(move || {
        let got = done.recv_timeout(timeout);
        (done, got)
    })
}

/// Runs `work` as a job (see the module), passing its progress to `progress` as
/// `progress(stage, done, total)`.
pub fn run<T, F>(py: Python<'_>, progress: Option<&Bound<'_, PyAny>>, work: F) -> PyResult<T>
where
    T: Send + 'static,
    F: FnOnce(&Reporter) -> Result<T, Failure> + Send + 'static,
{
    let (events, event_rx) = mpsc::channel();
    let (done_tx, mut done) = mpsc::channel::<Outcome<T>>();
    let reporter = Reporter {
        events,
        cancel: Arc::new(AtomicBool::new(false)),
        interrupt: Arc::new(AtomicUsize::new(0)),
    };
    let stop = reporter.clone();
    std::thread::Builder::new()
        .name("pgnn-fmu".into())
        .spawn(move || {
            let outcome = catch_unwind(AssertUnwindSafe(|| work(&reporter)));
            let _ = done_tx.send(outcome);
        })
        .map_err(|e| Failure::other(format!("cannot start a thread: {e}")).into_py(py))?;
    loop {
        let (rx, got) = wait(py, done, POLL);
        done = rx;
        let mut failed = None;
        for e in event_rx.try_iter() {
            if let (Some(cb), None) = (progress, &failed) {
                if let Err(err) = cb.call1((e.stage, e.done, e.total)) {
                    failed = Some(err);
                }
            }
        }
        match got {
            Ok(Ok(result)) => {
                return match failed {
                    Some(err) => Err(err),
                    None => result.map_err(|f| f.into_py(py)),
                };
            }
            Ok(Err(panic)) => {
                let message = panic
                    .downcast_ref::<String>()
                    .cloned()
                    .or_else(|| panic.downcast_ref::<&str>().map(|s| (*s).to_owned()))
                    .unwrap_or_else(|| "the work stopped".into());
                return Err(Failure::other(format!("internal error: {message}")).into_py(py));
            }
            Err(RecvTimeoutError::Disconnected) => {
                return Err(Failure::other("internal error: the work vanished").into_py(py));
            }
            Err(RecvTimeoutError::Timeout) => {}
        }
        let failed = match failed {
            Some(err) => Some(err),
            None => py.check_signals().err(),
        };
        if let Some(err) = failed {
            stop.cancel.store(true, Ordering::Relaxed);
            stop.interrupt.store(SIGINT, Ordering::Relaxed);
            let _ = wait(py, done, WIND_DOWN);
            return Err(err);
        }
    }
}
