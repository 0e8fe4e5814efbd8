//! FMI 3.0: written and parsed by the same types, hand-written descriptions in the style of
//! the Reference-FMUs parse and validate, the FMI 2.0 to 3.0 writer entry, the version
//! dispatch, and one test per rule of `validate`.

mod fmi3_common;

use model_description::fmi3::*;
use model_description::{FmiVersion, fmi_version};

const BOUNCING_BALL: &str = include_str!("data/fmi3/bouncing_ball.xml");
const FEEDTHROUGH: &str = include_str!("data/fmi3/feedthrough.xml");
const STATE_SPACE: &str = include_str!("data/fmi3/state_space.xml");
const FMI2_BOUNCING_BALL: &str = include_str!("data/bouncing_ball.xml");

fn parse(xml: &str) -> ModelDescription {
    ModelDescription::from_xml(xml).unwrap()
}

fn var<'a>(md: &'a mut ModelDescription, name: &str) -> &'a mut Variable {
    md.model_variables
        .variables
        .iter_mut()
        .find(|v| v.name == name)
        .unwrap()
}

fn float64<'a>(md: &'a mut ModelDescription, name: &str) -> &'a mut FloatAttributes<f64> {
    match &mut var(md, name).kind {
        VariableKind::Float64(f) => f,
        _ => panic!("{name} is not Float64"),
    }
}

/// Applies `edit` to the sample and asserts that validation reports exactly `expected`.
fn assert_fails(edit: impl FnOnce(&mut ModelDescription), expected: Vec<ValidationError>) {
    let mut md = fmi3_common::sample();
    edit(&mut md);
    assert_eq!(md.validate(), Err(expected));
}

// --- Writing and parsing -------------------------------------------------------------------

#[test]
fn sample_round_trips_through_xml() {
    let md = fmi3_common::sample();
    let xml = md.to_xml().unwrap();
    assert!(xml.starts_with(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<fmiModelDescription fmiVersion=\"3.0\""
    ));
    let back = ModelDescription::from_xml(&xml).unwrap();
    assert_eq!(back, md);
    assert_eq!(back.to_xml().unwrap(), xml, "writing is deterministic");
}

#[test]
fn xml_is_spelled_as_the_fmi3_schema() {
    let xml = fmi3_common::sample().to_xml().unwrap();
    for expected in [
        "instantiationToken=\"{00000000-0000-0000-0000-000000000003}\"",
        "canGetAndSetFMUState=\"true\"",
        "hasEventMode=\"false\"",
        "<Float64 name=\"time\" valueReference=\"0\" description=\"the time\" causality=\"independent\" unit=\"s\"/>",
        "causality=\"structuralParameter\"",
        "start=\"0 1.5 -2.25\">\n      <Dimension valueReference=\"1\"/>",
        "min=\"-INF\"",
        "<Alias name=\"position\"",
        "start=\"18446744073709551615\"",
        "<Start value=\"text with &lt;markup&gt; &amp; &quot;quotes&quot;\"/>",
        "<Start value=\"7B7D\"/>",
        "<Enumeration name=\"mode\"",
        "<Float32 name=\"ratio\"",
        "<EnumerationType name=\"Mode\"",
        "<Float64Type name=\"Length\"",
        "<Output valueReference=\"4\" dependencies=\"\"/>",
        "<Output valueReference=\"8\"/>",
        "<ContinuousStateDerivative valueReference=\"5\" dependencies=\"3 4\"/>",
        "<InitialUnknown valueReference=\"7\"/>",
    ] {
        assert!(xml.contains(expected), "{expected} not in\n{xml}");
    }
}

