//! PgnnController with communication steps of any length, through its exported C
//! functions: steps of 1, 2 and 10 samples equal per-sample stepping with the same held
//! inputs bit for bit; a step of 3.7 samples gives the documented sampled-data result (every
//! sample instant in `[t, t + h)` run with `y` held at `t`, the outputs between instants
//! those of the last sample), checked against the in-process controller run with the same
//! held inputs; FMU states between instants; the external-reference mode's one-sample rule;
//! and the bound on the samples of one step.

use std::path::Path;
use std::time::{Duration, Instant};

use fmi2_testkit::{Fmi2Status, Instance, file_uri};
use fmu_controller::{MAX_SAMPLES_PER_STEP, PgnnController};
use pgnn_models::FeedforwardModel;
use pgnn_physics::closed_loop::Reference;
use pgnn_physics::controller::{Controller, ControllerOutput};
use pgnn_physics::dither::{Dither, DitherConfig};
use pgnn_physics::feedback::{FeedbackController, FeedbackSettings};
use pgnn_physics::feedforward::{MassFeedforward, Window};
use pgnn_physics::params::{PlantParams, TS};
use pgnn_physics::plant::Plant;
use pgnn_physics::trajectory::{BackAndForth, Preset};
use tempfile::TempDir;

mod common;
use common::{fmi, items, vr};

const OK: Fmi2Status = Fmi2Status::OK;
const ERROR: Fmi2Status = Fmi2Status::ERROR;

/// The dither of the tests: the paper's 80 N held 100 samples, so steps of 2, 10 and 3.7
/// samples cross hold boundaries at every phase.
const DITHER_STD: f64 = 80.0;
const DITHER_HOLD: f64 = 0.01;
const DITHER_SEED: i32 = 11;

/// One nominal back-and-forth motion and some rest after it.
const SAMPLES: usize = 39_340 + 660;

fn mass_model() -> FeedforwardModel {
    FeedforwardModel::Mass(MassFeedforward {
        m: PlantParams::default().mass,
        ts: TS,
    })
}

/// A resources folder holding the mass feedforward as `mass.json`.
fn resources() -> TempDir {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("mass.json"), mass_model().to_json()).unwrap();
    dir
}

/// A dithered mass-feedforward controller, initialized at `start`.
fn controller(name: &str, dir: &Path, start: f64, logging: bool) -> Instance<'static> {
    let inst = fmi()
        .try_instantiate_logging(
            name,
            &fmu_export::guid::<PgnnController>(),
            Some(&file_uri(dir)),
            logging,
        )
        .unwrap();
    configure(&inst);
    inst.initialize(start);
    inst
}

/// Sets the parameters of [`controller`] (again after fmi2Reset).
fn configure(inst: &Instance<'_>) {
    assert_eq!(inst.set_integer(&items(&[("feedforward", "mass")])), OK);
    assert_eq!(
        inst.set_real(&[
            (vr("dither_std"), DITHER_STD),
            (vr("dither_hold"), DITHER_HOLD)
        ]),
        OK
    );
    assert_eq!(inst.set_integer(&[(vr("dither_seed"), DITHER_SEED)]), OK);
}

/// The same controller in process.
fn in_process_controller() -> Controller<FeedforwardModel> {
    let dither = Dither::new(DitherConfig {
        std_dev: DITHER_STD,
        hold_samples: (DITHER_HOLD / TS).round() as u32,
        seed: DITHER_SEED as u64,
    })
    .unwrap();
    let feedback = FeedbackController::new(&FeedbackSettings::PAPER, TS).unwrap();
    Controller::new(feedback, mass_model())
        .with_force_limit(1e6)
        .with_dither(dither)
}

fn nominal_reference() -> Reference {
    Reference::cycles(BackAndForth::preset(Preset::Nominal, TS), 1)
}

fn plant() -> Plant {
    Plant::nominal(PlantParams::default()).unwrap()
}

/// The outputs read at one communication point, as bits: u, u_ff, u_fb, r, e, dither, and
/// the plant's y set just before.
type Point = [u64; 7];

const OUTPUTS: [&str; 6] = ["u", "u_ff", "u_fb", "r", "e", "dither"];

/// Reads the outputs after setting `y`, as fmpy and our master do at a point.
fn read_point(inst: &Instance<'_>, y: f64) -> Point {
    assert_eq!(inst.set_real(&[(vr("y"), y)]), OK);
    let o = inst.get_reals(&OUTPUTS.map(vr));
    [o[0], o[1], o[2], o[3], o[4], o[5], y].map(f64::to_bits)
}

