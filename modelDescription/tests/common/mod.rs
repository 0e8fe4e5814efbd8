//! A valid description exercising every part of the model, shared by the tests.

use model_description::*;

pub fn real(
    name: &str,
    vr: u32,
    causality: Causality,
    variability: Variability,
    r: RealVariable,
) -> ScalarVariable {
    ScalarVariable {
        name: name.into(),
        value_reference: vr,
        description: Some(format!("the {name}")),
        causality,
        variability: Some(variability),
        initial: None,
        can_handle_multiple_set_per_time_instant: None,
        kind: VariableType::Real(r),
    }
}

/// Variables (1-based index): 1 time, 2 k, 3 T, 4 u, 5 x (state), 6 der(x), 7 y,
/// 8 counter, 9 flag, 10 label, 11 mode.
pub fn sample() -> ModelDescription {
    use Causality as C;
    use Variability as V;
    let mut vars = vec![
        real(
            "time",
            0,
            C::Independent,
            V::Continuous,
            RealVariable {
                unit: Some("s".into()),
                ..Default::default()
            },
        ),
        real(
            "k",
            1,
            C::Parameter,
            V::Fixed,
            RealVariable {
                start: Some(2.0),
                ..Default::default()
            },
        ),
        real(
            "T",
            2,
            C::Parameter,
            V::Fixed,
            RealVariable {
                start: Some(0.5),
                unit: Some("s".into()),
                min: Some(1e-9),
                ..Default::default()
            },
        ),
        real(
            "u",
            3,
            C::Input,
            V::Continuous,
            RealVariable {
                start: Some(0.0),
                ..Default::default()
            },
        ),
        real(
            "x",
            4,
            C::Output,
            V::Continuous,
            RealVariable {
                start: Some(1.0),
                unit: Some("m".into()),
                display_unit: Some("mm".into()),
                ..Default::default()
            },
        ),
        real(
            "der(x)",
            5,
            C::Local,
            V::Continuous,
            RealVariable {
                derivative: Some(5),
                ..Default::default()
            },
        ),
        real("y", 6, C::Output, V::Continuous, RealVariable::default()),
    ];
    vars[4].initial = Some(Initial::Exact);
    vars.push(ScalarVariable {
        name: "counter".into(),
        value_reference: 0,
        description: None,
        causality: C::Output,
        variability: Some(V::Discrete),
        initial: Some(Initial::Exact),
        can_handle_multiple_set_per_time_instant: None,
        kind: VariableType::Integer(IntegerVariable {
            start: Some(0),
            min: Some(0),
            ..Default::default()
        }),
    });
    vars.push(ScalarVariable {
        name: "flag".into(),
        value_reference: 0,
        description: None,
        causality: C::Parameter,
        variability: Some(V::Fixed),
        initial: None,
        can_handle_multiple_set_per_time_instant: None,
        kind: VariableType::Boolean(BooleanVariable {
            start: Some(true),
            ..Default::default()
        }),
    });
    vars.push(ScalarVariable {
        name: "label".into(),
        value_reference: 0,
        description: Some("text with <markup> & \"quotes\"".into()),
        causality: C::Parameter,
        variability: Some(V::Fixed),
        initial: None,
        can_handle_multiple_set_per_time_instant: None,
        kind: VariableType::String(StringVariable {
            start: Some("a b".into()),
            ..Default::default()
        }),
    });
    vars.push(ScalarVariable {
        name: "mode".into(),
        value_reference: 1,
        description: None,
        causality: C::Parameter,
        variability: Some(V::Tunable),
        initial: None,
        can_handle_multiple_set_per_time_instant: None,
        kind: VariableType::Enumeration(EnumerationVariable {
            declared_type: "Mode".into(),
            start: Some(2),
            ..Default::default()
        }),
    });
    ModelDescription {
        fmi_version: "2.0".into(),
        model_name: "Sample".into(),
        guid: "{00000000-0000-0000-0000-000000000001}".into(),
        description: Some("a sample".into()),
        author: Some("tests".into()),
        version: Some("1.0".into()),
        generation_tool: Some("model-description tests".into()),
        variable_naming_convention: Some(VariableNamingConvention::Structured),
        number_of_event_indicators: Some(0),
        co_simulation: Some(CoSimulation {
            model_identifier: "Sample".into(),
            can_handle_variable_communication_step_size: true,
            can_get_and_set_fmu_state: true,
            can_serialize_fmu_state: true,
            ..Default::default()
        }),
        unit_definitions: UnitDefinitions {
            units: vec![
                Unit::new(
                    "s",
                    BaseUnit {
                        s: Some(1),
                        ..Default::default()
                    },
                ),
                Unit {
                    name: "m".into(),
                    base_unit: Some(BaseUnit {
                        m: Some(1),
                        ..Default::default()
                    }),
                    display_units: vec![DisplayUnit {
                        name: "mm".into(),
                        factor: Some(1000.0),
                        offset: None,
                    }],
                },
            ],
        },
        type_definitions: TypeDefinitions {
            types: vec![SimpleType {
                name: "Mode".into(),
                enumeration: Some(EnumerationType {
                    quantity: None,
                    items: vec![
                        EnumerationItem {
                            name: "off".into(),
                            value: 1,
                            description: None,
                        },
                        EnumerationItem {
                            name: "on".into(),
                            value: 2,
                            description: Some("running".into()),
                        },
                    ],
                }),
                ..Default::default()
            }],
        },
        log_categories: LogCategories {
            categories: vec![
                Category {
                    name: "logEvents".into(),
                    description: Some("events".into()),
                },
                Category {
                    name: "logAll".into(),
                    description: None,
                },
            ],
        },
        default_experiment: Some(DefaultExperiment {
            start_time: Some(0.0),
            stop_time: Some(10.0),
            tolerance: Some(1e-6),
            step_size: Some(1e-3),
        }),
        model_variables: ModelVariables { variables: vars },
        model_structure: ModelStructure {
            outputs: UnknownList {
                unknowns: vec![
                    Unknown::new(5, vec![]),
                    Unknown {
                        index: 7,
                        dependencies: Some(vec![4, 5]),
                        dependencies_kind: Some(vec![
                            DependencyKind::Fixed,
                            DependencyKind::Dependent,
                        ]),
                    },
                    Unknown {
                        index: 8,
                        dependencies: None,
                        dependencies_kind: None,
                    },
                ],
            },
            derivatives: UnknownList {
                unknowns: vec![Unknown::new(6, vec![4, 5])],
            },
            initial_unknowns: UnknownList {
                unknowns: vec![
                    Unknown::new(6, vec![2, 3, 4, 5]),
                    Unknown::new(7, vec![4, 5]),
                ],
            },
        },
        ..Default::default()
    }
}
