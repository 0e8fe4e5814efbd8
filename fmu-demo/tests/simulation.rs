//! FirstOrder through the C API with exact expected values: a full run against the
//! closed-form solution, inputs between steps, the resources folder it was given, and its
//! logged event. The generic C contract is `tests/conformance.rs`.

mod common;

use common::*;
use fmu_export::abi::*;
use std::ffi::CStr;

#[test]
fn full_run_matches_the_exact_solution() {
    let (k, t_const, x0, u, h, start) = (2.0, 0.5, 0.25, 1.5, 0.01, 1.0);
    let inst = initialized(
        "run",
        start,
        &[(VR_K, k), (VR_T, t_const), (VR_X0, x0), (VR_U, u)],
    );
    assert_eq!(inst.get_real(VR_X), x0);
    let mut expected = x0;
    let mut t = start;
    for n in 0..100 {
        assert_eq!(
            inst.step(t, h),
            Fmi2Status::OK,
            "step {n}: {:?}",
            inst.messages()
        );
        expected = exact(expected, k, t_const, u, h);
        // fmpy-style communication points: start + n*h, not accumulated.
        t = start + f64::from(n + 1) * h;
        assert!((inst.get_real(VR_X) - expected).abs() <= 1e-15 * expected.abs().max(1.0));
    }
    // After 1 s = 2 T the state is k*u + (x0 - k*u) e^-2.
    let closed_form = k * u + (x0 - k * u) * (-2.0f64).exp();
    assert!(
        (inst.get_real(VR_X) - closed_form).abs() < 1e-12,
        "{} vs {closed_form}",
        inst.get_real(VR_X)
    );
    let mut last = 0.0;
    assert_eq!(
        unsafe { (fmi().get_real_status)(inst.c, Fmi2StatusKind::LAST_SUCCESSFUL_TIME, &mut last) },
        Fmi2Status::OK
    );
    assert!((last - 2.0).abs() < 1e-12);
    assert_eq!(unsafe { (fmi().terminate)(inst.c) }, Fmi2Status::OK);
    assert_eq!(
        inst.get_real(VR_X),
        expected,
        "outputs stay readable after terminate"
    );
    assert!(
        inst.messages().iter().all(|m| m.status == Fmi2Status::OK),
        "{:?}",
        inst.messages()
    );
}

#[test]
fn input_changes_between_steps_are_used() {
    let inst = initialized("inputs", 0.0, &[(VR_T, 2.0)]);
    let mut x = 0.0;
    for (n, u) in [1.0, -3.0, 0.5, 4.0].into_iter().enumerate() {
        assert_eq!(inst.set_real(&[(VR_U, u)]), Fmi2Status::OK);
        assert_eq!(inst.step(n as f64 * 0.1, 0.1), Fmi2Status::OK);
        x = exact(x, 1.0, 2.0, u, 0.1);
        assert_eq!(inst.get_real(VR_X), x);
    }
}

#[test]
fn resource_uri_is_percent_decoded() {
    let inst = initialized("res", 0.0, &[]);
    let mut p: Fmi2String = std::ptr::null();
    assert_eq!(
        unsafe { (fmi().get_string)(inst.c, &VR_RESOURCES, 1, &mut p) },
        Fmi2Status::OK
    );
    assert_eq!(
        unsafe { CStr::from_ptr(p) }.to_str().unwrap(),
        "/tmp/first order/resources"
    );

    let one_slash = try_instantiate("res2", &guid(), "file:/a/resources").unwrap();
    assert_eq!(
        unsafe { (fmi().enter_initialization_mode)(one_slash.c) },
        Fmi2Status::OK
    );
    assert_eq!(
        unsafe { (fmi().get_string)(one_slash.c, &VR_RESOURCES, 1, &mut p) },
        Fmi2Status::OK
    );
    assert_eq!(
        unsafe { CStr::from_ptr(p) }.to_str().unwrap(),
        "/a/resources"
    );
}

#[test]
fn debug_logging_enables_info_messages() {
    let inst = instance("logging");
    let cat = c"logEvents";
    let cats = [cat.as_ptr()];
    assert_eq!(
        unsafe { (fmi().set_debug_logging)(inst.c, FMI2_TRUE, 1, cats.as_ptr()) },
        Fmi2Status::OK
    );
    assert_eq!(inst.set_real(&[(VR_K, 2.5)]), Fmi2Status::OK);
    assert_eq!(
        unsafe { (fmi().enter_initialization_mode)(inst.c) },
        Fmi2Status::OK
    );
    assert_eq!(
        unsafe { (fmi().exit_initialization_mode)(inst.c) },
        Fmi2Status::OK
    );
    let msgs = inst.messages();
    assert_eq!(msgs.len(), 1, "{msgs:?}");
    assert_eq!(
        (
            msgs[0].status,
            msgs[0].category.as_str(),
            msgs[0].instance.as_str()
        ),
        (Fmi2Status::OK, "logEvents", "logging")
    );
    assert_eq!(msgs[0].text, "initialized: k=2.5 T=1 x0=0");
}
