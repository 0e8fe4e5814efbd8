//! One module per subcommand, and the argument groups, progress bars and exit codes they
//! share.

pub mod bars;
pub mod baseline;
pub mod batch;
pub mod data_file;
pub mod evaluate;
pub mod export;
pub mod identify;
pub mod options;
pub mod reproduce;
pub mod run_loop;
pub mod simulate;
pub mod study;
pub mod train;
pub mod train_compliance;
pub mod train_regularization;
pub mod train_selection;

/// What a subcommand returns: `Ok` exits 0; an [`Exit`] its own code; any other error 1.
pub type Outcome = Result<(), Box<dyn std::error::Error>>;

/// An ending with an exit code of its own (a signal's 128 + n, a crashed FMU's 4): `main`
/// prints `pgnn: <message>` and exits with `code`.
#[derive(Debug)]
pub struct Exit {
    pub code: u8,
    pub message: String,
}

impl Exit {
    /// The ending of a run stopped by `signal`: exit code 128 + its number (130 SIGINT,
    /// 143 SIGTERM).
    pub fn signal(signal: usize, message: String) -> Self {
        let code = u8::try_from(128 + signal).unwrap_or(u8::MAX);
        Exit { code, message }
    }
}

impl std::fmt::Display for Exit {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for Exit {}

/// The name of a signal that ends a process, with its number: `SIGSEGV (signal 11)`.
pub fn signal_name(signal: i32) -> String {
    match pgnn_cosim::signal_name(signal) {
        Some(name) => format!("{name} (signal {signal})"),
        None => format!("signal {signal}"),
    }
}
