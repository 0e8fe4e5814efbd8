//! The cost of `pgnn simulate --isolate` per communication step, beside the same run in
//! process in the same bench: `cargo bench -p pgnn-master --bench isolate`.
//!
//! Systems: the tests' chain of two C lags (src.y -> dst.u, Gauss-Seidel, 100 000 steps of
//! 1e-3 s, two columns recorded), and `target/fmu/ClmLoop.ssp` (the plant and controller
//! FMUs, one nominal motion of 39 340 steps, every output recorded) when `cargo xtask fmu`
//! has built it. Both sides run the same `pgnn simulate` command, only `--isolate`
//! differs. Each figure is the best of `RUNS` runs, the two sides alternating; the time is
//! the run's own (the summary's, from the first step to the last row); the wall time of
//! the whole command is printed beside it (it adds starting the process, unpacking and,
//! isolated, starting one host process per FMU).

#[path = "../tests/common/mod.rs"]
mod common;

use std::path::Path;
use std::process::Command;
use std::time::{Duration, Instant};

const RUNS: usize = 5;

/// One run: (steps, the run's own time from its summary, the command's wall time).
fn run(system: &Path, args: &[&str], out: &Path, isolate: bool) -> (u64, Duration, Duration) {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_pgnn"));
    cmd.args(["simulate", common::s(system)])
        .args(args)
        .args(["--out", common::s(out)]);
    if isolate {
        cmd.arg("--isolate");
    }
    let start = Instant::now();
    let o = cmd.output().unwrap();
    let wall = start.elapsed();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // "<system>: N steps to t = T in S s (R steps/s) ..."
    let stdout = String::from_utf8_lossy(&o.stdout);
    let summary = stdout.split(": ").nth(1).unwrap_or_default();
    let steps: u64 = summary
        .split(' ')
        .next()
        .and_then(|x| x.parse().ok())
        .unwrap_or_else(|| panic!("no step count in {stdout}"));
    let seconds: f64 = stdout
        .split(" in ")
        .nth(1)
        .and_then(|rest| rest.split(' ').next())
        .and_then(|x| x.parse().ok())
        .unwrap_or_else(|| panic!("no run time in {stdout}"));
    (steps, Duration::from_secs_f64(seconds), wall)
}

fn compare(name: &str, system: &Path, args: &[&str], out: &Path) {
    let mut best = [(Duration::MAX, Duration::MAX); 2];
    let mut steps = 0;
    for _ in 0..RUNS {
        for (i, isolate) in [false, true].into_iter().enumerate() {
            let (n, own, wall) = run(system, args, out, isolate);
            steps = n;
            best[i].0 = best[i].0.min(own);
            best[i].1 = best[i].1.min(wall);
        }
    }
    let per_step = |d: Duration| d.as_secs_f64() / steps as f64 * 1e6;
    println!("{name}, {steps} steps:");
    for (side, (own, wall)) in ["in process", "--isolate"].iter().zip(best) {
        println!(
            "  {side:>12}: {:8.3} us/step run, {:7.3} s wall",
            per_step(own),
            wall.as_secs_f64()
        );
    }
    let (inproc, iso) = (best[0].0, best[1].0);
    println!(
        "  ratio --isolate / in process: {:.1}x per step ({:.3} us added per step)",
        iso.as_secs_f64() / inproc.as_secs_f64(),
        per_step(iso) - per_step(inproc)
    );
}

fn main() {
    // `cargo bench` passes `--bench`; `cargo test --benches` passes nothing to run.
    if std::env::args().any(|a| a == "--list") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out.csv");
    println!("pgnn simulate in process vs --isolate, best of {RUNS}, Gauss-Seidel");
    let chain = common::chain_ssp(dir.path());
    let chain_args = [
        "--step",
        "1e-3",
        "--stop-time",
        "100",
        "--record",
        "src.y",
        "--record",
        "dst.y",
    ];
    compare("two C lags", &chain, &chain_args, &out);
    let clm = Path::new(env!("CARGO_MANIFEST_DIR")).join("../target/fmu/ClmLoop.ssp");
    if clm.exists() {
        compare(
            "ClmLoop.ssp (plant and controller FMUs)",
            &clm,
            &["--stop-time", "3.934"],
            &out,
        );
    } else {
        println!("ClmLoop.ssp: not built (cargo xtask fmu), skipped");
    }
}
