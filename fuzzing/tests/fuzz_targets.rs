//! Every fuzz target over its kept corpus, each seed with every number at every edge value,
//! and `PGNN_FUZZ_RUNS` deterministic random mutants (20000 by default): none may panic or hang. Failing inputs are saved under the target
//! directory's `tmp/fuzz-failures/`. Each test prints its executions and rate (shown with
//! `--nocapture`).

use std::path::Path;

use pgnn_fuzzing::run::run;
use pgnn_fuzzing::target;

/// Mutants per target unless `PGNN_FUZZ_RUNS` says otherwise.
const DEFAULT_RUNS: u64 = 20_000;

fn fuzz(name: &str) {
    let runs = std::env::var("PGNN_FUZZ_RUNS")
        .ok()
        .map(|v| v.parse().expect("PGNN_FUZZ_RUNS is a number"))
        .unwrap_or(DEFAULT_RUNS);
    let failures = Path::new(env!("CARGO_TARGET_TMPDIR")).join("fuzz-failures");
    match run(name, target(name).unwrap(), runs, &failures) {
        Ok(report) => {
            assert_eq!(
                report.executions,
                report.seeds as u64 + report.edge_values + runs
            );
            println!("{report}");
        }
        Err(failure) => panic!("{failure}"),
    }
}

#[test]
fn model_description() {
    fuzz("model_description");
}

#[test]
fn ssd() {
    fuzz("ssd");
}

#[test]
fn model_file() {
    fuzz("model_file");
}

#[test]
fn plant_state() {
    fuzz("plant_state");
}

#[test]
fn controller_state() {
    fuzz("controller_state");
}

#[test]
fn input_csv() {
    fuzz("input_csv");
}

#[test]
fn training_csv() {
    fuzz("training_csv");
}

#[test]
fn batch_sets() {
    fuzz("batch_sets");
}

#[test]
fn data_file() {
    fuzz("data_file");
}
