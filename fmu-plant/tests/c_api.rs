//! ClmPlant through its exported C functions (the cdylib cargo built next to this test):
//! rejected calls with logged reasons and the state they leave, two instances in two
//! threads, FMU states, and bit-for-bit equality with the in-process plant.

use std::sync::OnceLock;

use fmi2_testkit::{Fmi, Fmi2Status, Instance};
use fmu_export::Model;
use fmu_plant::ClmPlant;
use pgnn_physics::params::{PlantParams, TS};
use pgnn_physics::plant::Plant;

const OK: Fmi2Status = Fmi2Status::OK;
const ERROR: Fmi2Status = Fmi2Status::ERROR;

fn guid() -> String {
    fmu_export::guid::<ClmPlant>()
}

fn fmi() -> &'static Fmi {
    static FMI: OnceLock<Fmi> = OnceLock::new();
    FMI.get_or_init(|| Fmi::load(&fmi2_testkit::cdylib("fmu_plant", "fmu-plant"), guid()).unwrap())
}

/// The value reference of a variable, from the table the description is generated from.
fn vr(name: &str) -> u32 {
    ClmPlant::INFO
        .variables
        .iter()
        .find(|v| v.name == name)
        .unwrap_or_else(|| panic!("no variable {name}"))
        .value_reference
}

fn initialized(name: &str) -> Instance<'static> {
    let inst = fmi().instantiate(name);
    inst.initialize(0.0);
    inst
}

/// A force sequence through stick, break-away, slip, reversals and coming to rest: 10 N
/// (below the static friction) at first, then a slow sine of 60 N with steps of +-15 N,
/// with pauses of zero force in which friction stops the mover.
fn force(k: usize) -> f64 {
    let t = k as f64 * TS;
    if k < 300 {
        10.0
    } else if k % 5000 >= 3500 {
        0.0
    } else {
        60.0 * (2.0 * std::f64::consts::PI * 1.5 * t).sin()
            + if (k / 700) % 2 == 0 { 15.0 } else { -15.0 }
    }
}

/// Steps `inst` from sample `k0` for `n` samples of `ts` with [`force`]; `(y, v)` after each
/// step, as bits.
fn run(inst: &Instance<'_>, k0: usize, n: usize) -> Vec<(u64, u64)> {
    let (u, y, v) = (vr("u"), vr("y"), vr("v"));
    (k0..k0 + n)
        .map(|k| {
            assert_eq!(inst.set_real(&[(u, force(k))]), OK);
            assert_eq!(inst.step(k as f64 * TS, TS), OK, "{:?}", inst.messages());
            let out = inst.get_reals(&[y, v]);
            (out[0].to_bits(), out[1].to_bits())
        })
        .collect()
}

/// The same sequence on the in-process plant.
fn run_in_process(plant: &mut Plant, k0: usize, n: usize) -> Vec<(u64, u64)> {
    (k0..k0 + n)
        .map(|k| {
            plant.step(force(k));
            let s = plant.state();
            (s.y.to_bits(), s.v.to_bits())
        })
        .collect()
}

/// After a rejected call the instance still gives exactly what a fresh one gives.
fn assert_behaves_like_fresh(inst: &Instance<'_>, k0: usize) {
    let fresh = initialized("fresh");
    if k0 > 0 {
        run(&fresh, 0, k0);
    }
    assert_eq!(run(inst, k0, 300), run(&fresh, k0, 300));
}

#[test]
fn nan_and_infinite_inputs_are_rejected_by_name() {
    let inst = initialized("nan");
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        assert_eq!(inst.set_real(&[(vr("u"), bad)]), ERROR);
        assert_eq!(
            inst.last_error(),
            format!("fmi2SetReal: variable \"u\": value {bad} is not finite")
        );
        // A parameter before initialization too.
        let fresh = fmi().instantiate("nan-param");
        assert_eq!(fresh.set_real(&[(vr("fc"), bad)]), ERROR);
        assert!(
            fresh.last_error().contains("variable \"fc\""),
            "{}",
            fresh.last_error()
        );
    }
    assert_eq!(inst.get_real(vr("u")), 0.0, "nothing was written");
    assert_behaves_like_fresh(&inst, 0);
}

