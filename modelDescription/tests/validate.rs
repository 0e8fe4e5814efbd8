//! One test per rule of `validate`: the sample passes, each broken copy fails with exactly
//! the specific error naming the variable.

mod common;

use model_description::*;

fn errors_of(md: &ModelDescription) -> Vec<ValidationError> {
    md.validate()
        .expect_err("the broken description must not validate")
}

/// Applies `edit` to the sample and asserts that validation reports exactly `expected`.
fn assert_fails(edit: impl FnOnce(&mut ModelDescription), expected: Vec<ValidationError>) {
    let mut md = common::sample();
    edit(&mut md);
    assert_eq!(errors_of(&md), expected);
}

fn var<'a>(md: &'a mut ModelDescription, name: &str) -> &'a mut ScalarVariable {
    md.model_variables
        .variables
        .iter_mut()
        .find(|v| v.name == name)
        .unwrap()
}

fn real<'a>(md: &'a mut ModelDescription, name: &str) -> &'a mut RealVariable {
    match &mut var(md, name).kind {
        VariableType::Real(r) => r,
        _ => panic!("{name} is not Real"),
    }
}

#[test]
fn sample_is_valid() {
    assert_eq!(common::sample().validate(), Ok(()));
}

#[test]
fn wrong_fmi_version() {
    assert_fails(
        |md| md.fmi_version = "3.0".into(),
        vec![ValidationError::WrongFmiVersion("3.0".into())],
    );
}

#[test]
fn duplicate_name() {
    assert_fails(
        |md| var(md, "y").name = "x".into(),
        vec![ValidationError::DuplicateName { name: "x".into() }],
    );
}

#[test]
fn duplicate_value_reference_within_a_base_type() {
    assert_fails(
        |md| var(md, "y").value_reference = 1,
        vec![ValidationError::DuplicateValueReference {
            name: "y".into(),
            other: "k".into(),
            base_type: BaseType::Real,
            value_reference: 1,
        }],
    );
}

#[test]
fn same_value_reference_in_different_base_types_is_fine() {
    let md = common::sample();
    assert_eq!(
        md.variable("counter").unwrap().value_reference,
        md.variable("time").unwrap().value_reference
    );
    assert_eq!(md.validate(), Ok(()));
}

#[test]
fn enumeration_shares_the_integer_value_references() {
    assert_fails(
        |md| var(md, "mode").value_reference = 0,
        vec![ValidationError::DuplicateValueReference {
            name: "mode".into(),
            other: "counter".into(),
            base_type: BaseType::Integer,
            value_reference: 0,
        }],
    );
}

#[test]
fn illegal_causality_variability_combination() {
    assert_fails(
        |md| var(md, "k").variability = Some(Variability::Continuous),
        vec![ValidationError::IllegalCausalityVariability {
            name: "k".into(),
            causality: Causality::Parameter,
            variability: Variability::Continuous,
        }],
    );
    assert_fails(
        |md| var(md, "u").variability = Some(Variability::Tunable),
        vec![ValidationError::IllegalCausalityVariability {
            name: "u".into(),
            causality: Causality::Input,
            variability: Variability::Tunable,
        }],
    );
}

#[test]
fn continuous_is_only_for_real() {
    assert_fails(
        |md| var(md, "counter").variability = None,
        vec![ValidationError::ContinuousNonReal {
            name: "counter".into(),
            base_type: BaseType::Integer,
        }],
    );
}

#[test]
fn illegal_initial() {
    assert_fails(
        |md| var(md, "k").initial = Some(Initial::Calculated),
        vec![ValidationError::IllegalInitial {
            name: "k".into(),
            initial: Initial::Calculated,
            causality: Causality::Parameter,
            variability: Variability::Fixed,
        }],
    );
    assert_fails(
        |md| var(md, "u").initial = Some(Initial::Exact),
        vec![ValidationError::IllegalInitial {
            name: "u".into(),
            initial: Initial::Exact,
            causality: Causality::Input,
            variability: Variability::Continuous,
        }],
    );
}

