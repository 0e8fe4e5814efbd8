//! A variable is one declaration: the Real parameter `b`, declared once in the demo's
//! `variables!`, is in the generated modelDescription with its attributes, is read and
//! written through `fmi2GetReal`/`fmi2SetReal` and used by the step, and starts at its
//! declared start (again after a reset), or at the start the FMU ships in its resources.

mod common;

use common::*;
use fmi2_testkit::file_uri;
use fmu_demo::FirstOrder;
use fmu_export::abi::Fmi2Status;
use fmu_export::{START_VALUES_FILE, Variables};
use model_description::{Causality, Variability, VariableType};

const OK: Fmi2Status = Fmi2Status::OK;

#[test]
fn the_declaration_is_the_description_entry() {
    let md = fmu_export::model_description::<FirstOrder>();
    let b = md.variable("b").unwrap();
    assert_eq!(b.value_reference, VR_B);
    assert_eq!(b.causality, Causality::Parameter);
    assert_eq!(b.variability, Some(Variability::Fixed));
    assert_eq!(b.description.as_deref(), Some("Input offset"));
    let VariableType::Real(real) = &b.kind else {
        panic!("b is no Real: {:?}", b.kind)
    };
    assert_eq!(real.start, Some(0.0));
    let xml = fmu_export::model_description_xml::<FirstOrder>();
    assert!(xml.contains("name=\"b\" valueReference=\"5\""), "{xml}");
    // The table and the accessors come from the same list.
    assert_eq!(FirstOrder::VARIABLES.len(), FirstOrder::ACCESS.len());
}

#[test]
fn get_set_and_step_reach_the_field_from_its_start() {
    let inst = instance("b");
    let enter = || {
        assert_eq!(inst.setup(0.0), OK);
        assert_eq!(inst.enter_initialization_mode(), OK);
    };
    enter();
    assert_eq!(inst.get_real(VR_B), 0.0);
    let (k, t_const, u, b, h) = (2.0, 0.5, 1.0, 0.5, 0.01);
    assert_eq!(
        inst.set_real(&[(VR_K, k), (VR_T, t_const), (VR_U, u), (VR_B, b)]),
        OK
    );
    assert_eq!(inst.get_real(VR_B), b);
    assert_eq!(inst.exit_initialization_mode(), OK);
    assert_eq!(inst.step(0.0, h), OK);
    assert_eq!(inst.get_real(VR_X), exact(0.0, k, t_const, u + b, h));
    // A fixed parameter after initialization is refused by the table's rules.
    assert_eq!(inst.set_real(&[(VR_B, 1.0)]), Fmi2Status::ERROR);
    assert_eq!(inst.reset(), OK);
    enter();
    assert_eq!(inst.get_real(VR_B), 0.0);
}

#[test]
fn a_shipped_start_value_replaces_the_declared_one() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join(START_VALUES_FILE), "{\"b\": 0.25}").unwrap();
    let inst = try_instantiate("shipped", &guid(), &file_uri(dir.path()))
        .unwrap_or_else(|m| panic!("{m:?}"));
    assert_eq!(inst.setup(0.0), OK);
    assert_eq!(inst.enter_initialization_mode(), OK);
    assert_eq!(inst.get_real(VR_B), 0.25);
    // The declared starts of the others stay.
    assert_eq!(inst.get_real(VR_K), 1.0);
}
