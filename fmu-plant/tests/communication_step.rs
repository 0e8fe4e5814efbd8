//! ClmPlant with communication steps of any positive length, through its exported C
//! functions: steps of 3.7 samples, of 0.3 samples and of irregular lengths equal the
//! in-process plant's `advance` over the same steps bit for bit; a step of more than
//! `MAX_SAMPLES_PER_STEP` samples is refused at once, naming the bound.

use std::time::{Duration, Instant};

use fmi2_testkit::{Fmi2Status, Instance};
use fmu_plant::MAX_SAMPLES_PER_STEP;
use pgnn_physics::params::{PlantParams, TS};
use pgnn_physics::plant::Plant;

mod common;
use common::{fmi, vr};

const OK: Fmi2Status = Fmi2Status::OK;
const ERROR: Fmi2Status = Fmi2Status::ERROR;

fn initialized(name: &str) -> Instance<'static> {
    let inst = fmi().instantiate(name);
    inst.initialize(0.0);
    inst
}

/// A force through stick, break-away, slip and reversals: a 60 N sine of 1.5 Hz plus 15 N.
fn force(t: f64) -> f64 {
    60.0 * (2.0 * std::f64::consts::PI * 1.5 * t).sin() + 15.0
}

/// Steps the FMU and the in-process plant over the points `points` with the force at each
/// point held; `(y, v)` of both after every step, as bits.
fn both(name: &str, points: &[f64]) -> (Vec<[u64; 2]>, Vec<[u64; 2]>) {
    let inst = initialized(name);
    let mut plant = Plant::nominal(PlantParams::default()).unwrap();
    let (mut fmu, mut in_process) = (Vec::new(), Vec::new());
    for w in points.windows(2) {
        let (t, h) = (w[0], w[1] - w[0]);
        assert_eq!(inst.set_real(&[(vr("u"), force(t))]), OK);
        assert_eq!(inst.step(t, h), OK, "t = {t}: {:?}", inst.messages());
        let out = inst.get_reals(&[vr("y"), vr("v")]);
        fmu.push([out[0], out[1]].map(f64::to_bits));
        plant.advance(force(t), h);
        in_process.push([plant.state().y, plant.state().v].map(f64::to_bits));
    }
    (fmu, in_process)
}

#[test]
fn steps_of_any_length_equal_the_in_process_plant_bit_for_bit() {
    // fmpy's points `n*h` for h of 3.7 and 0.3 samples; irregular steps between 0.1 and 5
    // samples.
    let regular = |h: f64, n: usize| (0..=n).map(|i| i as f64 * h).collect::<Vec<_>>();
    let mut irregular = vec![0.0];
    for i in 0..4000_u32 {
        let h = TS * (0.1 + 4.9 * f64::from((i * 7919) % 1000) / 1000.0);
        irregular.push(irregular.last().unwrap() + h);
    }
    for (name, points) in [
        ("3.7", regular(3.7 * TS, 5000)),
        ("0.3", regular(0.3 * TS, 20_000)),
        ("irregular", irregular),
    ] {
        let (fmu, in_process) = both(name, &points);
        assert_eq!(fmu, in_process, "{name}");
        let v: Vec<f64> = fmu.iter().map(|s| f64::from_bits(s[1])).collect();
        assert!(
            v.iter().any(|&v| v > 0.01) && v.iter().any(|&v| v < -0.01),
            "{name}: the mover moves both ways"
        );
    }
}

#[test]
fn a_step_of_1e6_seconds_is_refused_at_once_naming_the_bound() {
    let inst = initialized("long");
    let saved = inst.get_fmu_state();
    assert_eq!(inst.set_real(&[(vr("u"), 100.0)]), OK);
    let started = Instant::now();
    assert_eq!(inst.step(0.0, 1e6), ERROR);
    // Integrating the 1e10 samples would take many minutes; the refusal takes no time.
    // (A bound, generous for a loaded machine, against a hang, not a speed claim.)
    assert!(started.elapsed() < Duration::from_secs(5));
    assert_eq!(
        inst.last_error(),
        format!(
            "fmi2DoStep: communication step 1000000 s would integrate 1e10 samples of ts = {TS} s; \
             at most 1e8 samples per step are allowed"
        )
    );
    assert_eq!(MAX_SAMPLES_PER_STEP, 100_000_000);
    // Restoring the state taken before leaves the Error state, at the start.
    assert_eq!(inst.set_fmu_state(&saved), OK);
    assert_eq!(inst.get_real(vr("y")), 0.0);
    assert_eq!(inst.step(0.0, 3.7 * TS), OK);
    // One sample beyond the bound is refused too.
    let over = initialized("over");
    assert_eq!(
        over.step(0.0, (MAX_SAMPLES_PER_STEP + 1) as f64 * TS),
        ERROR
    );
    assert!(
        over.last_error()
            .contains("would integrate 1.00000001e8 samples"),
        "{}",
        over.last_error()
    );
}