#[test]
fn start_required_for_inputs_and_exact_variables() {
    assert_fails(
        |md| real(md, "u").start = None,
        vec![ValidationError::MissingStart {
            name: "u".into(),
            reason: "causality input",
        }],
    );
    assert_fails(
        |md| real(md, "k").start = None,
        vec![ValidationError::MissingStart {
            name: "k".into(),
            reason: "initial exact or approx",
        }],
    );
}

#[test]
fn start_forbidden_for_calculated_and_independent() {
    assert_fails(
        |md| real(md, "y").start = Some(3.0),
        vec![ValidationError::ForbiddenStart {
            name: "y".into(),
            reason: "initial calculated",
        }],
    );
    assert_fails(
        |md| real(md, "time").start = Some(0.0),
        vec![ValidationError::ForbiddenStart {
            name: "time".into(),
            reason: "causality independent",
        }],
    );
}

#[test]
fn only_one_independent_variable() {
    assert_fails(
        |md| {
            let v = var(md, "y");
            v.causality = Causality::Independent;
            md.model_structure.outputs.unknowns.retain(|u| u.index != 7);
            md.model_structure
                .initial_unknowns
                .unknowns
                .retain(|u| u.index != 7);
        },
        vec![ValidationError::MultipleIndependent { name: "y".into() }],
    );
}

#[test]
fn undeclared_unit_and_display_unit() {
    assert_fails(
        |md| real(md, "u").unit = Some("V".into()),
        vec![ValidationError::UndeclaredUnit {
            name: "u".into(),
            unit: "V".into(),
        }],
    );
    assert_fails(
        |md| real(md, "x").display_unit = Some("km".into()),
        vec![ValidationError::UndeclaredDisplayUnit {
            name: "x".into(),
            unit: "m".into(),
            display_unit: "km".into(),
        }],
    );
}

#[test]
fn undeclared_type() {
    assert_fails(
        |md| md.type_definitions.types.clear(),
        vec![ValidationError::UndeclaredType {
            name: "mode".into(),
            declared_type: "Mode".into(),
        }],
    );
}

#[test]
fn derivative_must_point_at_a_real() {
    assert_fails(
        |md| real(md, "der(x)").derivative = Some(8),
        vec![ValidationError::InvalidDerivative {
            name: "der(x)".into(),
            index: 8,
        }],
    );
}

#[test]
fn outputs_must_list_every_output() {
    assert_fails(
        |md| {
            md.model_structure.outputs.unknowns.remove(1);
        },
        vec![ValidationError::MissingUnknown {
            list: "Outputs",
            name: "y".into(),
            index: 7,
        }],
    );
}

#[test]
fn outputs_must_not_list_non_outputs() {
    assert_fails(
        |md| {
            md.model_structure
                .outputs
                .unknowns
                .push(Unknown::new(9, vec![]))
        },
        vec![ValidationError::UnexpectedUnknown {
            list: "Outputs",
            name: "flag".into(),
            index: 9,
        }],
    );
}

#[test]
fn outputs_must_be_in_order_of_appearance() {
    assert_fails(
        |md| md.model_structure.outputs.unknowns.swap(0, 1),
        vec![ValidationError::UnknownOutOfOrder {
            list: "Outputs",
            name: "x".into(),
            index: 5,
        }],
    );
}

#[test]
fn structure_index_must_be_a_variable() {
    assert_fails(
        |md| {
            md.model_structure
                .outputs
                .unknowns
                .push(Unknown::new(99, vec![]))
        },
        vec![ValidationError::InvalidIndex {
            list: "Outputs",
            index: 99,
        }],
    );
}

#[test]
fn derivatives_must_list_every_state_derivative() {
    assert_fails(
        |md| md.model_structure.derivatives.unknowns.clear(),
        vec![ValidationError::MissingUnknown {
            list: "Derivatives",
            name: "der(x)".into(),
            index: 6,
        }],
    );
}

