//! ClmPlant through its exported C functions, what is specific to this model: stepping
//! equals the in-process plant bit for bit, and parameters within their declared bounds
//! that are not physical are refused at initialization, naming the parameter. The generic
//! C contract (rejected calls, threads, FMU states, ...) is `tests/conformance.rs`.

mod common;

use common::{fmi, force, vr};
use fmi2_testkit::{Fmi2Status, Instance};
use pgnn_physics::params::{PlantParams, TS};
use pgnn_physics::plant::Plant;

const OK: Fmi2Status = Fmi2Status::OK;
const ERROR: Fmi2Status = Fmi2Status::ERROR;

fn initialized(name: &str) -> Instance<'static> {
    let inst = fmi().instantiate(name);
    inst.initialize(0.0);
    inst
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

/// After a refused initialization and fmi2Reset the instance gives exactly what a fresh
/// one gives, through the break-away at sample 300.
fn assert_behaves_like_fresh(inst: &Instance<'_>) {
    assert_eq!(run(inst, 0, 1000), run(&initialized("fresh"), 0, 1000));
}

#[test]
fn non_physical_parameters_are_refused_by_name() {
    // Within the declared bounds (the suite checks those) but non-physical: refused at
    // exitInitializationMode, a model error from which fmi2Reset brings the instance back.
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
        assert_eq!(inst.reset(), OK);
        inst.initialize(0.0);
        assert_behaves_like_fresh(&inst);
    }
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