#[test]
fn unknown_value_references_are_named() {
    let inst = initialized("unknown");
    assert_eq!(inst.set_real(&[(vr("u"), 1.0), (99, 1.0)]), ERROR);
    assert_eq!(
        inst.last_error(),
        "fmi2SetReal: unknown Real value reference 99"
    );
    assert_eq!(
        inst.get_real(vr("u")),
        0.0,
        "a rejected set writes none of its values"
    );
    assert_eq!(inst.try_get_real(3), Err(ERROR));
    assert_eq!(
        inst.last_error(),
        "fmi2GetReal: unknown Real value reference 3"
    );
    assert_eq!(inst.try_get_integer(1), Err(ERROR));
    assert_eq!(
        inst.last_error(),
        "fmi2GetInteger: unknown Integer value reference 1"
    );
    assert_eq!(inst.set_string(&[(0, "x")]), ERROR);
    assert_eq!(
        inst.last_error(),
        "fmi2SetString: unknown String value reference 0"
    );
    assert_eq!(inst.try_get_boolean(0), Err(ERROR));
    assert_eq!(
        inst.last_error(),
        "fmi2GetBoolean: unknown Boolean value reference 0"
    );
    assert_behaves_like_fresh(&inst, 0);
}

#[test]
fn fixed_parameters_cannot_be_set_after_initialization() {
    let inst = initialized("fixed");
    run(&inst, 0, 10);
    assert_eq!(inst.set_real(&[(vr("m"), 30.0)]), ERROR);
    assert_eq!(
        inst.last_error(),
        "fmi2SetReal: variable \"m\" is a fixed parameter and cannot be set after initialization"
    );
    assert_eq!(inst.set_integer(&[(vr("substeps"), 3)]), ERROR);
    assert!(
        inst.last_error()
            .contains("variable \"substeps\" is a fixed parameter"),
        "{}",
        inst.last_error()
    );
    assert_eq!(inst.get_real(vr("m")), 19.96);
    assert_eq!(inst.get_integer(vr("substeps")), 10);
    assert_behaves_like_fresh(&inst, 10);
}

#[test]
fn outputs_cannot_be_set() {
    let inst = fmi().instantiate("output");
    assert_eq!(inst.set_real(&[(vr("y"), 1.0)]), ERROR);
    assert_eq!(
        inst.last_error(),
        "fmi2SetReal: variable \"y\" has causality output and cannot be set"
    );
}

#[test]
fn do_step_before_initialization_is_rejected_and_the_instance_still_initializes() {
    let inst = fmi().instantiate("early");
    assert_eq!(inst.step(0.0, TS), ERROR);
    assert_eq!(
        inst.last_error(),
        "fmi2DoStep: illegal call sequence: not allowed in state Instantiated"
    );
    assert_eq!(inst.setup(0.0), OK);
    assert_eq!(inst.enter_initialization_mode(), OK);
    assert_eq!(inst.step(0.0, TS), ERROR);
    assert_eq!(
        inst.last_error(),
        "fmi2DoStep: illegal call sequence: not allowed in state InitializationMode"
    );
    assert_eq!(inst.exit_initialization_mode(), OK);
    assert_behaves_like_fresh(&inst, 0);
}

#[test]
fn zero_negative_and_non_finite_steps_are_rejected() {
    let inst = initialized("steps");
    run(&inst, 0, 5);
    for h in [0.0, -TS, f64::NAN, f64::INFINITY] {
        assert_eq!(inst.step(5.0 * TS, h), ERROR);
        assert_eq!(
            inst.last_error(),
            format!("fmi2DoStep: communicationStepSize must be > 0 and finite, is {h}")
        );
    }
    assert_behaves_like_fresh(&inst, 5);
}