#[test]
fn a_clock_round_trips() {
    let mut md = fmi3_common::sample();
    let mut clock = Variable::new(
        "tick",
        40,
        VariableKind::Clock(ClockAttributes {
            interval_variability: Some(IntervalVariability::Constant),
            interval_decimal: Some(0.5),
            priority: Some(1),
            ..Default::default()
        }),
    );
    clock.causality = Causality::Input;
    md.model_variables.variables.push(clock);
    var(&mut md, "count").clocks = vec![40];
    let xml = md.to_xml().unwrap();
    assert!(xml.contains("<Clock name=\"tick\" valueReference=\"40\" causality=\"input\" priority=\"1\" intervalVariability=\"constant\" intervalDecimal=\"0.5\"/>"), "{xml}");
    assert!(xml.contains("clocks=\"40\""));
    assert_eq!(parse(&xml), md);
    assert_eq!(md.validate(), Ok(()));
}

#[test]
fn values_outside_their_type_are_parse_errors() {
    let doc = |element: &str| {
        format!(
            "<fmiModelDescription fmiVersion=\"3.0\" modelName=\"m\" instantiationToken=\"t\">\
             <ModelVariables>{element}</ModelVariables></fmiModelDescription>"
        )
    };
    for (element, says) in [
        (
            "<Int8 name=\"a\" valueReference=\"0\" start=\"300\"/>",
            "xs:byte",
        ),
        (
            "<UInt64 name=\"a\" valueReference=\"0\" min=\"-1\"/>",
            "xs:unsignedLong",
        ),
        (
            "<Float64 name=\"a\" valueReference=\"0\" start=\"1 x\"/>",
            "xs:double",
        ),
        (
            "<Boolean name=\"a\" valueReference=\"0\" start=\"yes\"/>",
            "xs:boolean",
        ),
        (
            "<Binary name=\"a\" valueReference=\"0\"><Start value=\"0g\"/></Binary>",
            "xs:hexBinary",
        ),
    ] {
        let err = ModelDescription::from_xml(&doc(element))
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("variable \"a\"") && err.contains(says),
            "{err}"
        );
    }
}

// --- Hand-written descriptions ---------------------------------------------------------------

#[test]
fn bouncing_ball_parses_with_its_details() {
    let md = parse(BOUNCING_BALL);
    assert_eq!(md.model_name, "BouncingBall");
    assert_eq!(
        md.instantiation_token,
        "{1AE5E10D-9521-4DE3-80B9-D0EAAA7D5AF1}"
    );
    let cs = md.co_simulation.as_ref().unwrap();
    assert!(cs.can_handle_variable_communication_step_size && cs.has_event_mode);
    assert!(cs.can_return_early_after_intermediate_update && cs.provides_intermediate_update);
    assert_eq!(cs.fixed_internal_step_size, Some(1e-3));
    assert!(
        !cs.can_be_instantiated_only_once_per_process,
        "absent flags are false"
    );
    assert_eq!(
        md.model_exchange
            .as_ref()
            .map(|m| m.model_identifier.as_str()),
        Some("BouncingBall")
    );
    assert_eq!(
        md.type_definitions.get("Velocity").unwrap().kind.unit(),
        Some("m/s")
    );
    assert_eq!(
        md.default_experiment.as_ref().unwrap().step_size,
        Some(0.01)
    );
    let v_min = md.variable("v_min").unwrap();
    assert_eq!(v_min.causality, Causality::Local);
    assert_eq!(v_min.variability(), Variability::Constant);
    assert_eq!(v_min.initial(), Some(Initial::Exact));
    let VariableKind::Float64(dh) = &md.variable("der(h)").unwrap().kind else {
        panic!("der(h) is Float64")
    };
    assert_eq!(dh.derivative, Some(1));
    assert_eq!(md.variable_by_vr(6).unwrap().name, "e");
    assert_eq!(md.model_structure.event_indicators.len(), 1);
    assert_eq!(md.validate(), Ok(()));
    assert_eq!(parse(&md.to_xml().unwrap()), md);
}

