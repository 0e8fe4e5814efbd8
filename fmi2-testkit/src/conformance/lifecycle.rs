//! The call-state machine: what is refused in which state, how a model error at
//! initialization moves to Error and `fmi2Reset` brings the instance back, termination,
//! the status queries and the debug-logging filter.

use fmu_export::STANDARD_CATEGORIES;

use super::{Subject, assert_error};
use crate::{Fmi2Status, Fmi2StatusKind};

/// The message of a call refused in `state`.
fn illegal(function: &str, state: &str) -> String {
    format!("{function}: illegal call sequence: not allowed in state {state}")
}

pub fn do_step_before_initialization_is_rejected_and_the_instance_still_initializes(s: &Subject) {
    let inst = s.instance("early");
    assert_eq!(inst.step(0.0, s.step), Fmi2Status::ERROR);
    assert_error(&inst, &illegal("fmi2DoStep", "Instantiated"));
    assert_eq!(inst.setup(0.0), Fmi2Status::OK);
    assert_eq!(inst.enter_initialization_mode(), Fmi2Status::OK);
    assert_eq!(inst.step(0.0, s.step), Fmi2Status::ERROR);
    assert_error(&inst, &illegal("fmi2DoStep", "InitializationMode"));
    assert_eq!(inst.exit_initialization_mode(), Fmi2Status::OK);
    s.assert_behaves_like_fresh(&inst, 0);
}

pub fn illegal_call_sequences_are_rejected_and_change_nothing(s: &Subject) {
    let inst = s.instance("sequence");
    let output = s.real_outputs()[0];
    assert_eq!(inst.exit_initialization_mode(), Fmi2Status::ERROR);
    assert_error(
        &inst,
        &illegal("fmi2ExitInitializationMode", "Instantiated"),
    );
    assert_eq!(inst.terminate(), Fmi2Status::ERROR);
    assert_error(&inst, &illegal("fmi2Terminate", "Instantiated"));
    assert_eq!(inst.try_get_real(output), Err(Fmi2Status::ERROR));
    assert_error(&inst, &illegal("fmi2GetReal", "Instantiated"));
    assert_eq!(inst.setup(0.0), Fmi2Status::OK);
    assert_eq!(inst.enter_initialization_mode(), Fmi2Status::OK);
    assert_eq!(inst.setup(0.0), Fmi2Status::ERROR);
    assert_error(&inst, &illegal("fmi2SetupExperiment", "InitializationMode"));
    assert_eq!(inst.enter_initialization_mode(), Fmi2Status::ERROR);
    assert_error(
        &inst,
        &illegal("fmi2EnterInitializationMode", "InitializationMode"),
    );
    assert_eq!(inst.terminate(), Fmi2Status::ERROR);
    assert_error(&inst, &illegal("fmi2Terminate", "InitializationMode"));
    assert_eq!(inst.exit_initialization_mode(), Fmi2Status::OK);
    assert_eq!(inst.exit_initialization_mode(), Fmi2Status::ERROR);
    assert_error(
        &inst,
        &illegal("fmi2ExitInitializationMode", "StepComplete"),
    );
    assert_eq!(inst.enter_initialization_mode(), Fmi2Status::ERROR);
    assert_error(
        &inst,
        &illegal("fmi2EnterInitializationMode", "StepComplete"),
    );
    s.assert_behaves_like_fresh(&inst, 0);
}

pub fn a_model_error_at_initialization_moves_to_error_and_reset_recovers(s: &Subject) {
    let refusal = &s.refused_at_init;
    let v = s.var(refusal.name);
    let inst = s.instance("refused");
    assert_eq!(
        s.set(&inst, v, &refusal.value),
        Fmi2Status::OK,
        "{:?}",
        inst.messages()
    );
    assert_eq!(inst.setup(0.0), Fmi2Status::OK);
    assert_eq!(inst.enter_initialization_mode(), Fmi2Status::OK);
    assert_eq!(inst.exit_initialization_mode(), Fmi2Status::ERROR);
    assert_error(
        &inst,
        &format!("fmi2ExitInitializationMode: {}", refusal.reason),
    );
    // Error: no stepping, no setting, no terminating; getting stays legal.
    assert_eq!(inst.step(0.0, s.step), Fmi2Status::ERROR);
    assert_error(&inst, &illegal("fmi2DoStep", "Error"));
    let input = s.real_inputs()[0];
    assert_eq!(
        inst.set_real(&[(input.value_reference, 0.0)]),
        Fmi2Status::ERROR
    );
    assert_error(&inst, &illegal("fmi2SetReal", "Error"));
    assert_eq!(inst.terminate(), Fmi2Status::ERROR);
    assert_error(&inst, &illegal("fmi2Terminate", "Error"));
    s.assert_reads(&inst, v, &refusal.value, "in Error");
    // fmi2Reset: back to Instantiated with the start values.
    assert_eq!(inst.reset(), Fmi2Status::OK);
    assert_eq!(inst.setup(0.0), Fmi2Status::OK);
    assert_eq!(inst.enter_initialization_mode(), Fmi2Status::OK);
    s.assert_start_values(&inst, "after fmi2Reset");
    assert_eq!(inst.exit_initialization_mode(), Fmi2Status::OK);
    s.assert_behaves_like_fresh(&inst, 0);
}