/// Communication point `n` of a run from `start` with steps `h`, as fmpy computes it.
fn point(start: f64, n: usize, h: f64) -> f64 {
    start + n as f64 * h
}

/// The controller FMU against the in-process plant with communication steps of `h`
/// (`u` held over each step, `y` set at each point) from `start` until `SAMPLES` samples
/// have passed: the outputs at every point.
fn fmu_loop(inst: &Instance<'_>, start: f64, h: f64) -> Vec<Point> {
    let mut plant = plant();
    let steps = (SAMPLES as f64 * TS / h).round() as usize;
    (0..steps)
        .map(|n| {
            let p = read_point(inst, plant.y());
            let (t, next) = (point(start, n, h), point(start, n + 1, h));
            assert_eq!(inst.step(t, next - t), OK, "n = {n}: {:?}", inst.messages());
            plant.advance(f64::from_bits(p[0]), next - t);
            p
        })
        .collect()
}

/// The same loop, but the FMU stepped one sample at a time: `y` set only at the points of
/// step `m * ts` (held over the samples in between), the outputs read only there.
fn per_sample_loop(inst: &Instance<'_>, m: usize) -> Vec<Point> {
    let mut plant = plant();
    let mut points = Vec::new();
    let mut u = 0.0;
    for k in 0..SAMPLES {
        if k % m == 0 {
            let p = read_point(inst, plant.y());
            u = f64::from_bits(p[0]);
            points.push(p);
        }
        assert_eq!(inst.step(k as f64 * TS, TS), OK, "k = {k}");
        if (k + 1) % m == 0 {
            plant.advance(u, m as f64 * TS);
        }
    }
    points
}

#[test]
fn steps_of_1_2_and_10_samples_equal_per_sample_stepping_with_held_inputs_bit_for_bit() {
    let dir = resources();
    for m in [1, 2, 10] {
        let h = m as f64 * TS;
        let stepped = fmu_loop(&controller("whole", dir.path(), 0.0, true), 0.0, h);
        let per_sample = per_sample_loop(&controller("per-sample", dir.path(), 0.0, false), m);
        assert_eq!(stepped.len(), SAMPLES / m);
        for (n, (a, b)) in stepped.iter().zip(&per_sample).enumerate() {
            assert_eq!(a, b, "m = {m}, point {n}");
        }
        // At the instants the reference is the trajectory's own sample.
        let r = nominal_reference();
        for (n, p) in stepped.iter().enumerate().step_by(97) {
            assert_eq!(
                f64::from_bits(p[3]),
                r.at((n * m) as i64),
                "m = {m}, point {n}"
            );
        }
    }
}

#[test]
fn whole_steps_from_a_start_time_other_than_zero_give_the_same_outputs() {
    // The grid starts at the first communication point: only the sample count matters.
    let dir = resources();
    let h = 10.0 * TS;
    let from_zero = fmu_loop(&controller("zero", dir.path(), 0.0, false), 0.0, h);
    let from_later = fmu_loop(&controller("later", dir.path(), 12.345, false), 12.345, h);
    assert_eq!(from_zero, from_later);
}

#[test]
fn a_master_adding_up_its_time_gets_the_per_sample_outputs_for_a_million_steps() {
    // After 10^6 steps of t += 1e-4 s the points are 2e-5 samples off n*ts (beyond the grid
    // tolerance of 1e-6 samples); every step still runs one sample and ends at an instant.
    let dir = resources();
    let exact = controller("exact", dir.path(), 0.0, false);
    let summed = controller("summed", dir.path(), 0.0, false);
    let mut t = 0.0_f64;
    for n in 0..1_000_000_usize {
        let y = 1e-3 * ((n % 7919) as f64 / 7919.0);
        let (a, b) = (read_point(&exact, y), read_point(&summed, y));
        assert_eq!(a, b, "step {n}, t = {t}");
        assert_eq!(exact.step(n as f64 * TS, TS), OK);
        let next = t + TS;
        assert_eq!(
            summed.step(t, next - t),
            OK,
            "step {n}: {:?}",
            summed.messages()
        );
        t = next;
    }
    assert!(
        (t / TS - 1e6).abs() > 1e-5,
        "the sum drifted off the grid: {t}"
    );
}