#[test]
fn initial_unknowns_must_be_complete() {
    assert_fails(
        |md| {
            md.model_structure.initial_unknowns.unknowns.remove(0);
        },
        vec![ValidationError::MissingUnknown {
            list: "InitialUnknowns",
            name: "der(x)".into(),
            index: 6,
        }],
    );
}

#[test]
fn initial_unknowns_include_calculated_parameters() {
    assert_fails(
        |md| {
            let v = var(md, "T");
            v.causality = Causality::CalculatedParameter;
            real(md, "T").start = None;
        },
        vec![ValidationError::MissingUnknown {
            list: "InitialUnknowns",
            name: "T".into(),
            index: 3,
        }],
    );
}

#[test]
fn initial_unknowns_must_be_ordered() {
    assert_fails(
        |md| md.model_structure.initial_unknowns.unknowns.swap(0, 1),
        vec![ValidationError::UnknownOutOfOrder {
            list: "InitialUnknowns",
            name: "der(x)".into(),
            index: 6,
        }],
    );
}

#[test]
fn exact_outputs_are_not_initial_unknowns() {
    assert_fails(
        |md| {
            md.model_structure
                .initial_unknowns
                .unknowns
                .insert(0, Unknown::new(5, vec![]))
        },
        vec![ValidationError::UnexpectedUnknown {
            list: "InitialUnknowns",
            name: "x".into(),
            index: 5,
        }],
    );
}

#[test]
fn dependency_indices_must_be_variables() {
    assert_fails(
        |md| md.model_structure.outputs.unknowns[1].dependencies = Some(vec![4, 12]),
        vec![ValidationError::InvalidDependency {
            list: "Outputs",
            name: "y".into(),
            dependency: 12,
        }],
    );
}

#[test]
fn dependencies_kind_must_match_dependencies() {
    assert_fails(
        |md| {
            md.model_structure.outputs.unknowns[1].dependencies_kind =
                Some(vec![DependencyKind::Fixed])
        },
        vec![ValidationError::DependenciesKindMismatch {
            list: "Outputs",
            name: "y".into(),
            dependencies: 2,
            kinds: 1,
        }],
    );
}

#[test]
fn every_violation_is_reported_and_names_its_variable() {
    let mut md = common::sample();
    real(&mut md, "u").start = None;
    real(&mut md, "u").unit = Some("V".into());
    let errors = errors_of(&md);
    assert_eq!(errors.len(), 2);
    for e in &errors {
        assert!(e.to_string().starts_with("variable \"u\""), "{e}");
    }
}

#[test]
fn default_initial_follows_the_table() {
    use Causality as C;
    use Variability as V;
    assert_eq!(
        Initial::default_for(C::Parameter, V::Fixed),
        Some(Initial::Exact)
    );
    assert_eq!(
        Initial::default_for(C::CalculatedParameter, V::Tunable),
        Some(Initial::Calculated)
    );
    assert_eq!(
        Initial::default_for(C::Output, V::Continuous),
        Some(Initial::Calculated)
    );
    assert_eq!(
        Initial::default_for(C::Output, V::Constant),
        Some(Initial::Exact)
    );
    assert_eq!(
        Initial::default_for(C::Local, V::Discrete),
        Some(Initial::Calculated)
    );
    assert_eq!(Initial::default_for(C::Input, V::Continuous), None);
    assert_eq!(Initial::default_for(C::Independent, V::Continuous), None);
    assert_eq!(
        Initial::allowed_for(C::CalculatedParameter, V::Fixed),
        &[Initial::Calculated, Initial::Approx]
    );
    assert!(!combination_is_legal(C::Parameter, V::Constant));
    assert!(!combination_is_legal(C::Output, V::Fixed));
    assert!(!combination_is_legal(C::Independent, V::Discrete));
    assert!(combination_is_legal(C::Local, V::Tunable));
}
