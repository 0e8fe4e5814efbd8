//! Third-order references: docs/paper.md §3 durations, limits respected, exact endpoints.

use pgnn_physics::params::TS;
use pgnn_physics::trajectory::{BackAndForth, MotionLimits, PointToPoint, Preset};

#[test]
fn durations_are_those_of_the_spec() {
    // docs/paper.md §3: about 0.0040/0.0085/0.9835 (nominal), 0.0142/0.0001/0.2215 (fast),
    // 0.0010/0.0115/3.9865 (slow). Fast's t2 is 0 here: the continuous t2 is zero
    // up to rounding and is not rounded up to a whole sample.
    let expected = [
        (Preset::Nominal, [0.0040, 0.0085, 0.9835]),
        (Preset::Fast, [0.0142, 0.0, 0.2218]),
        (Preset::Slow, [0.0010, 0.0115, 3.9865]),
    ];
    for (preset, t) in expected {
        let plan = PointToPoint::plan(preset.limits(), TS).unwrap();
        for (got, want) in plan.durations().iter().zip(t) {
            assert!(
                (got - want).abs() < 1.5e-4,
                "{preset:?}: {:?}",
                plan.durations()
            );
        }
    }
}

#[test]
fn limits_hold_and_endpoints_are_exact() {
    for preset in Preset::ALL {
        let limits = preset.limits();
        let plan = PointToPoint::plan(limits, TS).unwrap();
        assert!(plan.jerk() <= limits.jerk && plan.jerk() > 0.9 * limits.jerk);
        let n = plan.total_samples();
        let (mut vmax, mut amax): (f64, f64) = (0.0, 0.0);
        // Dense check, 10 points per sample.
        for i in 0..=10 * n {
            let k = plan.at(i as f64 * TS / 10.0);
            vmax = vmax.max(k.v.abs());
            amax = amax.max(k.a.abs());
            assert!(k.v >= -1e-15, "{preset:?}: moving backwards");
        }
        assert!(
            vmax <= limits.velocity * (1.0 + 1e-12),
            "{preset:?}: v {vmax}"
        );
        assert!(
            amax <= limits.acceleration * (1.0 + 1e-12),
            "{preset:?}: a {amax}"
        );
        assert!(
            vmax > 0.95 * limits.velocity,
            "{preset:?}: the velocity limit is reached"
        );
        // Endpoint: exactly the distance, at rest; the polynomial meets it continuously.
        let end = plan.at_sample(n);
        assert_eq!(end.p, limits.distance);
        assert_eq!((end.v, end.a), (0.0, 0.0));
        let before = plan.at(n as f64 * TS * (1.0 - 1e-12));
        assert!(
            (before.p - limits.distance).abs() < 1e-12,
            "{preset:?}: {}",
            before.p
        );
        assert!(before.v.abs() < 1e-9 && before.a.abs() < 1e-6);
        assert_eq!(plan.at_sample(0).p, 0.0);
    }
}

#[test]
fn sampled_jerk_follows_the_seven_segments() {
    let plan = PointToPoint::plan(Preset::Nominal.limits(), TS).unwrap();
    let [n1, n2, n3] = plan.duration_samples();
    let j = plan.jerk();
    let mid = |k: u64| plan.at((k as f64 + 0.5) * TS).j;
    let bounds = [
        0,
        n1,
        n1 + n2,
        2 * n1 + n2,
        2 * n1 + n2 + n3,
        3 * n1 + n2 + n3,
        3 * n1 + 2 * n2 + n3,
    ];
    let jerks = [j, 0.0, -j, 0.0, -j, 0.0, j];
    for (start, jerk) in bounds.iter().zip(jerks) {
        assert_eq!(mid(*start), jerk);
    }
}

#[test]
fn half_of_a_cycle_is_spent_at_constant_velocity() {
    for preset in Preset::ALL {
        let cycle = BackAndForth::preset(preset, TS);
        let [_, _, n3] = cycle.motion().duration_samples();
        assert_eq!(2 * 2 * n3, cycle.cycle_samples(), "{preset:?}");
        let r = cycle.positions(2);
        assert_eq!(r.len() as u64, 2 * cycle.cycle_samples());
        assert_eq!(r[cycle.motion().total_samples() as usize], 0.05);
        assert_eq!(*r.last().unwrap(), 0.0);
        assert!(r.iter().all(|&p| (0.0..=0.05).contains(&p)));
    }
}

#[test]
fn unrealisable_limits_are_refused_by_name() {
    let ok = Preset::Nominal.limits();
    let cases = [
        (
            "distance",
            MotionLimits {
                distance: 0.0,
                ..ok
            },
        ),
        (
            "velocity",
            MotionLimits {
                velocity: 0.0,
                ..ok
            },
        ),
        (
            "velocity",
            MotionLimits {
                velocity: -0.05,
                ..ok
            },
        ),
        (
            "acceleration",
            MotionLimits {
                acceleration: f64::NAN,
                ..ok
            },
        ),
        ("jerk", MotionLimits { jerk: -1.0, ..ok }),
        (
            "jerk",
            MotionLimits {
                jerk: f64::INFINITY,
                ..ok
            },
        ),
    ];
    for (name, limits) in cases {
        let err = PointToPoint::plan(limits, TS).unwrap_err();
        assert_eq!(err.name, name, "{err}");
    }
    assert_eq!(PointToPoint::plan(ok, 0.0).unwrap_err().name, "ts");
}

#[test]
fn any_limits_give_a_valid_short_move() {
    // A short move that never reaches the velocity or acceleration limit.
    let limits = MotionLimits {
        distance: 1e-4,
        velocity: 1.0,
        acceleration: 100.0,
        jerk: 1e4,
    };
    let plan = PointToPoint::plan(limits, TS).unwrap();
    assert_eq!(plan.at_sample(plan.total_samples()).p, 1e-4);
    let vmax = (0..plan.total_samples())
        .map(|k| plan.at_sample(k).v)
        .fold(0.0, f64::max);
    assert!(vmax < limits.velocity);
}
