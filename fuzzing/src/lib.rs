//! Fuzzing of everything that parses input from others: one target per
//! parser ([`targets`]), each a plain `fn(&[u8])` that panics only on a bug (a panic of the
//! parser, or one the FMI layer caught and logged), called as in production (the same
//! functions, the same caps).
//!
//! Two drivers run the same targets over the corpus kept in `fuzzing/fuzz/corpus/<target>/`:
//! - [`run`]: a deterministic mutation runner on stable Rust, run by this crate's tests
//!   (`cargo test --release -p pgnn-fuzzing`: every seed, then `PGNN_FUZZ_RUNS` mutants per
//!   target, 20000 by default), so CI fuzzes with the toolchain it has;
//! - the cargo-fuzz crate in `fuzzing/fuzz/` (libFuzzer, coverage-guided, nightly), for longer runs:
//!   `cargo +nightly fuzz run <target>` from the repository root.

pub mod mutate;
pub mod run;
pub mod seeds;
pub mod targets;

/// A fuzz target: feeds one input to a parser; panics on a bug only.
pub type Target = fn(&[u8]);

/// Every target by name (the name of its corpus folder and of its cargo-fuzz binary).
pub const TARGETS: &[(&str, Target)] = &[
    ("model_description", targets::model_description),
    ("ssd", targets::ssd),
    ("model_file", targets::model_file),
    ("plant_state", targets::plant_state),
    ("controller_state", targets::controller_state),
    ("input_csv", targets::input_csv),
    ("training_csv", targets::training_csv),
    ("batch_sets", targets::batch_sets),
    ("data_file", targets::data_file),
];

/// The target called `name`.
pub fn target(name: &str) -> Option<Target> {
    TARGETS.iter().find(|(n, _)| *n == name).map(|(_, t)| *t)
}
