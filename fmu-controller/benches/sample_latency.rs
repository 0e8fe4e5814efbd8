//! The controller FMU's real-time path: the latency of one sample through the C API as a
//! hardware-in-the-loop host runs it, per sample, against the target p99.9 < 1 us:
//! `cargo bench -p fmu-controller --bench sample_latency [-- --samples N --runs R --model FILE]`.
//!
//! The built cdylib is loaded with the fmi2-testkit harness (as an importer loads it),
//! instantiated and initialized, and stepped one sample per communication step of
//! ts = 1e-4 s on the nominal trajectory (enough cycles for every sample), with the plant
//! of `pgnn_physics` in process feeding `y`. One sample is `fmi2SetReal(y)`,
//! `fmi2GetReal(u)`, `fmi2DoStep(t, ts)`: that order because `u` depends directly on `y`
//! (ModelStructure), so the host reads the force for the measurement it just set, then
//! commits the sample. Each sample is timed alone with the monotonic clock
//! (`Instant::now()` before the first call and after the last); the plant's step is
//! outside. The clock's own cost, a pair of back-to-back `Instant::now()` calls, is measured
//! in the same run over as many pairs and printed beside the figures, which include it
//! once (so they are an upper bound). The buffer of latencies is written before the run, so
//! no page fault of its own lands in a sample.
//!
//! Models: the friction compensator the FMU ships (`pgnn_models::default_baselines`), a
//! PGNN-II (2 hidden neurons, tanh) trained as the study trains it (2 restarts), and any
//! model file given with `--model` (e.g. one of `pgnn reproduce`'s `models/*.json`).
//! The process is an ordinary one (no pinning, no real-time priority): on a shared machine
//! the max is the scheduler's, and p99.9 is what the target is judged on.

#[path = "../tests/common/mod.rs"]
mod common;

use std::hint::black_box;
use std::path::PathBuf;
use std::time::Instant;

use common::{fmi, items, trained, vr};
use fmi2_testkit::{FMI2_TRUE, Fmi2Status, file_uri};
use pgnn_models::FeedforwardModel;
use pgnn_network::{Activation, Kind};
use pgnn_physics::params::{PlantParams, TS};
use pgnn_physics::plant::Plant;
use pgnn_physics::trajectory::NOMINAL_CYCLE_DURATION;

/// The target of the performance table (docs/benchmarks.md) for p99.9 of one sample [ns].
const TARGET_P999_NS: u64 = 1_000;

struct Options {
    samples: usize,
    runs: usize,
    models: Vec<PathBuf>,
}

fn options() -> Options {
    let mut o = Options {
        samples: 1_000_000,
        runs: 3,
        models: Vec::new(),
    };
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        let mut value = || args.next().unwrap_or_else(|| panic!("{a} needs a value"));
        match a.as_str() {
            "--samples" => o.samples = value().parse().expect("--samples N"),
            "--runs" => o.runs = value().parse().expect("--runs R"),
            "--model" => o.models.push(PathBuf::from(value())),
            // cargo bench passes --bench; anything else is a filter we do not use.
            _ => {}
        }
    }
    assert!(
        o.samples >= 1000 && o.runs >= 1,
        "--samples >= 1000, --runs >= 1"
    );
    o
}

/// p50, p99, p99.9 and max of `ns`, sorted in place.
fn percentiles(ns: &mut [u64]) -> [u64; 4] {
    ns.sort_unstable();
    let at = |per_mille: usize| ns[(ns.len() * per_mille / 1000).min(ns.len() - 1)];
    [at(500), at(990), at(999), ns[ns.len() - 1]]
}

/// The times this thread was switched out so far, voluntarily and not (Linux's
/// `/proc/thread-self/status`; zero elsewhere): what puts a sample in the tail.
fn context_switches() -> [u64; 2] {
    let status = std::fs::read_to_string("/proc/thread-self/status").unwrap_or_default();
    let field = |name: &str| {
        status
            .lines()
            .find_map(|l| l.strip_prefix(name))
            .and_then(|v| v.trim().parse().ok())
            .unwrap_or(0)
    };
    [
        field("voluntary_ctxt_switches:"),
        field("nonvoluntary_ctxt_switches:"),
    ]
}

/// One run's figures.
struct Run {
    /// p50, p99, p99.9, max [ns].
    percentiles: [u64; 4],
    /// Samples of more than [`TARGET_P999_NS`].
    over_target: usize,
    /// Context switches of the thread during the timed loop (voluntary, involuntary).
    switches: [u64; 2],
}

/// A buffer of `n` latencies, every page written.
fn buffer(n: usize) -> Vec<u64> {
    let mut v = Vec::with_capacity(n);
    v.resize(n, u64::MAX);
    v
}

/// The cost of reading the clock: `n` back-to-back pairs.
fn clock_pairs(n: usize) -> [u64; 4] {
    let mut ns = buffer(n);
    for slot in ns.iter_mut() {
        let t0 = Instant::now();
        let t1 = Instant::now();
        *slot = t1.duration_since(t0).as_nanos() as u64;
    }
    percentiles(&mut ns)
}