#[test]
fn feedthrough_has_every_type() {
    let md = parse(FEEDTHROUGH);
    let types: Vec<BaseType> = md.variables().iter().map(Variable::base_type).collect();
    for t in [
        BaseType::Float32,
        BaseType::Int8,
        BaseType::UInt8,
        BaseType::Int16,
        BaseType::UInt16,
        BaseType::Int32,
        BaseType::UInt32,
        BaseType::Int64,
        BaseType::UInt64,
        BaseType::Boolean,
        BaseType::String,
        BaseType::Binary,
        BaseType::Enumeration,
    ] {
        assert!(types.contains(&t), "{t}");
    }
    let kind = |name| &md.variable(name).unwrap().kind;
    assert!(matches!(kind("Int64_input"), VariableKind::Int64(i) if i.start == [i64::MIN]));
    assert!(matches!(kind("UInt64_input"), VariableKind::UInt64(i) if i.start == [u64::MAX]));
    assert!(
        matches!(kind("Float64_continuous_input"), VariableKind::Float64(f) if f.start == [f64::NEG_INFINITY])
    );
    assert!(
        matches!(kind("String_parameter"), VariableKind::String { start } if start == &["Set me!"])
    );
    assert!(
        matches!(kind("Binary_input"), VariableKind::Binary(b) if b.start == [b"foo".to_vec()])
    );
    assert!(
        matches!(kind("Float64_array_input"), VariableKind::Float64(f) if f.start == [1.0, 2.0, 3.0])
    );
    assert_eq!(
        md.variable("Float64_array_input").unwrap().dimensions,
        [Dimension::fixed(3)]
    );
    assert_eq!(
        md.variable("Int8_output").unwrap().variability(),
        Variability::Discrete
    );
    assert_eq!(md.validate(), Ok(()));
    assert_eq!(parse(&md.to_xml().unwrap()), md);
}

#[test]
fn state_space_sizes_its_arrays_by_structural_parameters() {
    let md = parse(STATE_SPACE);
    let a = md.variable("A").unwrap();
    assert_eq!(
        a.dimensions,
        [Dimension::structural(2), Dimension::structural(2)]
    );
    assert_eq!(a.start_count(), 9);
    assert_eq!(
        md.variable("n").unwrap().causality,
        Causality::StructuralParameter
    );
    assert_eq!(md.validate(), Ok(()));
    assert_eq!(parse(&md.to_xml().unwrap()), md);
}

#[test]
fn the_version_of_each_description_is_told() {
    for xml in [BOUNCING_BALL, FEEDTHROUGH, STATE_SPACE] {
        assert_eq!(fmi_version(xml), Ok(FmiVersion::Fmi3));
    }
    assert_eq!(fmi_version(FMI2_BOUNCING_BALL), Ok(FmiVersion::Fmi2));
    let sample = fmi3_common::sample().to_xml().unwrap();
    assert_eq!(fmi_version(&sample), Ok(FmiVersion::Fmi3));
}

// --- From FMI 2.0 ---------------------------------------------------------------------------

#[test]
fn an_fmi2_description_converts_to_a_valid_fmi3_one() {
    let fmi2 = model_description::ModelDescription::from_xml(FMI2_BOUNCING_BALL).unwrap();
    let md = ModelDescription::from_fmi2(&fmi2).unwrap();
    assert_eq!(md.fmi_version, "3.0");
    assert_eq!(md.instantiation_token, fmi2.guid);
    assert_eq!(
        md.variables().len(),
        fmi2.variables().len(),
        "it has its time"
    );
    for (v2, v3) in fmi2.variables().iter().zip(md.variables()) {
        assert_eq!(
            (v2.name.as_str(), v2.value_reference),
            (v3.name.as_str(), v3.value_reference)
        );
    }
    // Indices become value references: der(h) (index 3) is the derivative of h (index 2).
    let derivatives: Vec<u32> = md
        .model_structure
        .continuous_state_derivatives
        .iter()
        .map(|u| u.value_reference)
        .collect();
    let vr_of = |name| fmi2.variable(name).unwrap().value_reference;
    assert_eq!(derivatives, [vr_of("der(h)"), vr_of("der(v)")]);
    let VariableKind::Float64(dh) = &md.variable("der(h)").unwrap().kind else {
        panic!()
    };
    assert_eq!(dh.derivative, Some(vr_of("h")));
    assert_eq!(
        md.type_definitions
            .get("Velocity")
            .unwrap()
            .kind
            .base_type(),
        BaseType::Float64
    );
    assert!(md.co_simulation.as_ref().unwrap().can_get_and_set_fmu_state);
    assert_eq!(md.validate(), Ok(()));
    assert_eq!(parse(&md.to_xml().unwrap()), md);
}