/// The documented result of steps of 3.7 samples, computed in process: communication
/// point `n` is `t_n = n*h`, and step `n` runs the samples `k` with `k*ts` in
/// `[t_n, t_{n+1})`, i.e. `37n <= 10k < 37(n+1)` in integers, all with `y(t_n)`. The outputs
/// at `t_n` are those of sample `k = 3.7n` computed from `y(t_n)` when `t_n` is an instant
/// (every tenth point), otherwise those of the last sample run, held.
fn in_process_3_7(points: usize) -> Vec<Point> {
    let h = 3.7 * TS;
    let reference = nominal_reference();
    let mut ctrl = in_process_controller();
    let mut plant = plant();
    let mut held = None;
    let mut k = 0_i64;
    let mut out = Vec::new();
    for n in 0..points as i64 {
        let y = plant.y();
        let (w, o) = if 37 * n % 10 == 0 {
            assert_eq!(k, 37 * n / 10);
            let w = reference.window(k);
            (w, ctrl.output(&w, y))
        } else {
            held.unwrap()
        };
        out.push([o.u, o.u_ff, o.u_fb, w.now, o.e, o.dither, y].map(f64::to_bits));
        while 10 * k < 37 * (n + 1) {
            let w = reference.window(k);
            let s = ctrl.output(&w, y);
            ctrl.advance(&s);
            held = Some((w, s));
            k += 1;
        }
        let (t, next) = (point(0.0, n as usize, h), point(0.0, n as usize + 1, h));
        plant.advance(o.u, next - t);
    }
    out
}

#[test]
fn a_step_of_3_7_samples_gives_the_documented_sampled_data_result() {
    let dir = resources();
    let h = 3.7 * TS;
    let inst = controller("fraction", dir.path(), 0.0, true);
    let got = fmu_loop(&inst, 0.0, h);
    let expected = in_process_3_7(got.len());
    assert_eq!(got.len(), 10_811);
    for (n, (g, e)) in got.iter().zip(&expected).enumerate() {
        assert_eq!(g, e, "point {n}");
    }
    // The step is logged once, under logEvents.
    let logged: Vec<_> = inst
        .messages()
        .into_iter()
        .filter(|m| m.text.contains("is not a whole number of samples"))
        .collect();
    assert_eq!(logged.len(), 1, "{logged:?}");
    assert_eq!(logged[0].category, "logEvents");
    assert_eq!(logged[0].status, OK);
    // A real loop, and not the per-sample one: it tracks, with larger errors.
    let max_e = |p: &[Point]| {
        p.iter()
            .map(|s| f64::from_bits(s[4]).abs())
            .fold(0.0, f64::max)
    };
    let per_sample = fmu_loop(&controller("ts", dir.path(), 0.0, false), 0.0, TS);
    let (e_frac, e_ts) = (max_e(&got), max_e(&per_sample));
    assert!(e_ts < e_frac && e_frac < 1e-2, "{e_ts} {e_frac}");
    // Whole-sample steps log nothing of the kind.
    let whole = controller("quiet", dir.path(), 0.0, true);
    fmu_loop(&whole, 0.0, 2.0 * TS);
    assert!(
        whole
            .messages()
            .iter()
            .all(|m| !m.text.contains("whole number")),
        "{:?}",
        whole.messages()
    );
}

#[test]
fn steps_shorter_than_a_sample_hold_the_last_sample_until_the_next_instant() {
    let dir = resources();
    let inst = controller("short", dir.path(), 0.0, false);
    let reference = nominal_reference();
    let mut ctrl = in_process_controller();
    let y = 1e-6;
    let bits = |w: &Window, o: &ControllerOutput| {
        [o.u, o.u_ff, o.u_fb, w.now, o.e, o.dither, y].map(f64::to_bits)
    };
    // Steps of 0.4 samples: [0, 0.4) runs instant 0, [0.4, 0.8) none, [0.8, 1.2) instant
    // 1, [1.2, 1.6) none, [1.6, 2) none (instant 2 is its end), [2, 2.4) instant 2.
    let h = 0.4 * TS;
    let mut last = None;
    for (n, runs) in [Some(0), None, Some(1), None, None, Some(2)]
        .into_iter()
        .enumerate()
    {
        let p = read_point(&inst, y);
        let at_instant = n % 5 == 0;
        if let Some(k) = runs {
            let w = reference.window(k);
            let o = ctrl.output(&w, y);
            if at_instant {
                assert_eq!(
                    p,
                    bits(&w, &o),
                    "point {n}: sample {k} from y at its instant"
                );
            } else {
                let (w, o) = last.unwrap();
                assert_eq!(p, bits(&w, &o), "point {n}: held");
            }
            ctrl.advance(&o);
            last = Some((w, o));
        } else {
            let (w, o) = last.unwrap();
            assert_eq!(p, bits(&w, &o), "point {n}: held");
        }
        let t = point(0.0, n, h);
        assert_eq!(inst.step(t, point(0.0, n + 1, h) - t), OK);
    }
}

