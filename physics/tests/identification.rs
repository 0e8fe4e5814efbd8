//! The identification experiment and the least-squares baselines.

use pgnn_physics::feedforward::{FrictionCompensator, InverseModel, NoFeedforward, Window};
use pgnn_physics::identification::{
    ExperimentConfig, IoData, Split, fit_friction, fit_mass, run_experiment,
};
use pgnn_physics::params::{PlantParams, TS};

#[test]
fn least_squares_recovers_the_parameters_of_a_plant_that_has_exactly_that_model() {
    // Measured positions of a real dithered experiment, and the input that the model
    // u(t) = -u(t-1) + m ddy + fv (dy + dy1) + fc (sgn dy + sgn dy1) assigns to them.
    let y = run_experiment(&PlantParams::default(), &ExperimentConfig::paper(3))
        .unwrap()
        .y;
    let truth = FrictionCompensator {
        m: 21.5,
        fv: 37.0,
        fc: 7.5,
        ts: TS,
    };
    let mut u = vec![0.0; y.len()];
    for t in 2..y.len() - 1 {
        u[t] = truth.force(&Window::of(&y, t), u[t - 1]);
    }
    let data = IoData { ts: TS, u, y };
    let split = Split::paper(data.usable());
    let fit = fit_friction(&data, split.train.clone());
    for (got, want) in [(fit.m, truth.m), (fit.fv, truth.fv), (fit.fc, truth.fc)] {
        assert!((got - want).abs() < 1e-8 * want, "{fit:?}");
    }
    assert!(data.mse(&fit, split.test.clone()) < 1e-12);
}

#[test]
fn estimates_on_the_simulated_motor_are_close_to_table_i() {
    let plant = PlantParams::default();
    let data = run_experiment(&plant, &ExperimentConfig::paper(0)).unwrap();
    let split = Split::paper(data.usable());
    let mass = fit_mass(&data, split.train.clone());
    let fric = fit_friction(&data, split.train.clone());
    assert!((mass.m - plant.mass).abs() < 0.01 * plant.mass, "{mass:?}");
    assert!((fric.m - plant.mass).abs() < 0.01 * plant.mass, "{fric:?}");
    assert!(
        (fric.fv - plant.friction.fv).abs() < 0.1 * plant.friction.fv,
        "{fric:?}"
    );
    assert!(
        (fric.fc - plant.friction.fc).abs() < 0.1 * plant.friction.fc,
        "{fric:?}"
    );
    // Mass explains most of the input, friction most of what remains (as the paper reports).
    let none = data.mse(&NoFeedforward, split.test.clone());
    let m = data.mse(&mass, split.test.clone());
    let f = data.mse(&fric, split.test.clone());
    assert!(
        m < 0.1 * none && f < 0.05 * m,
        "none {none} mass {m} friction {f}"
    );
}

#[test]
fn no_feedforward_mse_is_near_the_papers_8_22e3() {
    // The test MSE of a 15 % block is dominated by a few hundred dither values, so one
    // seed scatters by about +/- 8 %; the mean over seeds is the reproducible figure.
    let plant = PlantParams::default();
    let seeds = 0..8u64;
    let n = (seeds.end - seeds.start) as f64;
    let mean = seeds
        .map(|seed| {
            let data = run_experiment(&plant, &ExperimentConfig::paper(seed)).unwrap();
            data.mse(&NoFeedforward, Split::paper(data.usable()).test)
        })
        .sum::<f64>()
        / n;
    assert!(
        (mean - 8.22e3).abs() < 0.1 * 8.22e3,
        "mean no-feedforward test MSE {mean}"
    );
}

#[test]
fn the_experiment_is_the_papers_and_reproducible() {
    let config = ExperimentConfig::paper(7);
    let a = run_experiment(&PlantParams::default(), &config).unwrap();
    let b = run_experiment(&PlantParams::default(), &config).unwrap();
    assert_eq!(a, b);
    // Four nominal cycles of 3.934 s at 1e-4 s.
    assert_eq!(a.u.len(), 4 * 39_340);
    let split = Split::paper(a.usable());
    assert_eq!(split.train.start, 2);
    assert_eq!(split.test.end, a.u.len() - 1);
    let frac = split.train.len() as f64 / a.usable().len() as f64;
    assert!((frac - 0.7).abs() < 1e-4);
    let c = run_experiment(&PlantParams::default(), &ExperimentConfig::paper(8)).unwrap();
    assert_ne!(a.u, c.u);
}
