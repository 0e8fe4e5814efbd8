//! The feedback parameters `fb_gain` and `fb_bandwidth` of PgnnController through its
//! exported C functions: with them set, the FMU equals the in-process loop (and the
//! in-process identification experiment) with the same settings bit for bit; invalid
//! values are refused by name.

use std::path::Path;

use fmi2_testkit::{Fmi2Status, Instance, file_uri};
use fmu_controller::PgnnController;
use pgnn_models::FeedforwardModel;
use pgnn_physics::closed_loop::{ClosedLoop, Reference};
use pgnn_physics::feedback::{FeedbackController, FeedbackSettings};
use pgnn_physics::feedforward::MassFeedforward;
use pgnn_physics::identification::{ExperimentConfig, run_experiment};
use pgnn_physics::params::{PlantParams, TS};
use pgnn_physics::plant::Plant;
use pgnn_physics::trajectory::{BackAndForth, Preset};
use tempfile::TempDir;

mod common;
use common::{fmi, items, vr};

const OK: Fmi2Status = Fmi2Status::OK;
const ERROR: Fmi2Status = Fmi2Status::ERROR;

/// The 8 kg mover the settings are tuned for (the rest of the plant as the default).
const LIGHT: f64 = 8.0;

fn light_plant() -> Plant {
    Plant::nominal(PlantParams {
        mass: LIGHT,
        ..PlantParams::default()
    })
    .unwrap()
}

fn heavy_plant() -> Plant {
    Plant::nominal(PlantParams::default()).unwrap()
}

/// A resources folder holding a mass feedforward for the light mover as `mass.json`.
fn resources() -> TempDir {
    let dir = tempfile::tempdir().unwrap();
    let model = FeedforwardModel::Mass(MassFeedforward { m: LIGHT, ts: TS });
    std::fs::write(dir.path().join("mass.json"), model.to_json()).unwrap();
    dir
}

/// One sample's signals as bits: u, u_ff, u_fb, r, e, dither, and the plant's y.
type Sample = [u64; 7];

fn bits(v: [f64; 7]) -> Sample {
    v.map(f64::to_bits)
}

/// An instance with `strings` and `reals` set before initialization.
fn configured(
    name: &str,
    dir: &Path,
    enumerations: &[(&str, &str)],
    reals: &[(&str, f64)],
) -> Instance<'static> {
    let inst = fmi().instantiate_in(name, &file_uri(dir));
    assert_eq!(
        inst.set_integer(&items(enumerations)),
        OK,
        "{enumerations:?}"
    );
    for (k, v) in reals {
        assert_eq!(
            inst.set_real(&[(vr(k), *v)]),
            OK,
            "{k}: {:?}",
            inst.messages()
        );
    }
    inst
}

/// The controller instance against `plant` for `n` samples.
fn fmu_loop(inst: &Instance<'_>, plant: &mut Plant, n: usize) -> Vec<Sample> {
    let outs = ["u", "u_ff", "u_fb", "r", "e", "dither"].map(vr);
    (0..n)
        .map(|k| {
            let y = plant.y();
            assert_eq!(inst.set_real(&[(vr("y"), y)]), OK);
            let o = inst.get_reals(&outs);
            assert_eq!(
                inst.step(k as f64 * TS, TS),
                OK,
                "k = {k}: {:?}",
                inst.messages()
            );
            plant.step(o[0]);
            bits([o[0], o[1], o[2], o[3], o[4], o[5], y])
        })
        .collect()
}

