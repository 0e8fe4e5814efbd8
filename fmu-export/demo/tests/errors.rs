//! Every rejected call returns fmi2Error (or NULL) and logs a message saying why.

mod common;

use common::*;
use fmu_export::abi::*;

#[test]
fn nan_and_infinite_inputs_are_rejected_by_name() {
    let inst = initialized("nan", 0.0, &[]);
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        assert_eq!(inst.set_real(&[(VR_U, bad)]), Fmi2Status::ERROR);
        let e = inst.last_error();
        assert!(
            e.starts_with("fmi2SetReal: variable \"u\": value") && e.ends_with("is not finite"),
            "{e}"
        );
    }
    // Rejected before anything was written, and the instance stays usable.
    assert_eq!(inst.get_real(VR_U), 0.0);
    assert_eq!(inst.set_real(&[(VR_U, 2.0)]), Fmi2Status::OK);
    assert_eq!(inst.step(0.0, 0.1), Fmi2Status::OK);
}

#[test]
fn a_rejected_set_writes_none_of_its_values() {
    let inst = instance("atomic");
    assert_eq!(
        inst.set_real(&[(VR_K, 5.0), (VR_T, f64::NAN)]),
        Fmi2Status::ERROR
    );
    assert!(
        inst.last_error().contains("variable \"T\""),
        "{}",
        inst.last_error()
    );
    assert_eq!(
        unsafe { (fmi().enter_initialization_mode)(inst.c) },
        Fmi2Status::OK
    );
    assert_eq!(inst.get_real(VR_K), 1.0);
}

#[test]
fn nan_parameter_is_rejected() {
    let inst = instance("nanparam");
    assert_eq!(inst.set_real(&[(VR_T, f64::NAN)]), Fmi2Status::ERROR);
    assert!(
        inst.last_error()
            .contains("variable \"T\": value NaN is not finite"),
        "{}",
        inst.last_error()
    );
}

#[test]
fn unknown_value_references_are_named() {
    let inst = initialized("unknown", 0.0, &[]);
    assert_eq!(inst.set_real(&[(99, 1.0)]), Fmi2Status::ERROR);
    assert_eq!(
        inst.last_error(),
        "fmi2SetReal: unknown Real value reference 99"
    );
    let mut v = 0.0;
    assert_eq!(
        unsafe { (fmi().get_real)(inst.c, &42, 1, &mut v) },
        Fmi2Status::ERROR
    );
    assert_eq!(
        inst.last_error(),
        "fmi2GetReal: unknown Real value reference 42"
    );
    let mut i = 0;
    assert_eq!(
        unsafe { (fmi().get_integer)(inst.c, &0, 1, &mut i) },
        Fmi2Status::ERROR
    );
    assert_eq!(
        inst.last_error(),
        "fmi2GetInteger: unknown Integer value reference 0"
    );
    let b = FMI2_TRUE;
    assert_eq!(
        unsafe { (fmi().set_boolean)(inst.c, &0, 1, &b) },
        Fmi2Status::ERROR
    );
    assert_eq!(
        inst.last_error(),
        "fmi2SetBoolean: unknown Boolean value reference 0"
    );
}

#[test]
fn fixed_parameter_after_initialization_is_rejected() {
    let inst = initialized("fixed", 0.0, &[]);
    assert_eq!(inst.set_real(&[(VR_K, 3.0)]), Fmi2Status::ERROR);
    assert_eq!(
        inst.last_error(),
        "fmi2SetReal: variable \"k\" is a fixed parameter and cannot be set after initialization"
    );
    assert_eq!(inst.get_real(VR_K), 1.0);
    assert_eq!(inst.step(0.0, 0.1), Fmi2Status::OK, "still usable");
}

#[test]
fn outputs_cannot_be_set() {
    let inst = instance("output");
    assert_eq!(inst.set_real(&[(VR_X, 3.0)]), Fmi2Status::ERROR);
    assert_eq!(
        inst.last_error(),
        "fmi2SetReal: variable \"x\" has causality output and cannot be set"
    );
}

