//! Benchmark: the in-process closed loop in samples per second on one core, beside
//! the naive baseline (the same loop with `IntegrationMode::Uniform`: the same RK4
//! sub-steps in every sample and direct `sin`/`exp` evaluations), both measured in
//! this run. Prints the ratio; run with `cargo bench -p pgnn-physics --bench closed_loop`.

use std::hint::black_box;
use std::time::{Duration, Instant};

use pgnn_physics::closed_loop::{ClosedLoop, Reference};
use pgnn_physics::feedback::FeedbackController;
use pgnn_physics::feedforward::FrictionCompensator;
use pgnn_physics::params::{PlantParams, TS};
use pgnn_physics::plant::{IntegrationMode, IntegratorConfig, Plant, PlantState};
use pgnn_physics::trajectory::{BackAndForth, Preset};

fn make_loop(mode: IntegrationMode, reference: &Reference) -> ClosedLoop<FrictionCompensator> {
    let config = IntegratorConfig {
        mode,
        ..IntegratorConfig::default()
    };
    let plant = Plant::new(
        PlantParams::default(),
        config,
        TS,
        PlantState { y: 0.0, v: 0.0 },
    )
    .unwrap();
    let ff = FrictionCompensator {
        m: 19.96,
        fv: 39.4,
        fc: 8.9,
        ts: TS,
    };
    ClosedLoop::new(plant, FeedbackController::pid(TS), ff, reference.clone())
}

/// Best of `repeats` timings of one nominal cycle, in samples per second.
fn samples_per_second(
    mode: IntegrationMode,
    record: bool,
    reference: &Reference,
    repeats: u32,
) -> f64 {
    let n = reference.len();
    let mut best = Duration::MAX;
    for _ in 0..repeats {
        let mut lp = make_loop(mode, reference);
        let start = Instant::now();
        if record {
            black_box(lp.run(n));
        } else {
            for _ in 0..n {
                black_box(lp.step());
            }
        }
        best = best.min(start.elapsed());
    }
    n as f64 / best.as_secs_f64()
}

fn main() {
    let cycle = BackAndForth::preset(Preset::Nominal, TS);
    let reference = Reference::new(cycle.positions(1));
    println!(
        "closed loop, one nominal back-and-forth cycle ({} samples), one core, best of runs",
        reference.len()
    );
    let naive = samples_per_second(IntegrationMode::Uniform, false, &reference, 5);
    let fast = samples_per_second(IntegrationMode::Adaptive, false, &reference, 30);
    let recorded = samples_per_second(IntegrationMode::Adaptive, true, &reference, 30);
    println!(
        "  naive baseline (uniform 10 sub-steps)   {:>8.2} M samples/s   1.00x",
        naive / 1e6
    );
    println!(
        "  adaptive (default)                      {:>8.2} M samples/s   {:.2}x",
        fast / 1e6,
        fast / naive
    );
    println!(
        "  adaptive, recording a Trace             {:>8.2} M samples/s   {:.2}x",
        recorded / 1e6,
        recorded / naive
    );
}
