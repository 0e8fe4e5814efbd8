//! Training on the identification data: the PGNNs beat the friction compensator one
//! step ahead, as the paper reports; results are the same on any number of threads.

use pgnn_network::{Activation, Kind};
use pgnn_physics::feedforward::{MassFeedforward, NoFeedforward};
use pgnn_physics::identification::{
    ExperimentConfig, IoData, Split, fit_friction, fit_mass, run_experiment,
};
use pgnn_physics::params::PlantParams;
use pgnn_training::train::{TrainConfig, train};

fn data() -> IoData {
    run_experiment(&PlantParams::default(), &ExperimentConfig::paper(0)).unwrap()
}

fn config(kind: Kind, activation: Activation, restarts: usize) -> TrainConfig {
    TrainConfig {
        restarts,
        ..TrainConfig::paper(kind, activation, 2, 1)
    }
}

#[test]
fn pgnns_beat_the_friction_compensator_and_mass_explains_most_of_the_input() {
    let data = data();
    let split = Split::paper(data.usable());
    let friction = fit_friction(&data, split.train.clone());
    let mass: MassFeedforward = fit_mass(&data, split.train.clone());
    let none = data.mse(&NoFeedforward, split.test.clone());
    let mass_mse = data.mse(&mass, split.test.clone());
    let friction_mse = data.mse(&friction, split.test.clone());
    assert!(
        mass_mse < 0.1 * none,
        "mass-acceleration explains most of the input: {mass_mse} of {none}"
    );
    for kind in [Kind::Pgnn1, Kind::Pgnn2] {
        let t = train(
            &data,
            &split,
            &config(kind, Activation::Tanh, 3),
            &friction,
            &|| {},
        );
        let best = t.best();
        // The recorded test MSE is the network's one-step MSE on the test block.
        let direct = data.mse(&best.network, split.test.clone());
        assert!(
            (direct - best.test_mse).abs() < 1e-9 * direct,
            "{kind:?}: {direct} vs {}",
            best.test_mse
        );
        assert!(
            best.test_mse < friction_mse,
            "{kind:?}: test MSE {} vs friction compensator {friction_mse}",
            best.test_mse
        );
        assert!(best.guard.bounded);
        assert_eq!(t.candidates.len(), 3);
    }
}

#[test]
fn the_same_seed_gives_the_same_model_file_on_any_number_of_threads() {
    let data = data();
    let split = Split::paper(data.usable());
    let friction = fit_friction(&data, split.train.clone());
    let cfg = config(Kind::Pgnn2, Activation::Relu, 4);
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            train(&data, &split, &cfg, &friction, &|| {})
                .model_file(&cfg)
                .to_json()
        })
    };
    let one = run(1);
    assert_eq!(one, run(2));
    assert_eq!(one, run(3));
    let other_seed = TrainConfig { seed: 2, ..cfg };
    assert_ne!(
        one,
        train(&data, &split, &other_seed, &friction, &|| {})
            .model_file(&other_seed)
            .to_json()
    );
}

/// Every candidate (epochs, termination, MSEs, weights) is the same whether the restarts
/// run one per thread with serial passes (2 restarts on 1 or 2 threads) or with each
/// pass split over threads (2 restarts on 3 threads).
#[test]
fn candidates_are_identical_with_serial_and_parallel_passes() {
    let data = data();
    let split = Split::paper(data.usable());
    let friction = fit_friction(&data, split.train.clone());
    let cfg = TrainConfig {
        solver: pgnn_training::lm::TrainLm::new().with_epochs(30),
        ..config(Kind::Pgnn2, Activation::Tanh, 2)
    };
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let training = pool.install(|| train(&data, &split, &cfg, &friction, &|| {}));
        assert!(training.candidates.iter().all(|c| c.epochs > 0));
        format!("{:?}", training.candidates)
    };
    let one = run(1);
    assert_eq!(one, run(2));
    assert_eq!(one, run(3));
}

#[test]
fn a_non_finite_loss_of_the_selected_restart_is_named() {
    let data = data();
    let split = Split::paper(data.usable());
    let friction = fit_friction(&data, split.train.clone());
    let cfg = config(Kind::Pgnn2, Activation::Tanh, 1);
    let mut training = train(&data, &split, &cfg, &friction, &|| {});
    assert_eq!(training.non_finite_loss(), None);
    let selected = training.selected;
    training.candidates[selected].validation_mse = f64::INFINITY;
    training.candidates[selected].test_mse = f64::NAN;
    assert_eq!(
        training.non_finite_loss().as_deref(),
        Some("the selected restart 0 has a non-finite validation MSE (inf)")
    );
}
