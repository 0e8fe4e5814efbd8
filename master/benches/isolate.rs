//! The cost of `pgnn simulate --isolate` per communication step, beside the same run in
//! process in the same bench: `cargo bench -p pgnn-master --bench isolate`.
//!
//! The system is the tests' chain of two C lags (src.y -> dst.u, Gauss-Seidel), `N`
//! steps, two columns recorded every step; both sides run the same `pgnn simulate`
//! command, only `--isolate` differs. Each figure is the best of `RUNS` runs, the two
//! sides alternating; the time is the run's own (the summary's, from the first step to
//! the last row), and the wall time of the whole command is printed beside it (it adds
//! starting the process, unpacking and, isolated, starting one host process per FMU).

#[path = "../tests/common/mod.rs"]
mod common;

use std::process::Command;
use std::time::{Duration, Instant};

const N: u64 = 100_000;
const RUNS: usize = 5;

/// One run: (the run's own time from its summary, the command's wall time).
fn run(ssp: &std::path::Path, out: &std::path::Path, isolate: bool) -> (Duration, Duration) {
    let stop = format!("{}", N as f64 * 1e-3);
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_pgnn"));
    cmd.args([
        "simulate",
        common::s(ssp),
        "--step",
        "1e-3",
        "--stop-time",
        &stop,
    ])
    .args([
        "--record",
        "src.y",
        "--record",
        "dst.y",
        "--out",
        common::s(out),
    ]);
    if isolate {
        cmd.arg("--isolate");
    }
    let start = Instant::now();
    let o = cmd.output().unwrap();
    let wall = start.elapsed();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // "<system>: N steps to t = T in S s (R steps/s) ..."
    let stdout = String::from_utf8_lossy(&o.stdout);
    let seconds: f64 = stdout
        .split(" in ")
        .nth(1)
        .and_then(|rest| rest.split(' ').next())
        .and_then(|x| x.parse().ok())
        .unwrap_or_else(|| panic!("no run time in {stdout}"));
    assert!(stdout.contains(&format!("{N} steps")), "{stdout}");
    (Duration::from_secs_f64(seconds), wall)
}

fn main() {
    // `cargo bench` passes `--bench`; `cargo test --benches` passes nothing to run.
    if std::env::args().any(|a| a == "--list") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let ssp = common::chain_ssp(dir.path());
    let out = dir.path().join("out.csv");
    println!(
        "pgnn simulate of two C lags (Gauss-Seidel), {N} steps, in process vs --isolate, best of {RUNS}"
    );
    let mut best = [(Duration::MAX, Duration::MAX); 2];
    for _ in 0..RUNS {
        for (i, isolate) in [false, true].into_iter().enumerate() {
            let (own, wall) = run(&ssp, &out, isolate);
            best[i].0 = best[i].0.min(own);
            best[i].1 = best[i].1.min(wall);
        }
    }
    let per_step = |d: Duration| d.as_secs_f64() / N as f64 * 1e6;
    for (name, (own, wall)) in ["in process", "--isolate"].iter().zip(best) {
        println!(
            "{name:>12}: {:8.3} us/step run, {:8.3} s wall",
            per_step(own),
            wall.as_secs_f64()
        );
    }
    let (inproc, iso) = (best[0].0, best[1].0);
    println!(
        "ratio --isolate / in process: {:.1}x per step ({:.3} us added per step, 2 FMUs)",
        iso.as_secs_f64() / inproc.as_secs_f64(),
        per_step(iso) - per_step(inproc)
    );
}
