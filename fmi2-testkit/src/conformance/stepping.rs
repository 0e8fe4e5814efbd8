//! `fmi2DoStep`'s argument checks (step size, communication point, stop time), the
//! tolerance for importers that compute points as `start + n*h`, and the co-simulation
//! functions the layer declines.

use super::{Subject, assert_error, assert_error_starts};
use crate::Fmi2Status;

pub fn zero_negative_and_non_finite_steps_are_rejected(s: &Subject) {
    let inst = s.initialized("steps");
    let k0 = 5;
    s.run(&inst, 0, k0);
    let t = s.time_after(k0);
    for h in [
        0.0,
        -0.0,
        -s.step,
        f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
    ] {
        assert_eq!(inst.step(t, h), Fmi2Status::ERROR, "h = {h}");
        assert_error(
            &inst,
            &format!("fmi2DoStep: communicationStepSize must be > 0 and finite, is {h}"),
        );
    }
    for t in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        assert_eq!(inst.step(t, s.step), Fmi2Status::ERROR, "t = {t}");
        assert_error(
            &inst,
            &format!("fmi2DoStep: currentCommunicationPoint {t} is not finite"),
        );
    }
    s.assert_behaves_like_fresh(&inst, k0);
}

pub fn a_communication_point_that_skips_ahead_or_goes_back_is_rejected(s: &Subject) {
    let inst = s.initialized("points");
    let k0 = 5;
    s.run(&inst, 0, k0);
    let time = s.time_after(k0);
    let ahead = (k0 + 2) as f64 * s.step;
    assert_eq!(inst.step(ahead, s.step), Fmi2Status::ERROR);
    assert_error(
        &inst,
        &format!(
            "fmi2DoStep: currentCommunicationPoint {ahead} skips ahead of the instance time {time} by {}",
            (ahead - time).abs()
        ),
    );
    let back = (k0 - 1) as f64 * s.step;
    assert_eq!(inst.step(back, s.step), Fmi2Status::ERROR);
    assert_error(
        &inst,
        &format!(
            "fmi2DoStep: currentCommunicationPoint {back} goes back from the instance time {time} by {}",
            (back - time).abs()
        ),
    );
    assert_eq!(inst.step(0.0, s.step), Fmi2Status::ERROR);
    assert_error_starts(
        &inst,
        "fmi2DoStep: currentCommunicationPoint 0 goes back from",
    );
    s.assert_behaves_like_fresh(&inst, k0);
}

pub fn last_bit_differences_in_communication_points_are_accepted(s: &Subject) {
    // fmpy passes t = start + n*h and h' = start + (n+1)*h - t, which differ from the
    // instance's t_prev + h_prev in the last bits.
    let inst = s.initialized("fmpy");
    let h = s.step;
    for n in 0..50 {
        let t = n as f64 * h;
        let next = (n + 1) as f64 * h;
        let t = if n % 2 == 1 {
            f64::from_bits(t.to_bits() + 1)
        } else {
            t
        };
        assert_eq!(inst.set_real(&(s.inputs)(n)), Fmi2Status::OK);
        assert_eq!(
            inst.step(t, next - t),
            Fmi2Status::OK,
            "n = {n}: {:?}",
            inst.messages()
        );
    }
}

pub fn a_step_beyond_the_stop_time_is_rejected(s: &Subject) {
    let inst = s.instance("stop");
    let n = 10;
    let stop = n as f64 * s.step;
    assert_eq!(inst.setup_experiment(None, 0.0, Some(stop)), Fmi2Status::OK);
    assert_eq!(inst.enter_initialization_mode(), Fmi2Status::OK);
    assert_eq!(inst.exit_initialization_mode(), Fmi2Status::OK);
    let expected = s.run(&s.initialized("unbounded"), 0, n);
    assert_eq!(
        s.run(&inst, 0, n),
        expected,
        "the stop time does not change the run"
    );
    let t = s.time_after(n);
    assert_eq!(inst.step(t, s.step), Fmi2Status::ERROR);
    assert_error(
        &inst,
        &format!(
            "fmi2DoStep: step to {} goes beyond stopTime {stop}",
            t + s.step
        ),
    );
    // A stop time before the start is refused when it is set.
    let early = s.instance("stop-early");
    assert_eq!(
        early.setup_experiment(None, 1.0, Some(0.5)),
        Fmi2Status::ERROR
    );
    assert_error(
        &early,
        "fmi2SetupExperiment: stopTime 0.5 is before startTime 1",
    );
}

pub fn declined_functions_return_error_with_the_reason(s: &Subject) {
    let inst = s.initialized("declined");
    let output = s.real_outputs()[0];
    let input = s.real_inputs()[0].value_reference;
    let mut dv = 0.0;
    // SAFETY: a live component, one unknown, one known, one seed, one result slot.
    let status =
        unsafe { (s.fmi.get_directional_derivative)(inst.c, &output, 1, &input, 1, &1.0, &mut dv) };
    assert_eq!(status, Fmi2Status::ERROR);
    assert_error(
        &inst,
        "fmi2GetDirectionalDerivative: not provided: providesDirectionalDerivative=\"false\"",
    );
    // SAFETY: a live component.
    assert_eq!(unsafe { (s.fmi.cancel_step)(inst.c) }, Fmi2Status::ERROR);
    assert_error(
        &inst,
        "fmi2CancelStep: no step is pending: fmi2DoStep never returns fmi2Pending",
    );
    s.assert_behaves_like_fresh(&inst, 0);
}