/// One run of `n` samples of the controller with `model` through the C API.
fn run(model: &FeedforwardModel, n: usize) -> Run {
    let kind = model.kind();
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join(format!("{kind}.json")), model.to_json()).unwrap();
    let inst = fmi().instantiate_in("latency", &file_uri(dir.path()));
    let cycles = (n as f64 * TS / NOMINAL_CYCLE_DURATION).ceil() as i32;
    assert_eq!(
        inst.set_integer(&items(&[("feedforward", kind.name())])),
        Fmi2Status::OK
    );
    assert_eq!(inst.set_integer(&[(vr("cycles"), cycles)]), Fmi2Status::OK);
    inst.initialize(0.0);
    let f = inst.fmi;
    let (vy, vu) = (vr("y"), vr("u"));
    let mut plant = Plant::nominal(PlantParams::default()).unwrap();
    let mut ns = buffer(n);
    let mut max_u: f64 = 0.0;
    let before = context_switches();
    for (k, slot) in ns.iter_mut().enumerate() {
        let y = plant.y();
        let mut u = f64::NAN;
        let t0 = Instant::now();
        // SAFETY: a live instance, one value each.
        let status = unsafe {
            [
                (f.set_real)(inst.c, &vy, 1, &y),
                (f.get_real)(inst.c, &vu, 1, &mut u),
                (f.do_step)(inst.c, k as f64 * TS, TS, FMI2_TRUE),
            ]
        };
        let t1 = Instant::now();
        *slot = t1.duration_since(t0).as_nanos() as u64;
        assert_eq!(status, [Fmi2Status::OK; 3], "sample {k}");
        plant.step(black_box(u));
        max_u = max_u.max(u.abs());
    }
    let after = context_switches();
    assert!(max_u > 1.0, "{kind}: the controller acts ({max_u} N)");
    let percentiles = percentiles(&mut ns);
    Run {
        percentiles,
        over_target: ns.len() - ns.partition_point(|&t| t <= TARGET_P999_NS),
        switches: [after[0] - before[0], after[1] - before[1]],
    }
}

fn us(ns: u64) -> String {
    format!("{:.3} us", ns as f64 / 1e3)
}

fn main() {
    if std::env::args().any(|a| a == "--list") {
        return;
    }
    let mut o = options();
    // `cargo bench` passes `--bench`; `cargo test --benches` does not: a short smoke run.
    if !std::env::args().any(|a| a == "--bench") {
        (o.samples, o.runs) = (10_000, 1);
    }
    let mut models: Vec<(String, FeedforwardModel)> = vec![
        (
            "friction (shipped)".into(),
            pgnn_models::default_baselines()
                .into_iter()
                .find(|m| m.kind() == pgnn_models::FeedforwardKind::Friction)
                .expect("a friction baseline"),
        ),
        (
            "pgnn2 n2 tanh".into(),
            trained(Kind::Pgnn2, Activation::Tanh),
        ),
    ];
    for path in &o.models {
        let model = FeedforwardModel::read(path).unwrap_or_else(|e| panic!("{e}"));
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        models.push((name, model));
    }
    println!(
        "PgnnController, one sample through the C API (fmi2SetReal y, fmi2GetReal u, fmi2DoStep), \
         {} samples of ts = {TS} s per run, one thread, {} runs; per-sample latency incl. one \
         clock pair; target p99.9 < {}",
        o.samples,
        o.runs,
        us(TARGET_P999_NS)
    );
    for (name, model) in &models {
        let mut p999 = Vec::new();
        for r in 1..=o.runs {
            let figures = run(model, o.samples);
            let [p50, p99, p999_, max] = figures.percentiles;
            let [c50, _, c999, cmax] = clock_pairs(o.samples);
            let verdict = if p999_ < TARGET_P999_NS {
                "met"
            } else {
                "missed"
            };
            println!(
                "{name:<20} run {r}: p50 {} | p99 {} | p99.9 {} | max {} | {} samples > 1 us, \
                 thread switched out {} + {} times (voluntary + preempted) | clock pair p50 {} \
                 p99.9 {} max {} | p99.9 < 1 us: {verdict}",
                us(p50),
                us(p99),
                us(p999_),
                us(max),
                figures.over_target,
                figures.switches[0],
                figures.switches[1],
                us(c50),
                us(c999),
                us(cmax),
            );
            p999.push(p999_);
        }
        let (lo, hi) = (p999.iter().min().unwrap(), p999.iter().max().unwrap());
        let verdict = if *hi < TARGET_P999_NS {
            "met in every run"
        } else if *lo < TARGET_P999_NS {
            "missed in some runs"
        } else {
            "missed"
        };
        println!(
            "{name:<20} p99.9 over {} runs: {} .. {} (target < 1 us: {verdict})",
            o.runs,
            us(*lo),
            us(*hi)
        );
        // The row of the performance table, for tests/bench_table.py.
        println!(
            "TABLE | controller FMU, one sample through the C API (set y, get u, doStep), {name} | \
             p99.9 {} - {} in {} runs of {} samples | p99.9 < 1 us (no allocation: \
             tests/no_allocation.rs) | {}",
            us(*lo),
            us(*hi),
            o.runs,
            o.samples,
            if *hi < TARGET_P999_NS {
                "met"
            } else {
                "missed"
            }
        );
    }
}