#[test]
fn a_description_without_independent_variable_gains_time() {
    let mut fmi2 = model_description::ModelDescription::from_xml(FMI2_BOUNCING_BALL).unwrap();
    let t = fmi2
        .model_variables
        .variables
        .iter_mut()
        .find(|v| v.causality == model_description::Causality::Independent)
        .unwrap();
    t.causality = model_description::Causality::Local;
    t.name = "t".into();
    let max_vr = fmi2
        .variables()
        .iter()
        .map(|v| v.value_reference)
        .max()
        .unwrap();
    let md = ModelDescription::from_fmi2(&fmi2).unwrap();
    assert_eq!(md.variables().len(), fmi2.variables().len() + 1);
    let time = &md.variables()[0];
    assert_eq!(
        (time.name.as_str(), time.causality, time.value_reference),
        (INDEPENDENT_NAME, Causality::Independent, max_vr + 1)
    );
    assert_eq!(md.validate(), Ok(()));
}

#[test]
fn fmi2_value_references_shared_across_types_do_not_validate_as_fmi3() {
    let mut fmi2 = model_description::ModelDescription::from_xml(FMI2_BOUNCING_BALL).unwrap();
    let vr = fmi2.model_variables.variables[1].value_reference;
    let flag = model_description::ScalarVariable {
        name: "flag".into(),
        value_reference: vr,
        description: None,
        causality: model_description::Causality::Parameter,
        variability: Some(Variability::Fixed),
        initial: None,
        can_handle_multiple_set_per_time_instant: None,
        kind: model_description::VariableType::Boolean(model_description::BooleanVariable {
            start: Some(true),
            declared_type: None,
        }),
    };
    fmi2.model_variables.variables.push(flag);
    assert_eq!(fmi2.validate(), Ok(()), "legal in FMI 2.0");
    let md = ModelDescription::from_fmi2(&fmi2).unwrap();
    assert_eq!(
        md.validate(),
        Err(vec![ValidationError::DuplicateValueReference {
            name: "flag".into(),
            other: fmi2.model_variables.variables[1].name.clone(),
            value_reference: vr,
        }])
    );
}

#[test]
fn an_invalid_fmi2_index_is_a_conversion_error() {
    let mut fmi2 = model_description::ModelDescription::from_xml(FMI2_BOUNCING_BALL).unwrap();
    fmi2.model_structure.outputs.unknowns[0].index = 99;
    assert_eq!(
        ModelDescription::from_fmi2(&fmi2).unwrap_err().to_string(),
        "FMI 2.0 ModelStructure Outputs: index 99 is not a variable index"
    );
}

// --- One test per rule ----------------------------------------------------------------------

#[test]
fn sample_is_valid() {
    assert_eq!(fmi3_common::sample().validate(), Ok(()));
}

#[test]
fn wrong_fmi_version_and_no_interface() {
    assert_fails(
        |md| {
            md.fmi_version = "2.0".into();
            md.co_simulation = None;
        },
        vec![
            ValidationError::WrongFmiVersion("2.0".into()),
            ValidationError::NoInterface,
        ],
    );
}

#[test]
fn duplicate_name() {
    assert_fails(
        |md| var(md, "k").name = "gain".into(),
        vec![ValidationError::DuplicateName {
            name: "gain".into(),
        }],
    );
}

#[test]
fn value_references_are_unique_across_types() {
    assert_fails(
        |md| var(md, "on").value_reference = 8,
        vec![ValidationError::DuplicateValueReference {
            name: "on".into(),
            other: "count".into(),
            value_reference: 8,
        }],
    );
}

