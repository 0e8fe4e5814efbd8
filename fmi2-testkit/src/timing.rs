//! What the `do_step` benchmarks of the FMU crates share: best-of-n timing and one report
//! line comparing a model stepped through its C API with the same model in process,
//! measured in the same run.

use std::time::{Duration, Instant};

/// The best of `runs` times of `run`, each on a fresh `prepare()` (untimed).
pub fn best<S>(runs: usize, mut prepare: impl FnMut() -> S, mut run: impl FnMut(S)) -> Duration {
    (0..runs)
        .map(|_| {
            let s = prepare();
            let t = Instant::now();
            run(s);
            t.elapsed()
        })
        .min()
        .expect("at least one run")
}

/// One line: steps per second of both, their ratio and the C API's overhead per step.
pub fn report(fmu: &str, steps: usize, c_api: Duration, in_process: Duration) {
    let rate = |d: Duration| steps as f64 / d.as_secs_f64();
    let (c, p) = (rate(c_api), rate(in_process));
    println!(
        "{fmu:<15} C API {:>6.2} M steps/s | in process {:>6.2} M steps/s | ratio in process / C API {:.2} | C API overhead {:.0} ns/step",
        c / 1e6,
        p / 1e6,
        p / c,
        (1.0 / c - 1.0 / p) * 1e9
    );
}
