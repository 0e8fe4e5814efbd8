//! Time of the orthogonal-projection training (`Regularization::Orthogonal`, the quick
//! study's 5 restarts) for dither/training seed pairs: epochs and time per epoch of each
//! configuration.
//!
//! `cargo run --release -p pgnn-training --example orthogonal_speed -- 0:1 3:4`
//! (pairs `dither:train`, default `0:1`).

use std::time::Instant;

use pgnn_network::{Activation, Kind};
use pgnn_physics::identification::{ExperimentConfig, Split, fit_friction, run_experiment};
use pgnn_physics::params::PlantParams;
use pgnn_training::regularization::{DEFAULT_BETA, Regularization};
use pgnn_training::train::{TrainConfig, train};

fn main() {
    let pairs: Vec<(u64, u64)> = std::env::args()
        .skip(1)
        .map(|a| {
            let (d, t) = a.split_once(':').expect("dither:train");
            (d.parse().unwrap(), t.parse().unwrap())
        })
        .collect();
    let pairs = if pairs.is_empty() {
        vec![(0, 1)]
    } else {
        pairs
    };
    let restarts: usize = std::env::var("RESTARTS").map_or(5, |s| s.parse().unwrap());
    for (dither, seed) in pairs {
        let data =
            run_experiment(&PlantParams::default(), &ExperimentConfig::paper(dither)).unwrap();
        let split = Split::paper(data.usable());
        let friction = fit_friction(&data, split.train.clone());
        for (activation, hidden) in [
            (Activation::Relu, 2),
            (Activation::Tanh, 2),
            (Activation::Relu, 4),
            (Activation::Tanh, 4),
        ] {
            let mut config = TrainConfig::paper(Kind::Pgnn2, activation, hidden, seed);
            config.restarts = restarts;
            config.regularization = Regularization::Orthogonal { beta: DEFAULT_BETA };
            let t0 = Instant::now();
            let training = train(&data, &split, &config, &friction, &|| {});
            let t = t0.elapsed().as_secs_f64();
            let epochs: Vec<String> = training
                .candidates
                .iter()
                .map(|c| format!("{}({})", c.epochs, c.termination.name()))
                .collect();
            let total: usize = training.candidates.iter().map(|c| c.epochs).sum();
            println!(
                "seeds {dither}:{seed} {activation:?} n={hidden}: {t:.2} s, {total} epochs, {:.2} ms per epoch; {}",
                t * 1e3 / total.max(1) as f64,
                epochs.join(" ")
            );
        }
    }
}
