//! How the study reports progress: the library calls a [`Progress`], the caller shows it
//! (the CLI as progress bars) or ignores it ([`Silent`]).

/// A part of the study that reports progress.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stage<'a> {
    /// Training all network configurations; one unit per configuration.
    Training,
    /// Training one configuration (named `pgnn2-n2-tanh` etc.); one unit per restart.
    Configuration(&'a str),
    /// The closed-loop runs of every model on every reference; one unit per run.
    Evaluation,
}

/// Receives the study's progress. Units of [`Stage::Configuration`] and
/// [`Stage::Evaluation`] are reported from worker threads, hence `Sync`. Every method
/// does nothing by default.
pub trait Progress: Sync {
    /// `stage` begins with `total` units of work.
    fn start(&self, _stage: Stage<'_>, _total: u64) {}

    /// One unit of `stage` is done.
    fn advance(&self, _stage: Stage<'_>) {}

    /// `stage` is over.
    fn finish(&self, _stage: Stage<'_>) {}
}

/// Progress that is not shown.
#[derive(Debug, Clone, Copy, Default)]
pub struct Silent;

impl Progress for Silent {}