pub fn reset_restores_the_start_values(s: &Subject) {
    let outputs = s.real_outputs();
    let bits = |inst: &crate::Instance<'_>| -> Vec<u64> {
        inst.get_reals(&outputs)
            .iter()
            .map(|y| y.to_bits())
            .collect()
    };
    let fresh = s.instance("fresh");
    assert_eq!(fresh.setup(0.0), Fmi2Status::OK);
    assert_eq!(fresh.enter_initialization_mode(), Fmi2Status::OK);
    let inst = s.initialized_other("reset");
    s.run(&inst, 0, 100);
    assert_eq!(inst.reset(), Fmi2Status::OK);
    assert_eq!(inst.setup(0.0), Fmi2Status::OK);
    assert_eq!(inst.enter_initialization_mode(), Fmi2Status::OK);
    s.assert_start_values(&inst, "after fmi2Reset");
    assert_eq!(bits(&inst), bits(&fresh), "outputs in initialization mode");
    assert_eq!(inst.exit_initialization_mode(), Fmi2Status::OK);
    assert_eq!(inst.real_status(Fmi2StatusKind::LAST_SUCCESSFUL_TIME), 0.0);
    s.assert_behaves_like_fresh(&inst, 0);
}

pub fn terminate_keeps_the_outputs_readable_and_ends_stepping(s: &Subject) {
    let inst = s.initialized("terminate");
    let n = 50;
    let last = s.run(&inst, 0, n).pop().unwrap();
    assert_eq!(
        inst.real_status(Fmi2StatusKind::LAST_SUCCESSFUL_TIME)
            .to_bits(),
        s.time_after(n).to_bits()
    );
    assert!(
        !inst.boolean_status(Fmi2StatusKind::TERMINATED),
        "the FMU can go on"
    );
    assert_eq!(inst.terminate(), Fmi2Status::OK);
    let outputs = s.real_outputs();
    let after: Vec<u64> = inst
        .get_reals(&outputs)
        .iter()
        .map(|y| y.to_bits())
        .collect();
    assert_eq!(
        after, last,
        "outputs after fmi2Terminate are those of the last step"
    );
    assert_eq!(inst.step(s.time_after(n), s.step), Fmi2Status::ERROR);
    assert_error(&inst, &illegal("fmi2DoStep", "Terminated"));
    let input = s.real_inputs()[0].value_reference;
    assert_eq!(inst.set_real(&[(input, 0.0)]), Fmi2Status::ERROR);
    assert_error(&inst, &illegal("fmi2SetReal", "Terminated"));
    assert_eq!(inst.terminate(), Fmi2Status::ERROR);
    assert_error(&inst, &illegal("fmi2Terminate", "Terminated"));
    assert_eq!(inst.reset(), Fmi2Status::OK);
    inst.initialize(0.0);
    s.assert_behaves_like_fresh(&inst, 0);
}

pub fn info_messages_are_off_by_default_and_unknown_categories_rejected(s: &Subject) {
    let inst = s.initialized("quiet");
    s.run(&inst, 0, 100);
    assert_eq!(inst.terminate(), Fmi2Status::OK);
    assert!(inst.messages().is_empty(), "{:?}", inst.messages());

    let inst = s.initialized("categories");
    assert_eq!(
        inst.set_debug_logging(true, &["noSuchCategory"]),
        Fmi2Status::ERROR
    );
    assert!(
        inst.last_error()
            .starts_with("fmi2SetDebugLogging: unknown log category \"noSuchCategory\""),
        "{}",
        inst.last_error()
    );
    let declared: Vec<&str> = STANDARD_CATEGORIES
        .iter()
        .chain(s.info.log_categories)
        .map(|(c, _)| *c)
        .collect();
    for c in &declared {
        assert_eq!(inst.set_debug_logging(true, &[c]), Fmi2Status::OK, "{c}");
    }
    assert_eq!(inst.set_debug_logging(true, &declared), Fmi2Status::OK);
    assert_eq!(inst.set_debug_logging(false, &[]), Fmi2Status::OK);
    inst.clear_messages();
    s.run(&inst, 0, 100);
    assert!(
        inst.messages().is_empty(),
        "logging off again: {:?}",
        inst.messages()
    );
}
