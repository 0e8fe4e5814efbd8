//! FMU states: get/set and serialize/deserialize reproduce the same outputs after
//! re-stepping from the saved point.

mod common;

use common::*;
use fmu_export::abi::*;

const PARAMS: &[(u32, f64)] = &[(VR_K, 2.0), (VR_T, 0.3), (VR_X0, 1.0), (VR_U, 0.5)];

/// Steps n times from t with step h; returns x after each step.
fn run(inst: &Instance, t0: f64, h: f64, n: u32) -> Vec<f64> {
    (0..n)
        .map(|i| {
            assert_eq!(
                inst.step(t0 + f64::from(i) * h, h),
                Fmi2Status::OK,
                "{:?}",
                inst.messages()
            );
            inst.get_real(VR_X)
        })
        .collect()
}

#[test]
fn get_and_set_fmu_state_round_trip() {
    let inst = initialized("state", 0.0, PARAMS);
    run(&inst, 0.0, 0.1, 3);
    let mut s: Fmi2FmuState = std::ptr::null_mut();
    assert_eq!(
        unsafe { (fmi().get_fmu_state)(inst.c, &mut s) },
        Fmi2Status::OK
    );
    assert!(!s.is_null());
    let first = run(&inst, 0.3, 0.1, 5);
    assert_eq!(unsafe { (fmi().set_fmu_state)(inst.c, s) }, Fmi2Status::OK);
    let mut last = 0.0;
    assert_eq!(
        unsafe { (fmi().get_real_status)(inst.c, Fmi2StatusKind::LAST_SUCCESSFUL_TIME, &mut last) },
        Fmi2Status::OK
    );
    assert!((last - 0.3).abs() < 1e-15, "time restored too: {last}");
    let again = run(&inst, 0.3, 0.1, 5);
    assert_eq!(first, again);

    // Overwriting an existing state in place, then freeing it.
    assert_eq!(
        unsafe { (fmi().get_fmu_state)(inst.c, &mut s) },
        Fmi2Status::OK
    );
    assert_eq!(
        unsafe { (fmi().free_fmu_state)(inst.c, &mut s) },
        Fmi2Status::OK
    );
    assert!(s.is_null());
}

#[test]
fn serialized_state_round_trips_into_another_instance() {
    let a = initialized("a", 0.0, PARAMS);
    run(&a, 0.0, 0.05, 4);
    let mut s: Fmi2FmuState = std::ptr::null_mut();
    assert_eq!(
        unsafe { (fmi().get_fmu_state)(a.c, &mut s) },
        Fmi2Status::OK
    );
    let mut size = 0;
    assert_eq!(
        unsafe { (fmi().serialized_size)(a.c, s, &mut size) },
        Fmi2Status::OK
    );
    assert!(size > 0);
    let mut bytes = vec![0 as Fmi2Byte; size];
    assert_eq!(
        unsafe { (fmi().serialize)(a.c, s, bytes.as_mut_ptr(), size) },
        Fmi2Status::OK
    );
    assert_eq!(
        unsafe { (fmi().serialize)(a.c, s, bytes.as_mut_ptr(), size - 1) },
        Fmi2Status::ERROR
    );
    assert!(a.last_error().contains("size is"), "{}", a.last_error());
    let expected = run(&a, 0.2, 0.05, 6);

    // A fresh instance with other parameters becomes the saved one.
    let b = initialized("b", 0.0, &[(VR_K, 9.0)]);
    let mut restored: Fmi2FmuState = std::ptr::null_mut();
    assert_eq!(
        unsafe { (fmi().deserialize)(b.c, bytes.as_ptr(), size, &mut restored) },
        Fmi2Status::OK
    );
    assert_eq!(
        unsafe { (fmi().set_fmu_state)(b.c, restored) },
        Fmi2Status::OK
    );
    assert_eq!(b.get_real(VR_K), 2.0);
    assert_eq!(run(&b, 0.2, 0.05, 6), expected);
    unsafe {
        (fmi().free_fmu_state)(b.c, &mut restored);
        (fmi().free_fmu_state)(a.c, &mut s);
    }
}

#[test]
fn garbage_bytes_do_not_deserialize() {
    let inst = initialized("garbage", 0.0, &[]);
    let junk = b"{\"not\":\"a state\"}".map(|b| b as Fmi2Byte);
    let mut s: Fmi2FmuState = std::ptr::null_mut();
    assert_eq!(
        unsafe { (fmi().deserialize)(inst.c, junk.as_ptr(), junk.len(), &mut s) },
        Fmi2Status::ERROR
    );
    assert!(
        inst.last_error()
            .contains("not a serialized state of this FMU"),
        "{}",
        inst.last_error()
    );
    assert!(s.is_null());
}

#[test]
fn restoring_a_state_leaves_the_error_state() {
    let inst = initialized("recover", 0.0, &[]);
    let mut s: Fmi2FmuState = std::ptr::null_mut();
    assert_eq!(
        unsafe { (fmi().get_fmu_state)(inst.c, &mut s) },
        Fmi2Status::OK
    );
    // Provoke a model failure: a Discard would not do; a panic moves to Error.
    let bad = initialized("recover-src", 0.0, &[(VR_K, PANIC_TRIGGER_GAIN)]);
    assert_eq!(bad.step(0.0, 0.1), Fmi2Status::ERROR);
    assert_eq!(unsafe { (fmi().set_fmu_state)(bad.c, s) }, Fmi2Status::OK);
    assert_eq!(bad.get_real(VR_K), 1.0);
    assert_eq!(bad.step(0.0, 0.1), Fmi2Status::OK, "{:?}", bad.messages());
    unsafe { (fmi().free_fmu_state)(inst.c, &mut s) };
}
