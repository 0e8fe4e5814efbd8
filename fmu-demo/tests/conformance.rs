//! fmu-export's generic C contract (`fmi2_testkit::conformance`) on FirstOrder.

mod common;

use fmi2_testkit::conformance::{Refusal, Subject, Value};
use fmu_demo::{FirstOrder, VR_U};
use fmu_export::Model;

fn subject() -> Subject {
    Subject {
        fmi: common::load(),
        info: &FirstOrder::INFO,
        variables: <FirstOrder as fmu_export::Variables>::VARIABLES,
        step: 1e-3,
        inputs: |k| vec![(VR_U, (k as f64 * 0.01).sin())],
        other: vec![
            ("k", Value::Real(-2.0)),
            ("T", Value::Real(0.05)),
            ("x0", Value::Real(0.5)),
        ],
        refused_at_init: Refusal {
            name: "T",
            value: Value::Real(0.0),
            reason: "time constant T must be > 0, is 0",
        },
        long_run: 2000,
    }
}

fmi2_testkit::conformance_tests!(subject);