#[test]
fn null_arrays_with_nvr_above_zero_are_rejected() {
    let inst = initialized("null", 0.0, &[]);
    let mut v = 0.0;
    assert_eq!(
        unsafe { (fmi().get_real)(inst.c, std::ptr::null(), 1, &mut v) },
        Fmi2Status::ERROR
    );
    assert!(inst.last_error().contains("NULL"), "{}", inst.last_error());
    assert_eq!(
        unsafe { (fmi().set_real)(inst.c, &VR_U, 1, std::ptr::null()) },
        Fmi2Status::ERROR
    );
    assert!(inst.last_error().contains("NULL"));
    assert_eq!(
        unsafe { (fmi().get_real)(inst.c, std::ptr::null(), 0, std::ptr::null_mut()) },
        Fmi2Status::OK
    );
}

#[test]
fn do_step_before_initialization_is_an_illegal_call() {
    let inst = instance("early");
    assert_eq!(inst.step(0.0, 0.1), Fmi2Status::ERROR);
    assert_eq!(
        inst.last_error(),
        "fmi2DoStep: illegal call sequence: not allowed in state Instantiated"
    );
}

#[test]
fn zero_negative_and_nan_steps_are_rejected() {
    let inst = initialized("steps", 0.0, &[]);
    for h in [0.0, -0.1, f64::NAN] {
        assert_eq!(inst.step(0.0, h), Fmi2Status::ERROR);
        assert!(
            inst.last_error()
                .starts_with("fmi2DoStep: communicationStepSize must be > 0"),
            "{}",
            inst.last_error()
        );
    }
    assert_eq!(
        inst.step(0.0, 0.1),
        Fmi2Status::OK,
        "rejected steps leave the instance usable"
    );
}

#[test]
fn communication_points_must_follow_on() {
    let inst = initialized("points", 0.0, &[]);
    assert_eq!(inst.step(0.0, 0.1), Fmi2Status::OK);
    assert_eq!(inst.step(0.2, 0.1), Fmi2Status::ERROR);
    assert!(
        inst.last_error()
            .contains("0.2 skips ahead of the instance time 0.1"),
        "{}",
        inst.last_error()
    );
    assert_eq!(inst.step(0.0, 0.1), Fmi2Status::ERROR);
    assert!(
        inst.last_error()
            .contains("goes back from the instance time 0.1"),
        "{}",
        inst.last_error()
    );
}

#[test]
fn last_bit_differences_in_communication_points_are_accepted() {
    // fmpy passes t = start + n*h and h' = start + (n+1)*h - t; 0.1 steps accumulate
    // rounding that differs from t_prev + h_prev in the last bits.
    let inst = initialized("fmpy", 0.0, &[]);
    let h = 0.1;
    for n in 0..50 {
        let t = f64::from(n) * h;
        let next = f64::from(n + 1) * h;
        let t_bumped = if n % 2 == 0 {
            t
        } else {
            f64::from_bits(t.to_bits() + 1)
        };
        assert_eq!(
            inst.step(t_bumped, next - t_bumped),
            Fmi2Status::OK,
            "n={n}: {:?}",
            inst.messages()
        );
    }
}

#[test]
fn wrong_guid_returns_null_with_a_message() {
    let msgs = try_instantiate(
        "guid",
        "{00000000-0000-0000-0000-000000000000}",
        &resources_uri(),
    )
    .err()
    .unwrap();
    assert_eq!(msgs.len(), 1);
    assert_eq!(msgs[0].status, Fmi2Status::ERROR);
    assert!(
        msgs[0].text.starts_with(
            "fmi2Instantiate: GUID {00000000-0000-0000-0000-000000000000} does not match"
        ),
        "{}",
        msgs[0].text
    );
    assert!(msgs[0].text.contains(&guid()));
}