#[test]
fn a_state_saved_between_instants_restores_the_held_outputs_and_the_grid() {
    let dir = resources();
    let h = 3.7 * TS;
    let inst = controller("state", dir.path(), 0.0, false);
    let mut plant = plant();
    let run = |from: usize, to: usize, plant: &mut Plant| -> Vec<Point> {
        (from..to)
            .map(|n| {
                let p = read_point(&inst, plant.y());
                let (t, next) = (point(0.0, n, h), point(0.0, n + 1, h));
                assert_eq!(inst.step(t, next - t), OK);
                plant.advance(f64::from_bits(p[0]), next - t);
                p
            })
            .collect()
    };
    run(0, 1003, &mut plant);
    let saved_plant = plant.clone();
    let saved = inst.get_fmu_state();
    let bytes = inst.serialize(&saved).unwrap();
    let first = run(1003, 2000, &mut plant);
    assert_eq!(inst.set_fmu_state(&saved), OK);
    assert_eq!(run(1003, 2000, &mut saved_plant.clone()), first);
    let restored = inst.deserialize(&bytes).unwrap();
    assert_eq!(inst.set_fmu_state(&restored), OK);
    assert_eq!(run(1003, 2000, &mut saved_plant.clone()), first);
    let expected = in_process_3_7(2000);
    assert_eq!(first, expected[1003..]);
}

#[test]
fn with_the_external_reference_every_step_must_be_one_sample() {
    let dir = resources();
    let inst = fmi().instantiate_in("external", &file_uri(dir.path()));
    assert_eq!(
        inst.set_integer(&items(&[
            ("feedforward", "mass"),
            ("trajectory", "external")
        ])),
        OK
    );
    inst.initialize(0.0);
    assert_eq!(inst.set_real(&[(vr("r_next"), 1e-4)]), OK);
    assert_eq!(inst.step(0.0, TS), OK);
    let saved = inst.get_fmu_state();
    for h in [2.0 * TS, 0.5 * TS, 1.5 * TS] {
        assert_eq!(inst.set_fmu_state(&saved), OK);
        assert_eq!(inst.step(TS, h), ERROR, "h = {h}");
        let e = inst.last_error();
        assert!(
            e.starts_with(
                "fmi2DoStep: with trajectory = \"external\" every step must be one sample"
            ) && e.contains("r_next is the reference one sample ahead")
                && e.contains(&format!("got h = {h} s")),
            "{e}"
        );
    }
    assert_eq!(inst.set_fmu_state(&saved), OK);
    assert_eq!(inst.step(TS, TS), OK);
    assert_eq!(
        inst.get_real(vr("r")),
        1e-4,
        "r(t_1) = the r_next set at t_0"
    );
}

#[test]
fn a_step_of_1e6_seconds_is_refused_at_once_naming_the_bound() {
    let dir = resources();
    let inst = controller("long", dir.path(), 0.0, false);
    let saved = inst.get_fmu_state();
    let started = Instant::now();
    assert_eq!(inst.step(0.0, 1e6), ERROR);
    // Running the 1e10 samples would take minutes; the refusal takes no time. (A bound,
    // generous for a loaded machine, against a hang, not a speed claim.)
    assert!(started.elapsed() < Duration::from_secs(5));
    assert_eq!(
        inst.last_error(),
        format!(
            "fmi2DoStep: communication step 1000000 s would run 1e10 samples of ts = {TS} s; \
             at most 1e8 samples per step are allowed"
        )
    );
    assert_eq!(MAX_SAMPLES_PER_STEP, 100_000_000);
    assert_eq!(inst.step(0.0, TS), ERROR, "a model error: Error state");
    // Restoring the state taken before leaves Error; the instance goes on as a fresh one.
    assert_eq!(inst.set_fmu_state(&saved), OK);
    let fresh = controller("fresh", dir.path(), 0.0, false);
    assert_eq!(
        fmu_loop(&inst, 0.0, 3.7 * TS)[..2000],
        fmu_loop(&fresh, 0.0, 3.7 * TS)[..2000]
    );
    // One sample beyond the bound is refused too; fmi2Reset recovers.
    let over = controller("over", dir.path(), 0.0, false);
    assert_eq!(
        over.step(0.0, (MAX_SAMPLES_PER_STEP + 1) as f64 * TS),
        ERROR
    );
    assert!(
        over.last_error().contains("1.00000001e8 samples"),
        "{}",
        over.last_error()
    );
    assert_eq!(over.reset(), OK);
    configure(&over);
    over.initialize(0.0);
    assert_eq!(over.step(0.0, 10.0 * TS), OK);
    assert_eq!(
        over.real_status(fmi2_testkit::Fmi2StatusKind::LAST_SUCCESSFUL_TIME),
        10.0 * TS
    );
}
