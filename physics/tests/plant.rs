//! The plant against analytic solutions, the stick/slip rule and its own fine
//! integration.

use pgnn_physics::closed_loop::{ClosedLoop, Reference};
use pgnn_physics::feedback::FeedbackController;
use pgnn_physics::feedforward::NoFeedforward;
use pgnn_physics::params::{FrictionParams, PlantParams, Ripple, TS};
use pgnn_physics::plant::{IntegrationMode, IntegratorConfig, Plant, PlantState};
use pgnn_physics::trajectory::{BackAndForth, Preset};

/// Coulomb plus viscous friction only (fs = fc, no sinusoid, no ripple): free
/// deceleration then has a closed form.
fn coulomb_viscous() -> PlantParams {
    PlantParams {
        mass: 19.96,
        friction: FrictionParams {
            fs: 8.72,
            c1: 0.0,
            ..FrictionParams::TABLE_I
        },
        ripple: Ripple::none(),
    }
}

#[test]
fn free_deceleration_matches_the_analytic_solution_and_then_sticks() {
    let p = coulomb_viscous();
    let (m, fv, fc) = (p.mass, p.friction.fv, p.friction.fc);
    let v0 = 0.05;
    let mut plant = Plant::new(
        p,
        IntegratorConfig::default(),
        TS,
        PlantState { y: 0.0, v: v0 },
    )
    .unwrap();
    // m dv/dt = -fv v - fc:  v(t) = (v0 + fc/fv) exp(-fv t/m) - fc/fv until v = 0.
    let tau = m / fv;
    let vinf = fc / fv;
    let t_stop = tau * ((v0 + vinf) / vinf).ln();
    let y_exact = |t: f64| {
        let t = t.min(t_stop);
        (v0 + vinf) * tau * (1.0 - (-t / tau).exp()) - vinf * t
    };
    let v_exact = |t: f64| {
        if t >= t_stop {
            0.0
        } else {
            (v0 + vinf) * (-t / tau).exp() - vinf
        }
    };
    let n = (2.0 * t_stop / TS) as usize;
    let mut max_err: f64 = 0.0;
    for k in 1..=n {
        plant.step(0.0);
        let t = k as f64 * TS;
        max_err = max_err.max((plant.y() - y_exact(t)).abs());
        if (t - t_stop).abs() > 2.0 * TS {
            assert!((plant.state().v - v_exact(t)).abs() < 1e-12, "v at t = {t}");
        }
    }
    assert!(max_err < 1e-13, "position error {max_err:e} m");
    // At rest with no force it stays exactly at rest.
    let rest = plant.state();
    assert_eq!(rest.v, 0.0);
    for _ in 0..1000 {
        plant.step(0.0);
    }
    assert_eq!(plant.state(), rest);
    assert!((rest.y - y_exact(t_stop)).abs() < 1e-13);
}

#[test]
fn sticks_below_and_breaks_away_above_the_static_friction() {
    let p = PlantParams {
        friction: FrictionParams {
            c1: 0.0,
            ..FrictionParams::TABLE_I
        },
        ..PlantParams::table_i()
    };
    let fs = p.friction.fs;
    for &(force, moves) in &[
        (0.99 * fs, false),
        (-0.99 * fs, false),
        (fs, false),
        (1.01 * fs, true),
        (-1.01 * fs, true),
    ] {
        let mut plant = Plant::nominal(p.clone()).unwrap();
        // 5 s: ten viscous time constants m/fv.
        for _ in 0..50_000 {
            plant.step(force);
        }
        let s = plant.state();
        if moves {
            assert!(s.y * force > 0.0 && s.v * force > 0.0, "u = {force}: {s:?}");
            // Past the Stribeck zone it slides at the Coulomb/viscous equilibrium speed.
            let v_eq = (force.abs() - p.friction.fc) / p.friction.fv;
            assert!(
                (s.v.abs() - v_eq).abs() < 1e-3 * v_eq,
                "u = {force}: v = {}",
                s.v
            );
        } else {
            assert_eq!(
                s,
                PlantState { y: 0.0, v: 0.0 },
                "u = {force} must not move the mass"
            );
        }
    }
}

#[test]
fn the_position_sinusoid_counts_in_the_stick_rule() {
    // At y with c1*sin(omega*y) = -1.44 sin(2.21 y), a force that is below fs alone can
    // exceed it once the position force is added.
    let p = PlantParams::table_i();
    let y = std::f64::consts::FRAC_PI_2 / p.friction.omega; // sin = 1: position force -1.44 N
    let net_needed = p.friction.fs - 1.44; // u - (-1.44) > fs  <=>  u > fs - 1.44
    for &(u, moves) in &[(net_needed - 0.01, false), (net_needed + 0.01, true)] {
        let mut plant = Plant::new(
            p.clone(),
            IntegratorConfig::default(),
            TS,
            PlantState { y, v: 0.0 },
        )
        .unwrap();
        for _ in 0..100 {
            plant.step(u);
        }
        assert_eq!(plant.state().v != 0.0, moves, "u = {u}");
    }
}

#[test]
fn velocity_reversal_lands_on_rest_without_chattering() {
    // Moving at +0.01 m/s against a constant -30 N force: decelerate, reach v = 0,
    // the net force (-30 N) exceeds fs, so the mass reverses; the sign of v changes
    // exactly once and never oscillates.
    let mut plant = Plant::new(
        PlantParams::default(),
        IntegratorConfig::default(),
        TS,
        PlantState { y: 0.0, v: 0.01 },
    )
    .unwrap();
    let mut sign_changes = 0;
    let mut last = 1.0;
    for _ in 0..5_000 {
        plant.step(-30.0);
        let s = plant.state().v.signum();
        if plant.state().v != 0.0 && s != last {
            sign_changes += 1;
            last = s;
        }
    }
    assert_eq!(sign_changes, 1);
    assert!(plant.state().v < -0.3);
}

