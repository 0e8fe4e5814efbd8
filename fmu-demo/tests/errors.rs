//! FirstOrder's test hooks: a panic in a hook is caught and logged, and a step that
//! overflows is discarded. The generic rejected calls are `tests/conformance.rs`.

mod common;

use common::*;
use fmu_export::abi::*;

#[test]
fn panic_in_a_hook_is_caught() {
    let inst = initialized("panic", 0.0, &[(VR_K, PANIC_TRIGGER_GAIN)]);
    assert_eq!(inst.step(0.0, 0.1), Fmi2Status::ERROR);
    assert_eq!(
        inst.last_error(),
        format!("fmi2DoStep: panic: test hook: k = {PANIC_TRIGGER_GAIN} makes do_step panic")
    );
    assert_eq!(
        inst.step(0.1, 0.1),
        Fmi2Status::ERROR,
        "the instance is in Error now"
    );
    assert_eq!(inst.get_real(VR_X), 0.0);
}

#[test]
fn overflowing_step_is_discarded() {
    let inst = initialized("discard", 0.0, &[(VR_K, 1e300), (VR_U, 1e300)]);
    assert_eq!(inst.step(0.0, 0.1), Fmi2Status::DISCARD);
    let msgs = inst.messages();
    let last = msgs.last().unwrap();
    assert_eq!(
        (last.status, last.category.as_str()),
        (Fmi2Status::DISCARD, "logStatusDiscard")
    );
    assert!(
        last.text.starts_with("fmi2DoStep: state overflows"),
        "{}",
        last.text
    );
    let mut terminated = FMI2_FALSE;
    assert_eq!(
        unsafe { (fmi().get_boolean_status)(inst.c, Fmi2StatusKind::TERMINATED, &mut terminated) },
        Fmi2Status::OK
    );
    assert_eq!(terminated, FMI2_TRUE);
    let mut last_time = f64::NAN;
    assert_eq!(
        unsafe {
            (fmi().get_real_status)(inst.c, Fmi2StatusKind::LAST_SUCCESSFUL_TIME, &mut last_time)
        },
        Fmi2Status::OK
    );
    assert_eq!(last_time, 0.0);
    assert_eq!(unsafe { (fmi().terminate)(inst.c) }, Fmi2Status::OK);
}

#[test]
fn restoring_a_state_leaves_the_error_state_of_a_panic() {
    let good = initialized("recover", 0.0, &[]);
    let saved = good.get_fmu_state();
    let bad = initialized("recover-src", 0.0, &[(VR_K, PANIC_TRIGGER_GAIN)]);
    assert_eq!(bad.step(0.0, 0.1), Fmi2Status::ERROR);
    assert_eq!(bad.step(0.0, 0.1), Fmi2Status::ERROR, "in Error");
    // The state pointer of another instance of the same FMU: the layer accepts it.
    assert_eq!(
        unsafe { (fmi().set_fmu_state)(bad.c, saved.s) },
        Fmi2Status::OK
    );
    assert_eq!(bad.get_real(VR_K), 1.0);
    assert_eq!(bad.step(0.0, 0.1), Fmi2Status::OK, "{:?}", bad.messages());
    assert_eq!(bad.get_real(VR_X), 0.0);
}