#[test]
fn exactly_one_float_independent_variable() {
    assert_fails(
        |md| var(md, "time").causality = Causality::Local,
        vec![ValidationError::IndependentCount { count: 0 }],
    );
    assert_fails(
        |md| {
            let mut t = Variable::new("t2", 50, VariableKind::Int32(Default::default()));
            t.causality = Causality::Independent;
            md.model_variables.variables.push(t);
        },
        vec![
            ValidationError::IndependentCount { count: 2 },
            ValidationError::IndependentNotFloat {
                name: "t2".into(),
                base_type: BaseType::Int32,
            },
            // An Int32 defaults to discrete, which the independent variable cannot be.
            ValidationError::IllegalCausalityVariability {
                name: "t2".into(),
                causality: Causality::Independent,
                variability: Variability::Discrete,
            },
        ],
    );
}

#[test]
fn illegal_causality_variability() {
    assert_fails(
        |md| var(md, "n").variability = Some(Variability::Constant),
        vec![ValidationError::IllegalCausalityVariability {
            name: "n".into(),
            causality: Causality::StructuralParameter,
            variability: Variability::Constant,
        }],
    );
}

#[test]
fn continuous_only_for_floats() {
    assert_fails(
        |md| var(md, "limit").variability = Some(Variability::Continuous),
        vec![ValidationError::ContinuousNonFloat {
            name: "limit".into(),
            base_type: BaseType::Int8,
        }],
    );
}

#[test]
fn illegal_initial() {
    assert_fails(
        |md| var(md, "u").initial = Some(Initial::Approx),
        vec![ValidationError::IllegalInitial {
            name: "u".into(),
            initial: Initial::Approx,
            causality: Causality::Input,
            variability: Variability::Continuous,
        }],
    );
}

#[test]
fn start_required_and_forbidden() {
    assert_fails(
        |md| float64(md, "u").start.clear(),
        vec![ValidationError::MissingStart {
            name: "u".into(),
            reason: "causality input",
        }],
    );
    assert_fails(
        |md| float64(md, "y").start = vec![1.0],
        vec![ValidationError::ForbiddenStart {
            name: "y".into(),
            reason: "initial calculated",
        }],
    );
    assert_fails(
        |md| float64(md, "time").start = vec![0.0],
        vec![ValidationError::ForbiddenStart {
            name: "time".into(),
            reason: "causality independent",
        }],
    );
    assert_fails(
        |md| float64(md, "k").start.clear(),
        vec![ValidationError::MissingStart {
            name: "k".into(),
            reason: "initial exact or approx",
        }],
    );
}

#[test]
fn units_and_display_units_are_declared() {
    assert_fails(
        |md| float64(md, "k").unit = Some("kg".into()),
        vec![ValidationError::UndeclaredUnit {
            name: "k".into(),
            unit: "kg".into(),
        }],
    );
    assert_fails(
        |md| var(md, "x").aliases[0].display_unit = Some("km".into()),
        vec![ValidationError::UndeclaredDisplayUnit {
            name: "x".into(),
            unit: "m".into(),
            display_unit: "km".into(),
        }],
    );
}

#[test]
fn declared_types_exist_and_match() {
    assert_fails(
        |md| var(md, "k").declared_type = Some("Speed".into()),
        vec![ValidationError::UndeclaredType {
            name: "k".into(),
            declared_type: "Speed".into(),
        }],
    );
    assert_fails(
        |md| var(md, "k").declared_type = Some("Mode".into()),
        vec![ValidationError::DeclaredTypeMismatch {
            name: "k".into(),
            declared_type: "Mode".into(),
            type_base: BaseType::Enumeration,
            base_type: BaseType::Float64,
        }],
    );
    assert_fails(
        |md| var(md, "mode").declared_type = None,
        vec![ValidationError::EnumerationWithoutType {
            name: "mode".into(),
        }],
    );
}