fn settings_reals(s: &FeedbackSettings) -> [(&'static str, f64); 2] {
    [("fb_gain", s.gain), ("fb_bandwidth", s.bandwidth)]
}

/// The in-process loop: the same plant, feedforward and feedback settings.
fn in_process(
    plant: Plant,
    s: &FeedbackSettings,
    model: FeedforwardModel,
    n: usize,
) -> Vec<Sample> {
    let reference = Reference::cycles(BackAndForth::preset(Preset::Nominal, TS), 1);
    let feedback = FeedbackController::new(s, TS).unwrap();
    let mut lp = ClosedLoop::new(plant, feedback, model, reference).with_force_limit(1e6);
    (0..n)
        .map(|_| {
            let s = lp.step();
            bits([s.u, s.u_ff, s.u_fb, s.r, s.e, s.dither, s.y])
        })
        .collect()
}

fn max_abs_error(samples: &[Sample]) -> f64 {
    samples
        .iter()
        .map(|s| f64::from_bits(s[4]).abs())
        .fold(0.0, f64::max)
}

#[test]
fn the_fmu_with_feedback_settings_equals_the_in_process_loop_bit_for_bit() {
    let dir = resources();
    let n = 39_340 + 500;
    let light = FeedbackSettings::for_mass(LIGHT, 5.0).unwrap();
    let cases = [
        // The light mover with its gain and its mass feedforward.
        (
            light,
            "mass",
            FeedforwardModel::Mass(MassFeedforward { m: LIGHT, ts: TS }),
            light_plant as fn() -> Plant,
        ),
        // A stiffer, faster loop on the paper's mover, feedback only.
        (
            FeedbackSettings {
                gain: 2.5e4,
                bandwidth: 12.5,
            },
            "none",
            FeedforwardModel::None,
            heavy_plant,
        ),
    ];
    for (i, (s, kind, model, plant)) in cases.into_iter().enumerate() {
        let inst = configured(
            &format!("settings-{i}"),
            dir.path(),
            &[("feedforward", kind)],
            &settings_reals(&s),
        );
        inst.initialize(0.0);
        assert_eq!(inst.get_real(vr("fb_gain")), s.gain);
        assert_eq!(inst.get_real(vr("fb_bandwidth")), s.bandwidth);
        let got = fmu_loop(&inst, &mut plant(), n);
        let expected = in_process(plant(), &s, model.clone(), n);
        for (k, (g, e)) in got.iter().zip(&expected).enumerate() {
            assert_eq!(g, e, "case {i}, sample {k}");
        }
        // The settings take effect: the default controller gives another loop.
        let default = in_process(plant(), &FeedbackSettings::PAPER, model, n);
        assert_ne!(got, default, "case {i}");
        // Friction is not compensated here: errors of millimetres (about fc / K).
        let (e_set, e_default) = (max_abs_error(&got), max_abs_error(&default));
        assert!(
            e_set < 1e-2 && e_default < 1e-2,
            "case {i}: {e_set} {e_default}"
        );
        assert_ne!(e_set, e_default);
    }
}

#[test]
fn the_fmu_identification_run_equals_the_in_process_experiment_with_the_same_settings() {
    let dir = resources();
    let settings = FeedbackSettings::for_mass(LIGHT, 5.0).unwrap();
    let params = PlantParams {
        mass: LIGHT,
        ..PlantParams::default()
    };
    let seed = 11;
    let config = ExperimentConfig {
        feedback: settings,
        ..ExperimentConfig::paper(seed)
    };
    let data = run_experiment(&params, &config).unwrap();
    let inst = configured(
        "identification",
        dir.path(),
        &[("feedforward", "none")],
        &[
            settings_reals(&settings).as_slice(),
            &[("dither_std", 80.0), ("dither_hold", 0.01)],
        ]
        .concat(),
    );
    assert_eq!(
        inst.set_integer(&[(vr("cycles"), 4), (vr("dither_seed"), seed as i32)]),
        OK
    );
    inst.initialize(0.0);
    let got = fmu_loop(&inst, &mut light_plant(), data.u.len());
    assert_eq!(got.len(), 4 * 39_340);
    for (k, s) in got.iter().enumerate() {
        assert_eq!(s[0], data.u[k].to_bits(), "u at sample {k}");
        assert_eq!(s[6], data.y[k].to_bits(), "y at sample {k}");
    }
    // The paper's feedback gives other data on this mover.
    let paper = run_experiment(&params, &ExperimentConfig::paper(seed)).unwrap();
    assert_ne!(paper.u, data.u);
}

/// Initialization fails with `reason`, and the instance recovers by fmi2Reset.
fn assert_init_fails(inst: &Instance<'_>, reason: &str) {
    assert_eq!(inst.setup(0.0), OK);
    assert_eq!(inst.enter_initialization_mode(), OK);
    assert_eq!(inst.exit_initialization_mode(), ERROR);
    let e = inst.last_error();
    assert!(
        e.starts_with("fmi2ExitInitializationMode: ") && e.contains(reason),
        "{e}\nexpected: {reason}"
    );
    assert_eq!(inst.reset(), OK);
}

#[test]
fn invalid_feedback_settings_are_refused_by_name() {
    let dir = resources();
    let inst = configured("bad", dir.path(), &[("feedforward", "none")], &[]);
    // Not finite: refused at the set, nothing written.
    for bad in [f64::NAN, f64::INFINITY] {
        for name in ["fb_gain", "fb_bandwidth"] {
            assert_eq!(inst.set_real(&[(vr(name), bad)]), ERROR);
            let e = inst.last_error();
            assert!(
                e.starts_with(&format!("fmi2SetReal: variable \"{name}\"")),
                "{e}"
            );
        }
    }
    // Zero or negative: no min is declared (the bound is strict), so refused at
    // initialization, by name.
    assert_eq!(inst.set_real(&[(vr("fb_gain"), -1.0)]), OK);
    assert_init_fails(
        &inst,
        "invalid parameter `fb_gain` = -1: must be finite and > 0",
    );
    assert_eq!(inst.set_real(&[(vr("fb_gain"), 0.0)]), OK);
    assert_init_fails(
        &inst,
        "invalid parameter `fb_gain` = 0: must be finite and > 0",
    );
    assert_eq!(inst.set_real(&[(vr("fb_bandwidth"), 0.0)]), OK);
    assert_init_fails(
        &inst,
        "invalid parameter `fb_bandwidth` = 0: must be finite and > 0",
    );
    // Too fast for the sample time: the limit is named.
    assert_eq!(inst.set_real(&[(vr("fb_bandwidth"), 100.0)]), OK);
    assert_init_fails(
        &inst,
        "invalid parameter `fb_bandwidth` = 100: must be at most 83.33 Hz for ts = 0.0001 s",
    );
    assert_eq!(
        inst.set_real(&[(vr("fb_bandwidth"), 10.0), (vr("ts"), 1e-3)]),
        OK
    );
    assert_init_fails(&inst, "must be at most 8.333 Hz for ts = 0.001 s");
    // fmi2Reset restored the start values (feedforward "default" too, whose file this
    // resources folder lacks: the feedback is checked first); the instance initializes.
    assert_eq!(inst.set_integer(&items(&[("feedforward", "none")])), OK);
    inst.initialize(0.0);
    assert_eq!(inst.get_real(vr("fb_gain")), 6600.0);
    assert_eq!(inst.get_real(vr("fb_bandwidth")), 5.0);
    // Fixed parameters: not settable once running.
    assert_eq!(inst.set_real(&[(vr("fb_gain"), 1e4)]), ERROR);
    assert!(
        inst.last_error()
            .contains("variable \"fb_gain\" is a fixed parameter")
    );
}

#[test]
fn the_model_description_declares_the_feedback_parameters_after_the_old_ones() {
    let xml = fmu_export::model_description_xml::<PgnnController>();
    for (name, start, unit) in [("fb_gain", "6600", "N/m"), ("fb_bandwidth", "5", "Hz")] {
        let at = xml
            .find(&format!("name=\"{name}\""))
            .unwrap_or_else(|| panic!("{name}"));
        let var = &xml[at..at + xml[at..].find("</ScalarVariable>").unwrap()];
        assert!(var.contains("causality=\"parameter\""), "{var}");
        assert!(var.contains("variability=\"fixed\""), "{var}");
        assert!(var.contains(&format!("start=\"{start}\"")), "{var}");
        assert!(var.contains(&format!("unit=\"{unit}\"")), "{var}");
        // Strictly positive: a min of 0 would be a value the controller refuses.
        assert!(!var.contains("min="), "{var}");
        assert!(var.contains("description=\""), "{var}");
    }
    // Appended: the old value references are unchanged.
    assert_eq!(
        (vr("ts"), vr("force_limit"), vr("y"), vr("u")),
        (18, 17, 0, 2)
    );
    assert_eq!((vr("fb_gain"), vr("fb_bandwidth")), (19, 20));
}