#[test]
fn null_logger_or_functions_returns_null() {
    let name = c"nolog";
    let g = std::ffi::CString::new(guid()).unwrap();
    let functions = Fmi2CallbackFunctions {
        logger: None,
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: std::ptr::null_mut(),
    };
    let c = unsafe {
        (fmi().instantiate)(
            name.as_ptr(),
            Fmi2Type::CO_SIMULATION,
            g.as_ptr(),
            std::ptr::null(),
            &functions,
            0,
            0,
        )
    };
    assert!(c.is_null());
    let c = unsafe {
        (fmi().instantiate)(
            name.as_ptr(),
            Fmi2Type::CO_SIMULATION,
            g.as_ptr(),
            std::ptr::null(),
            std::ptr::null(),
            0,
            0,
        )
    };
    assert!(c.is_null());
}

#[test]
fn model_exchange_is_refused() {
    let messages = std::sync::Mutex::new(Vec::new());
    let functions = callbacks(&messages);
    let g = std::ffi::CString::new(guid()).unwrap();
    let c = unsafe {
        (fmi().instantiate)(
            c"me".as_ptr(),
            Fmi2Type::MODEL_EXCHANGE,
            g.as_ptr(),
            std::ptr::null(),
            &*functions,
            0,
            0,
        )
    };
    assert!(c.is_null());
    let msgs = messages.lock().unwrap();
    assert_eq!(
        msgs[0].text,
        "fmi2Instantiate: fmuType 0 is not fmi2CoSimulation (1)"
    );
}

#[test]
fn failing_exit_initialization_moves_to_error_state() {
    let inst = instance("badT");
    assert_eq!(inst.set_real(&[(VR_T, 0.0)]), Fmi2Status::OK);
    assert_eq!(
        unsafe { (fmi().enter_initialization_mode)(inst.c) },
        Fmi2Status::OK
    );
    assert_eq!(
        unsafe { (fmi().exit_initialization_mode)(inst.c) },
        Fmi2Status::ERROR
    );
    assert_eq!(
        inst.last_error(),
        "fmi2ExitInitializationMode: time constant T must be > 0, is 0"
    );
    assert_eq!(inst.step(0.0, 0.1), Fmi2Status::ERROR);
    assert_eq!(
        inst.last_error(),
        "fmi2DoStep: illegal call sequence: not allowed in state Error"
    );
    assert_eq!(inst.get_real(VR_T), 0.0, "get is still allowed in Error");
    assert_eq!(
        unsafe { (fmi().reset)(inst.c) },
        Fmi2Status::OK,
        "reset leaves Error"
    );
}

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
fn unsupported_functions_return_error_with_reason() {
    let inst = initialized("unsupported", 0.0, &[]);
    let mut dv = 0.0;
    let status =
        unsafe { (fmi().get_directional_derivative)(inst.c, &VR_X, 1, &VR_U, 1, &1.0, &mut dv) };
    assert_eq!(status, Fmi2Status::ERROR);
    assert!(
        inst.last_error().contains("providesDirectionalDerivative"),
        "{}",
        inst.last_error()
    );
    assert_eq!(unsafe { (fmi().cancel_step)(inst.c) }, Fmi2Status::ERROR);
    assert!(inst.last_error().contains("no step is pending"));
    assert_eq!(
        inst.step(0.0, 0.1),
        Fmi2Status::OK,
        "declined calls leave the instance usable"
    );
}

#[test]
fn percent_signs_are_escaped_for_the_printf_logger() {
    let messages = std::sync::Mutex::new(Vec::new());
    let functions = callbacks(&messages);
    let g = std::ffi::CString::new("100%s{x}").unwrap();
    let c = unsafe {
        (fmi().instantiate)(
            c"pct".as_ptr(),
            Fmi2Type::CO_SIMULATION,
            g.as_ptr(),
            std::ptr::null(),
            &*functions,
            0,
            0,
        )
    };
    assert!(c.is_null());
    let msgs = messages.lock().unwrap();
    assert!(
        msgs[0].raw.contains("GUID 100%%s{x} does not match"),
        "{}",
        msgs[0].raw
    );
    assert!(msgs[0].text.contains("GUID 100%s{x} does not match"));
}