#[test]
fn enumeration_start_is_an_item() {
    assert_fails(
        |md| match &mut var(md, "mode").kind {
            VariableKind::Enumeration(e) => e.start = vec![3],
            _ => unreachable!(),
        },
        vec![ValidationError::StartNotAnItem {
            name: "mode".into(),
            value: 3,
            declared_type: "Mode".into(),
        }],
    );
}

#[test]
fn derivative_previous_and_clocks_refer_to_the_right_variables() {
    assert_fails(
        |md| {
            float64(md, "der(x)").derivative = Some(8);
            var(md, "count").previous = Some(99);
            var(md, "count").clocks = vec![4];
        },
        vec![
            ValidationError::InvalidReference {
                name: "der(x)".into(),
                attribute: "derivative",
                value_reference: 8,
                expected: "a Float32 or Float64 variable",
            },
            ValidationError::InvalidReference {
                name: "count".into(),
                attribute: "previous",
                value_reference: 99,
                expected: "a variable of the same type",
            },
            ValidationError::InvalidReference {
                name: "count".into(),
                attribute: "clocks",
                value_reference: 4,
                expected: "a Clock variable",
            },
        ],
    );
}

#[test]
fn a_dimension_is_a_size_or_a_structural_parameter() {
    assert_fails(
        |md| var(md, "u").dimensions = vec![Dimension::structural(2)],
        vec![ValidationError::DimensionNotStructural {
            name: "u".into(),
            value_reference: 2,
        }],
    );
    assert_fails(
        |md| {
            var(md, "v").dimensions[0] = Dimension {
                start: Some(2),
                value_reference: Some(1),
            };
            var(md, "y").dimensions = vec![Dimension::default()];
        },
        vec![
            ValidationError::DimensionNeedsOne { name: "y".into() },
            ValidationError::DimensionNeedsOne { name: "v".into() },
        ],
    );
}

#[test]
fn every_output_is_listed_once() {
    assert_fails(
        |md| {
            md.model_structure.outputs.remove(2);
            md.model_structure.outputs.push(Unknown::on_all(4));
            md.model_structure.outputs.push(Unknown::on_all(2));
            md.model_structure.outputs.push(Unknown::on_all(77));
        },
        vec![
            ValidationError::RepeatedUnknown {
                list: "Output",
                name: "x".into(),
            },
            ValidationError::UnexpectedUnknown {
                list: "Output",
                name: "k".into(),
            },
            ValidationError::InvalidUnknown {
                list: "Output",
                value_reference: 77,
            },
            ValidationError::MissingUnknown {
                list: "Output",
                name: "count".into(),
            },
        ],
    );
}

#[test]
fn continuous_state_derivatives_have_a_derivative() {
    assert_fails(
        |md| {
            md.model_structure
                .continuous_state_derivatives
                .push(Unknown::on_all(6));
        },
        vec![ValidationError::UnexpectedUnknown {
            list: "ContinuousStateDerivative",
            name: "y".into(),
        }],
    );
}

#[test]
fn initial_unknowns_are_the_expected_ones() {
    assert_fails(
        |md| {
            md.model_structure.initial_unknowns.remove(2);
            md.model_structure.initial_unknowns.push(Unknown::on_all(4));
        },
        vec![
            ValidationError::UnexpectedUnknown {
                list: "InitialUnknown",
                name: "x".into(),
            },
            ValidationError::MissingUnknown {
                list: "InitialUnknown",
                name: "gain".into(),
            },
        ],
    );
}

#[test]
fn dependencies_exist_and_match_their_kinds() {
    assert_fails(
        |md| {
            let y = &mut md.model_structure.outputs[1];
            y.dependencies = Some(vec![3, 4, 55]);
        },
        vec![
            ValidationError::InvalidDependency {
                list: "Output",
                name: "y".into(),
                dependency: 55,
            },
            ValidationError::DependenciesKindMismatch {
                list: "Output",
                name: "y".into(),
                dependencies: 3,
                kinds: 2,
            },
        ],
    );
}
