//! What the regularization tests share: one cycle of the identification experiment, a
//! PGNN-II on its normalization, and a data problem with extra residuals.
#![allow(dead_code)]

use pgnn_network::{Activation, Kind, MinMax, Network};
use pgnn_physics::identification::{ExperimentConfig, IoData, run_experiment};
use pgnn_physics::params::{PlantParams, TS};
use pgnn_training::augmented::Augmented;
use pgnn_training::dataset::Normalized;
use pgnn_training::problem::NetworkProblem;

/// One nominal cycle of the identification experiment with dither seed `seed`.
pub fn one_cycle(seed: u64) -> IoData {
    let config = ExperimentConfig {
        cycles: 1,
        ..ExperimentConfig::paper(seed)
    };
    run_experiment(&PlantParams::default(), &config).unwrap()
}

/// A PGNN-II with 2 tanh neurons.
pub fn pgnn2(input_norm: MinMax, output_norm: MinMax, params: Vec<f64>) -> Network {
    Network {
        kind: Kind::Pgnn2,
        activation: Activation::Tanh,
        hidden: 2,
        input_norm,
        output_norm,
        ts: TS,
        params,
    }
}

/// `net`'s data residuals on `data` (no mass floor), then `extra`'s.
pub fn augmented<'a, E>(net: &'a Network, data: &'a Normalized, extra: E) -> Augmented<'a, E> {
    Augmented {
        data: NetworkProblem {
            net,
            data,
            mass_floor: None,
        },
        extra,
    }
}
