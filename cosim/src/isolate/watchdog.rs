//! [`Watchdog`]: a bound on how long one call to an isolated FMU may take. An FMU that
//! never returns from a call (an endless loop, a wait for a signal that never comes)
//! leaves the master blocked on the host's pipe for ever; the watchdog's thread kills the
//! host when a call has been waiting longer than the bound, the read then ends, and the
//! proxy reports a crash as for any host that died (naming the call and the time, and
//! keeping the rows recorded so far).

use std::sync::mpsc::{self, RecvTimeoutError, Sender};
use std::sync::{Arc, Mutex, PoisonError};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

/// The longest a check waits: a hang is noticed within this after the bound.
const TICK: Duration = Duration::from_millis(50);

/// What the proxy and the watchdog's thread share.
#[derive(Debug, Default)]
struct State {
    /// When the call under way started (`None`: no call).
    busy_since: Option<Instant>,
    /// Whether the host was killed for taking too long.
    fired: bool,
}

/// Kills the process `pid` when a call between [`Watchdog::begin`] and [`Watchdog::end`]
/// takes longer than `limit`.
#[derive(Debug)]
pub struct Watchdog {
    limit: Duration,
    state: Arc<Mutex<State>>,
    /// Dropped to stop the thread.
    stop: Option<Sender<()>>,
    thread: Option<JoinHandle<()>>,
}

impl Watchdog {
    /// Watches the host process `pid` (not reaped while the watchdog lives: the proxy
    /// drops it first).
    pub fn new(pid: u32, limit: Duration) -> std::io::Result<Watchdog> {
        let state = Arc::new(Mutex::new(State::default()));
        let (stop, stopped) = mpsc::channel::<()>();
        let shared = Arc::clone(&state);
        let tick = TICK.min(limit / 4).max(Duration::from_millis(1));
        let thread = std::thread::Builder::new()
            .name(format!("watchdog-{pid}"))
            .spawn(move || {
                while let Err(RecvTimeoutError::Timeout) = stopped.recv_timeout(tick) {
                    let mut s = shared.lock().unwrap_or_else(PoisonError::into_inner);
                    if let Some(since) = s.busy_since
                        && !s.fired
                        && since.elapsed() > limit
                    {
                        // Under the lock, so `end` cannot have been called: the host is
                        // mid-call, alive or a zombie not yet reaped, and `pid` is its.
                        kill(pid);
                        s.fired = true;
                    }
                }
            })?;
        Ok(Watchdog {
            limit,
            state,
            stop: Some(stop),
            thread: Some(thread),
        })
    }

    /// The bound.
    pub fn limit(&self) -> Duration {
        self.limit
    }

    /// A call starts.
    pub fn begin(&self) {
        self.lock().busy_since = Some(Instant::now());
    }

    /// The call ended (answered or not).
    pub fn end(&self) {
        self.lock().busy_since = None;
    }

    /// Whether the watchdog killed the host.
    pub fn fired(&self) -> bool {
        self.lock().fired
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, State> {
        self.state.lock().unwrap_or_else(PoisonError::into_inner)
    }
}

impl Drop for Watchdog {
    fn drop(&mut self) {
        self.stop = None;
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

/// SIGKILL to `pid`.
fn kill(pid: u32) {
    let Ok(pid) = libc::pid_t::try_from(pid) else {
        return;
    };
    // SAFETY: kill(2) with a pid of our own child that has not been reaped (see the
    // caller); no memory is passed.
    unsafe {
        libc::kill(pid, libc::SIGKILL);
    }
}
