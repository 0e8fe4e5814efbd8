//! Receiving what FMUs log. The C shim (`csrc/logger_shim.c`) formats the variadic message
//! and calls [`forward`] with the finished string; the messages land in a per-instance
//! [`LogSink`], so an error can cite what the FMU said just before it.

use std::collections::VecDeque;
use std::ffi::{c_char, c_int, c_void};
use std::sync::Mutex;
use std::sync::atomic::{AtomicU64, Ordering};

use super::ffi::{CallbackFunctions, CallbackLogger, ComponentEnvironment, string_from};
use super::status::Status;

unsafe extern "C" {
    /// The shim's `fmi2CallbackLogger` (C-variadic).
    fn pgnn_cosim_logger(
        env: ComponentEnvironment,
        instance: *const c_char,
        status: c_int,
        category: *const c_char,
        message: *const c_char,
        ...
    );
    fn pgnn_cosim_calloc(count: usize, size: usize) -> *mut c_void;
    fn pgnn_cosim_free(ptr: *mut c_void);
}

/// One message an FMU sent to the logger.
#[derive(Debug, Clone, PartialEq)]
pub struct LogMessage {
    pub instance: String,
    pub status: Status,
    pub category: String,
    pub message: String,
}

/// How many messages a sink keeps: enough to explain a failure, bounded so that an FMU
/// logging every step cannot grow the master's memory.
const CAPACITY: usize = 256;

/// The messages of one instance, newest last, at most [`CAPACITY`].
#[derive(Debug, Default)]
pub struct LogSink {
    messages: Mutex<VecDeque<LogMessage>>,
    /// Messages ever received; a call notes it before and collects what came after.
    received: AtomicU64,
    /// Also print each message below fmi2Discard to stderr as it arrives.
    echo: bool,
}

impl LogSink {
    pub fn new(echo: bool) -> Self {
        LogSink {
            echo,
            ..Default::default()
        }
    }

    pub fn push(&self, message: LogMessage) {
        // Errors are not echoed: they come back in the failing call's error, with context.
        if self.echo && message.status < Status::Discard {
            eprintln!(
                "[{}] {} {}: {}",
                message.instance, message.status, message.category, message.message
            );
        }
        let mut messages = self.messages.lock().unwrap_or_else(|e| e.into_inner());
        if messages.len() == CAPACITY {
            messages.pop_front();
        }
        messages.push_back(message);
        self.received.fetch_add(1, Ordering::Relaxed);
    }

    /// A mark for [`LogSink::since`]: the number of messages received so far.
    pub fn mark(&self) -> u64 {
        self.received.load(Ordering::Relaxed)
    }

    /// The messages received after `mark` that are still kept.
    pub fn since(&self, mark: u64) -> Vec<LogMessage> {
        let messages = self.messages.lock().unwrap_or_else(|e| e.into_inner());
        let new = self.received.load(Ordering::Relaxed).saturating_sub(mark);
        let new = usize::try_from(new)
            .unwrap_or(usize::MAX)
            .min(messages.len());
        messages
            .iter()
            .skip(messages.len() - new)
            .cloned()
            .collect()
    }

    /// Every message still kept.
    pub fn messages(&self) -> Vec<LogMessage> {
        self.since(0)
    }
}

/// What the shim receives as the component environment (layout of `pgnn_log_env`).
#[repr(C)]
#[derive(Debug)]
struct LogEnv {
    forward: extern "C" fn(*const c_void, *const c_char, c_int, *const c_char, *const c_char),
    ctx: *const c_void,
}

/// The shim calls this with the formatted message; `ctx` is the instance's [`LogSink`].
extern "C" fn forward(
    ctx: *const c_void,
    instance: *const c_char,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
) {
    // Unwinding into the FMU's C frames would abort the process: contain any panic.
    let _ = std::panic::catch_unwind(|| {
        if ctx.is_null() {
            return;
        }
        // SAFETY: ctx is the `Arc<LogSink>` pointer stored in `Callbacks`, which outlives
        // the instance (it is dropped only after fmi2FreeInstance). The strings are NULL or
        // NUL-terminated for the duration of the call, as FMI requires.
        let (sink, instance, category, message) = unsafe {
            (
                &*ctx.cast::<LogSink>(),
                string_from(instance).unwrap_or_default(),
                string_from(category).unwrap_or_default(),
                string_from(message).unwrap_or_default(),
            )
        };
        sink.push(LogMessage {
            instance,
            status: Status::from_raw(status),
            category,
            message,
        });
    });
}

/// The callback struct passed to fmi2Instantiate together with the environment it points
/// to. Boxed so both keep their addresses while the FMU holds pointers to them.
#[derive(Debug)]
pub struct Callbacks {
    env: LogEnv,
    pub functions: CallbackFunctions,
}

impl Callbacks {
    /// Callbacks that log into `sink`. The caller keeps `sink` alive at least as long as
    /// the returned box (the instance holds both, sink dropped last).
    pub fn new(sink: &std::sync::Arc<LogSink>) -> Box<Callbacks> {
        let logger: CallbackLogger = pgnn_cosim_logger;
        let mut callbacks = Box::new(Callbacks {
            env: LogEnv {
                forward,
                ctx: std::sync::Arc::as_ptr(sink).cast(),
            },
            functions: CallbackFunctions {
                logger: Some(logger),
                allocate_memory: Some(pgnn_cosim_calloc),
                free_memory: Some(pgnn_cosim_free),
                step_finished: None,
                component_environment: std::ptr::null_mut(),
            },
        });
        let env: *mut LogEnv = &mut callbacks.env;
        callbacks.functions.component_environment = env.cast();
        callbacks
    }
}