#[test]
fn a_communication_point_that_skips_ahead_or_goes_back_is_rejected() {
    let inst = initialized("points");
    run(&inst, 0, 5);
    assert_eq!(inst.step(7.0 * TS, TS), ERROR);
    let e = inst.last_error();
    assert!(
        e.starts_with(
            "fmi2DoStep: currentCommunicationPoint 0.0007 skips ahead of the instance time 0.0005"
        ),
        "{e}"
    );
    assert_eq!(inst.step(4.0 * TS, TS), ERROR);
    assert!(
        inst.last_error()
            .contains("goes back from the instance time"),
        "{}",
        inst.last_error()
    );
    assert_behaves_like_fresh(&inst, 5);
}

#[test]
fn non_physical_parameters_are_refused_by_name() {
    // Below the declared min: refused at set, nothing written.
    let inst = fmi().instantiate("negative-mass");
    assert_eq!(inst.set_real(&[(vr("m"), -1.0)]), ERROR);
    assert_eq!(
        inst.last_error(),
        "fmi2SetReal: variable \"m\": value -1 is below min 0"
    );
    assert_eq!(inst.set_integer(&[(vr("substeps"), 0)]), ERROR);
    assert_eq!(
        inst.last_error(),
        "fmi2SetInteger: variable \"substeps\": value 0 is below min 1"
    );
    assert_eq!(inst.setup(0.0), OK);
    assert_eq!(inst.enter_initialization_mode(), OK);
    assert_eq!(inst.get_real(vr("m")), 19.96);
    assert_eq!(inst.exit_initialization_mode(), OK);
    assert_behaves_like_fresh(&inst, 0);

    // Within the declared bounds but non-physical: refused at exitInitializationMode (a
    // model error: Error state, fmi2Reset brings the instance back).
    for (name, value, reason) in [
        (
            "m",
            0.0,
            "invalid parameter `m` = 0: must be finite and > 0",
        ),
        (
            "vs",
            0.0,
            "invalid parameter `vs` = 0: must be finite and > 0",
        ),
        (
            "fs",
            1.0,
            "invalid parameter `fs` = 1: static friction must be >= the Coulomb friction fc",
        ),
        (
            "ts",
            0.0,
            "invalid parameter `ts` = 0: must be finite and > 0",
        ),
    ] {
        let inst = fmi().instantiate(name);
        assert_eq!(inst.set_real(&[(vr(name), value)]), OK);
        assert_eq!(inst.setup(0.0), OK);
        assert_eq!(inst.enter_initialization_mode(), OK);
        assert_eq!(inst.exit_initialization_mode(), ERROR);
        assert_eq!(
            inst.last_error(),
            format!("fmi2ExitInitializationMode: {reason}")
        );
        assert_eq!(inst.step(0.0, TS), ERROR);
        assert_eq!(
            inst.last_error(),
            "fmi2DoStep: illegal call sequence: not allowed in state Error"
        );
        assert_eq!(inst.get_real(vr(name)), value, "get is legal in Error");
        assert_eq!(inst.reset(), OK);
        assert_eq!(inst.setup(0.0), OK);
        assert_eq!(inst.enter_initialization_mode(), OK);
        assert_eq!(
            inst.get_real(vr("m")),
            19.96,
            "reset restores the start values"
        );
        assert_eq!(inst.exit_initialization_mode(), OK);
        assert_behaves_like_fresh(&inst, 0);
    }
}

#[test]
fn wrong_guid_returns_null_with_a_message() {
    let msgs = fmi()
        .try_instantiate("guid", "{00000000-0000-0000-0000-000000000000}", None)
        .unwrap_err();
    assert_eq!(msgs.len(), 1, "{msgs:?}");
    assert_eq!(msgs[0].status, ERROR);
    assert_eq!(
        msgs[0].text,
        format!(
            "fmi2Instantiate: GUID {{00000000-0000-0000-0000-000000000000}} does not match this FMU's GUID {}",
            guid()
        )
    );
    let controller_guid = fmu_export::guid::<fmu_controller::PgnnController>();
    let msgs = fmi()
        .try_instantiate("other", &controller_guid, None)
        .unwrap_err();
    assert!(msgs[0].text.contains("does not match"), "{msgs:?}");
    initialized("after-null");
}

