//! FMU states: taking, overwriting, restoring, serializing and deserializing reproduce the
//! outputs bit for bit, bytes that are not a state of this FMU are refused, and restoring
//! a state is the way out of the Error state.

use super::{Subject, assert_error, assert_error_starts, start};
use crate::{Fmi2Status, Fmi2StatusKind};

pub fn restoring_a_saved_state_reproduces_the_outputs_bit_for_bit(s: &Subject) {
    let (k0, n) = (s.long_run / 3, s.long_run / 3);
    let inst = s.initialized_other("state");
    s.run(&inst, 0, k0);
    let mut saved = inst.get_fmu_state();
    let first = s.run(&inst, k0, n);
    assert_eq!(inst.set_fmu_state(&saved), Fmi2Status::OK);
    assert_eq!(
        inst.real_status(Fmi2StatusKind::LAST_SUCCESSFUL_TIME)
            .to_bits(),
        s.time_after(k0).to_bits(),
        "the time is restored too"
    );
    assert_eq!(s.run(&inst, k0, n), first);

    // Overwritten in place, and restored again, also out of Terminated.
    assert_eq!(inst.update_fmu_state(&mut saved), Fmi2Status::OK);
    let second = s.run(&inst, k0 + n, 100);
    assert_eq!(inst.terminate(), Fmi2Status::OK);
    assert_eq!(inst.set_fmu_state(&saved), Fmi2Status::OK);
    assert_eq!(s.run(&inst, k0 + n, 100), second);
    assert_eq!(inst.set_fmu_state(&saved), Fmi2Status::OK);
    assert_eq!(
        s.run(&inst, k0 + n, 100),
        second,
        "a state restores more than once"
    );
    // Dropping `saved` frees it and checks that fmi2FreeFMUstate cleared the pointer.
}

pub fn a_serialized_state_restores_into_another_instance_bit_for_bit(s: &Subject) {
    let (k0, n) = (s.long_run / 3, s.long_run / 3);
    let a = s.initialized_other("a");
    s.run(&a, 0, k0);
    let saved = a.get_fmu_state();
    let bytes = a.serialize(&saved).unwrap();
    assert!(!bytes.is_empty());
    // The buffer must have exactly the announced size.
    let mut short = vec![0u8; bytes.len() - 1];
    // SAFETY: a live component and state; `short` has room for the size passed.
    let status = unsafe { (s.fmi.serialize)(a.c, saved.s, short.as_mut_ptr().cast(), short.len()) };
    assert_eq!(status, Fmi2Status::ERROR);
    assert_error(
        &a,
        &format!(
            "fmi2SerializeFMUstate: size is {}, the serialized state has {} bytes",
            short.len(),
            bytes.len()
        ),
    );
    let expected = s.run(&a, k0, n);

    // An instance with the default configuration, elsewhere in time, becomes the saved one.
    let b = s.initialized("b");
    s.run(&b, 0, 10);
    let restored = b.deserialize(&bytes).unwrap();
    assert_eq!(b.set_fmu_state(&restored), Fmi2Status::OK);
    for (name, value) in &s.other {
        s.assert_reads(
            &b,
            s.var(name),
            value,
            "after restoring the other configuration",
        );
    }
    assert_eq!(s.run(&b, k0, n), expected);
    // Serializing the restored state gives the same bytes.
    assert_eq!(b.serialize(&restored).unwrap(), bytes);
}

pub fn bytes_that_are_not_a_state_of_this_fmu_are_refused(s: &Subject) {
    let inst = s.initialized("foreign");
    s.run(&inst, 0, 10);
    let bytes = inst.serialize(&inst.get_fmu_state()).unwrap();
    let not_a_state = "fmi2DeSerializeFMUstate: not a serialized state of this FMU";
    for junk in [
        &b""[..],
        b"{\"not\":\"a state\"}",
        br#"{"guid":"{x}","time":0.0}"#,
        &bytes[..bytes.len() / 2],
    ] {
        assert_eq!(inst.deserialize(junk).unwrap_err(), Fmi2Status::ERROR);
        assert_error_starts(&inst, not_a_state);
    }
    // A well-formed state of an FMU with another GUID.
    let guid = &s.fmi.guid;
    let other = guid.replace(|c: char| c.is_ascii_hexdigit(), "a");
    assert_ne!(&other, guid);
    let text = String::from_utf8(bytes.clone()).expect("a JSON state");
    assert!(text.contains(guid.as_str()), "the state carries the GUID");
    let foreign = text.replace(guid.as_str(), &other);
    assert_eq!(
        inst.deserialize(foreign.as_bytes()).unwrap_err(),
        Fmi2Status::ERROR
    );
    assert_error(
        &inst,
        &format!("fmi2DeSerializeFMUstate: the state belongs to the FMU with GUID {other}"),
    );
    s.assert_behaves_like_fresh(&inst, 10);
}

pub fn restoring_a_state_leaves_the_error_state(s: &Subject) {
    let k0 = 100;
    let good = s.initialized("good");
    s.run(&good, 0, k0);
    let bytes = good.serialize(&good.get_fmu_state()).unwrap();
    let expected = s.run(&good, k0, 300);

    let refusal = &s.refused_at_init;
    let bad = s.instance("bad");
    assert_eq!(
        s.set(&bad, s.var(refusal.name), &refusal.value),
        Fmi2Status::OK
    );
    assert_eq!(bad.setup(0.0), Fmi2Status::OK);
    assert_eq!(bad.enter_initialization_mode(), Fmi2Status::OK);
    assert_eq!(bad.exit_initialization_mode(), Fmi2Status::ERROR);
    assert_eq!(bad.step(0.0, s.step), Fmi2Status::ERROR, "in Error");
    let restored = bad.deserialize(&bytes).unwrap();
    assert_eq!(bad.set_fmu_state(&restored), Fmi2Status::OK);
    let v = s.var(refusal.name);
    s.assert_reads(&bad, v, &start(v).unwrap(), "after restoring a good state");
    assert_eq!(s.run(&bad, k0, 300), expected);
}
