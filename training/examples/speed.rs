//! Time of one pass of the training kernels (normal equations, sum of squares) on the
//! full training split, serial on this thread, for three network shapes, with PGNN-II's
//! constant block prepared as `train` does. Prints wall time and, on Linux, the thread's
//! CPU time (`/proc/thread-self/schedstat`), which stays meaningful on a machine shared
//! with other jobs: a pass that is preempted costs wall time, not CPU time.
//!
//! `cargo run --release -p pgnn-training --example speed` (`PGNN_ISA=avx2` and so on to
//! force an instruction set)

use pgnn_network::{Activation, Kind, Network};
use pgnn_physics::identification::{ExperimentConfig, Split, run_experiment};
use pgnn_physics::params::{PlantParams, TS};
use pgnn_training::dataset::Dataset;
use pgnn_training::kernel::{self, ConstantBlock, Exec};

/// Nanoseconds this thread has run on a CPU, if the kernel says.
fn cpu_ns() -> Option<u64> {
    let s = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    s.split_whitespace().next()?.parse().ok()
}

/// Mean wall and CPU milliseconds of `f` over `reps` calls.
fn time(reps: usize, mut f: impl FnMut()) -> (f64, Option<f64>) {
    let (t0, c0) = (std::time::Instant::now(), cpu_ns());
    for _ in 0..reps {
        f();
    }
    let wall = t0.elapsed().as_secs_f64() * 1e3 / reps as f64;
    let cpu = c0
        .zip(cpu_ns())
        .map(|(a, b)| (b - a) as f64 * 1e-6 / reps as f64);
    (wall, cpu)
}

fn main() {
    println!("instruction set: {}", pgnn_training::kernel::describe());
    let data = run_experiment(&PlantParams::default(), &ExperimentConfig::paper(0)).unwrap();
    let split = Split::paper(data.usable());
    for (kind, act, n) in [
        (Kind::Pgnn2, Activation::Tanh, 2),
        (Kind::Pgnn2, Activation::Relu, 4),
        (Kind::Nnarx, Activation::Tanh, 2),
    ] {
        let ds = Dataset::from_io(&data, kind.feature_map(), split.train.clone());
        let (i, o) = ds.ranges();
        let norm = ds.normalized(&i, &o);
        let l = kind.layout(n);
        let net = Network {
            kind,
            activation: act,
            hidden: n,
            input_norm: i,
            output_norm: o,
            ts: TS,
            params: (0..l.len()).map(|k| (k as f64 * 0.37).sin()).collect(),
        };
        let constant = ConstantBlock::new(&norm.columns, Exec::Serial);
        let (x, y, p) = (&norm.columns, &norm.target, &net.params);
        let reps = 100;
        let ne = time(reps, || {
            std::hint::black_box(kernel::normal_equations_with(
                &net,
                p,
                x,
                y,
                Exec::Serial,
                Some(&constant),
            ));
        });
        let ss = time(reps, || {
            std::hint::black_box(kernel::sum_of_squares_with(&net, p, x, y, Exec::Serial));
        });
        let cpu = |c: Option<f64>| c.map_or("n/a".into(), |c| format!("{c:.3} ms"));
        println!(
            "{kind:?} {act:?} n={n} P={} N={}: normal equations {:.3} ms (CPU {}), sum of squares {:.3} ms (CPU {})",
            l.len(),
            norm.len(),
            ne.0,
            cpu(ne.1),
            ss.0,
            cpu(ss.1)
        );
    }
}