#[test]
fn null_logger_or_null_callbacks_return_null() {
    let g = std::ffi::CString::new(guid()).unwrap();
    let no_logger = fmi2_testkit::Fmi2CallbackFunctions {
        logger: None,
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: std::ptr::null_mut(),
    };
    for functions in [&no_logger as *const _, std::ptr::null()] {
        // SAFETY: valid strings; the callbacks are NULL or a valid struct.
        let c = unsafe {
            (fmi().instantiate)(
                c"nolog".as_ptr(),
                fmi2_testkit::Fmi2Type::CO_SIMULATION,
                g.as_ptr(),
                std::ptr::null(),
                functions,
                0,
                0,
            )
        };
        assert!(c.is_null());
    }
}

#[test]
fn two_instances_in_two_threads_equal_one_alone() {
    let alone = run(&initialized("alone"), 0, 5000);
    let threads: Vec<_> = (0..2)
        .map(|i| std::thread::spawn(move || run(&initialized(&format!("thread-{i}")), 0, 5000)))
        .collect();
    for t in threads {
        assert_eq!(t.join().unwrap(), alone);
    }
}

#[test]
fn restoring_a_saved_state_reproduces_the_outputs_bit_for_bit() {
    let inst = initialized("state");
    run(&inst, 0, 1234);
    let saved = inst.get_fmu_state();
    let first = run(&inst, 1234, 2000);
    assert_eq!(inst.set_fmu_state(&saved), OK);
    assert!(
        (inst.real_status(fmi2_testkit::Fmi2StatusKind::LAST_SUCCESSFUL_TIME) - 1234.0 * TS).abs()
            < 1e-15
    );
    assert_eq!(run(&inst, 1234, 2000), first);

    // Serialized, and restored into another instance with other parameters.
    let bytes = inst.serialize(&saved).unwrap();
    let other = fmi().instantiate("other");
    assert_eq!(other.set_real(&[(vr("m"), 5.0), (vr("y0"), 0.3)]), OK);
    other.initialize(0.0);
    run(&other, 0, 10);
    let restored = other.deserialize(&bytes).unwrap();
    assert_eq!(other.set_fmu_state(&restored), OK);
    assert_eq!(other.get_real(vr("m")), 19.96);
    assert_eq!(run(&other, 1234, 2000), first);

    // Bytes of another FMU are refused with the reason.
    let junk = br#"{"guid":"{x}","time":0.0}"#;
    assert_eq!(other.deserialize(junk).unwrap_err(), ERROR);
    assert!(
        other
            .last_error()
            .starts_with("fmi2DeSerializeFMUstate: not a serialized state of this FMU"),
        "{}",
        other.last_error()
    );
}

#[test]
fn stepping_through_the_c_api_equals_the_in_process_plant_bit_for_bit() {
    let mut plant = Plant::nominal(PlantParams::default()).unwrap();
    let expected = run_in_process(&mut plant, 0, 20_000);
    assert_eq!(run(&initialized("equal"), 0, 20_000), expected);
    assert!(
        expected.iter().any(|&(_, v)| v == 0.0f64.to_bits()),
        "the sequence sticks"
    );
    assert!(
        expected.iter().any(|&(_, v)| f64::from_bits(v) < 0.0)
            && expected.iter().any(|&(_, v)| f64::from_bits(v) > 0.0)
    );

    // A longer communication step is the in-process `advance` over it.
    let inst = initialized("long");
    let mut plant = Plant::nominal(PlantParams::default()).unwrap();
    let h = 10.0 * TS;
    for n in 0..500 {
        let u = force(10 * n);
        assert_eq!(inst.set_real(&[(vr("u"), u)]), OK);
        assert_eq!(inst.step(n as f64 * h, h), OK);
        plant.advance(u, h);
        assert_eq!(
            inst.get_real(vr("y")).to_bits(),
            plant.state().y.to_bits(),
            "step {n}"
        );
        assert_eq!(
            inst.get_real(vr("v")).to_bits(),
            plant.state().v.to_bits(),
            "step {n}"
        );
    }
}