fn closed_loop_positions(config: IntegratorConfig, params: &PlantParams) -> Vec<f64> {
    let cycle = BackAndForth::preset(Preset::Nominal, TS);
    let reference = Reference::new(cycle.positions(1));
    let n = reference.len();
    let plant = Plant::new(params.clone(), config, TS, PlantState { y: 0.0, v: 0.0 }).unwrap();
    let mut lp = ClosedLoop::new(plant, FeedbackController::pid(TS), NoFeedforward, reference);
    lp.run(n).y
}

fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

#[test]
fn coarse_and_very_fine_integration_agree_over_a_nominal_cycle() {
    let params = PlantParams::default();
    let coarse = closed_loop_positions(IntegratorConfig::default(), &params);
    let fine = closed_loop_positions(
        IntegratorConfig {
            substeps: 200,
            mode: IntegrationMode::Uniform,
        },
        &params,
    );
    let coarse_uniform = closed_loop_positions(
        IntegratorConfig {
            substeps: 10,
            mode: IntegrationMode::Uniform,
        },
        &params,
    );
    let diff = max_abs_diff(&coarse, &fine);
    assert!(diff < 1e-12, "default vs 200 uniform sub-steps: {diff:e} m");
    let diff = max_abs_diff(&coarse_uniform, &fine);
    assert!(diff < 1e-12, "10 vs 200 uniform sub-steps: {diff:e} m");
    // The loop moved: the test is not comparing two resting masses.
    assert!(fine.iter().cloned().fold(0.0, f64::max) > 0.04);
}

#[test]
fn ripple_off_is_exactly_eq_clm() {
    let no_ripple = PlantParams::table_i();
    let zero_amplitude = PlantParams::with_ripple_amplitude(0.0);
    assert_eq!(
        closed_loop_positions(IntegratorConfig::default(), &no_ripple),
        closed_loop_positions(IntegratorConfig::default(), &zero_amplitude)
    );
    // eq. (2) term by term at one point.
    let f = FrictionParams::TABLE_I;
    let (v, y) = (2e-3, 0.03);
    let expected = f.fv * v
        + f.fc
        + (f.fs - f.fc) * (-(v / f.vs) * (v / f.vs)).exp()
        + f.c1 * (f.omega * y).sin();
    assert_eq!(no_ripple.friction_force(v, y), expected);
    assert_eq!(no_ripple.position_force(y), f.c1 * (f.omega * y).sin());
    let rippled = PlantParams::with_ripple_amplitude(0.3);
    let expected_ripple = 0.3 * (std::f64::consts::TAU * y / Ripple::DEFAULT_PERIOD).sin();
    assert!(
        (rippled.position_force(y) - no_ripple.position_force(y) - expected_ripple).abs() < 1e-15
    );
}

#[test]
fn non_physical_parameters_are_refused_by_name() {
    let cases: Vec<(&str, PlantParams)> = vec![
        (
            "m",
            PlantParams {
                mass: 0.0,
                ..PlantParams::table_i()
            },
        ),
        (
            "m",
            PlantParams {
                mass: -1.0,
                ..PlantParams::table_i()
            },
        ),
        (
            "vs",
            PlantParams {
                friction: FrictionParams {
                    vs: 0.0,
                    ..FrictionParams::TABLE_I
                },
                ..PlantParams::table_i()
            },
        ),
        (
            "vs",
            PlantParams {
                friction: FrictionParams {
                    vs: -1e-3,
                    ..FrictionParams::TABLE_I
                },
                ..PlantParams::table_i()
            },
        ),
        (
            "fc",
            PlantParams {
                friction: FrictionParams {
                    fc: -1.0,
                    ..FrictionParams::TABLE_I
                },
                ..PlantParams::table_i()
            },
        ),
        (
            "fv",
            PlantParams {
                friction: FrictionParams {
                    fv: -41.0,
                    ..FrictionParams::TABLE_I
                },
                ..PlantParams::table_i()
            },
        ),
        (
            "fs",
            PlantParams {
                friction: FrictionParams {
                    fs: -2.0,
                    ..FrictionParams::TABLE_I
                },
                ..PlantParams::table_i()
            },
        ),
        (
            "fs",
            PlantParams {
                friction: FrictionParams {
                    fs: 5.0,
                    ..FrictionParams::TABLE_I
                },
                ..PlantParams::table_i()
            },
        ),
        (
            "c1",
            PlantParams {
                friction: FrictionParams {
                    c1: f64::NAN,
                    ..FrictionParams::TABLE_I
                },
                ..PlantParams::table_i()
            },
        ),
        (
            "ripple_period",
            PlantParams {
                ripple: Ripple {
                    period: 0.0,
                    harmonics: vec![],
                },
                ..PlantParams::table_i()
            },
        ),
    ];
    for (name, params) in cases {
        let err = Plant::nominal(params).unwrap_err();
        assert_eq!(err.name, name);
        assert!(err.to_string().contains(&format!("`{name}`")), "{err}");
    }
    let err = Plant::new(
        PlantParams::default(),
        IntegratorConfig {
            substeps: 0,
            mode: IntegrationMode::Adaptive,
        },
        TS,
        PlantState { y: 0.0, v: 0.0 },
    )
    .unwrap_err();
    assert_eq!(err.name, "substeps");
    let err = Plant::new(
        PlantParams::default(),
        IntegratorConfig::default(),
        TS,
        PlantState {
            y: f64::NAN,
            v: 0.0,
        },
    )
    .unwrap_err();
    assert_eq!(err.name, "y0");
}
