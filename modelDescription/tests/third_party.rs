//! A description written by someone else, with parts this crate does not model, parses,
//! validates and survives a write/parse cycle of the parts it does model.

use model_description::*;

const BOUNCING_BALL: &str = include_str!("data/bouncing_ball.xml");

#[test]
fn parses_reference_style_description() {
    let md = ModelDescription::from_xml(BOUNCING_BALL).unwrap();
    assert_eq!(md.model_name, "BouncingBall");
    assert_eq!(md.guid, "{1AE5E10D-9521-4DE3-80B9-D0EAAA7D5AF1}");
    assert_eq!(
        md.generation_date_and_time.as_deref(),
        Some("2024-01-15T10:00:00Z")
    );
    assert_eq!(md.number_of_event_indicators, Some(1));
    let cs = md.co_simulation.as_ref().unwrap();
    assert_eq!(cs.model_identifier, "BouncingBall");
    assert!(cs.can_handle_variable_communication_step_size);
    assert!(cs.can_not_use_memory_management_functions);
    assert!(!cs.needs_execution_tool, "absent flags default to false");
    assert_eq!(
        md.unit_definitions
            .get("m/s2")
            .unwrap()
            .base_unit
            .as_ref()
            .unwrap()
            .s,
        Some(-2)
    );
    assert_eq!(
        md.type_definitions
            .get("Velocity")
            .unwrap()
            .real
            .as_ref()
            .unwrap()
            .unit
            .as_deref(),
        Some("m/s")
    );
    assert_eq!(md.log_categories.categories.len(), 2);
    assert_eq!(
        md.default_experiment.as_ref().unwrap().step_size,
        Some(0.01)
    );
    assert_eq!(md.variables().len(), 8);

    let v_min = md.variable("v_min").unwrap();
    assert_eq!(
        v_min.causality,
        Causality::Local,
        "absent causality is local"
    );
    assert_eq!(v_min.variability(), Variability::Constant);
    assert_eq!(
        v_min.initial(),
        Some(Initial::Exact),
        "constant local defaults to exact"
    );
    let VariableType::Real(v) = &md.variable("v").unwrap().kind else {
        panic!("v is Real")
    };
    assert_eq!((v.start, v.reinit), (Some(0.0), Some(true)));
    let VariableType::Real(e) = &md.variable("e").unwrap().kind else {
        panic!("e is Real")
    };
    assert_eq!((e.min, e.max), (Some(0.5), Some(1.0)));
    assert_eq!(md.model_structure.derivatives.indices(), vec![3, 5]);
    assert_eq!(md.model_structure.outputs.unknowns[0].dependencies, None);
}

#[test]
fn reference_style_description_is_valid() {
    let md = ModelDescription::from_xml(BOUNCING_BALL).unwrap();
    assert_eq!(md.validate(), Ok(()));
}

#[test]
fn modelled_parts_survive_a_write_parse_cycle() {
    let md = ModelDescription::from_xml(BOUNCING_BALL).unwrap();
    let again = ModelDescription::from_xml(&md.to_xml().unwrap()).unwrap();
    assert_eq!(again, md);
}
