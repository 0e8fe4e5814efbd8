//! A valid FMI 3.0 description exercising every part of the model but clocks (fmpy's
//! checks, which the Python test runs on it, do not know that clocks have no `initial`),
//! shared by the tests and the `write_fmi3` example.

use model_description::fmi3::*;

fn var(name: &str, vr: u32, causality: Causality, kind: VariableKind) -> Variable {
    let mut v = Variable::new(name, vr, kind);
    v.causality = causality;
    v.description = Some(format!("the {name}"));
    v
}

fn float64(start: &[f64]) -> VariableKind {
    VariableKind::Float64(FloatAttributes {
        start: start.to_vec(),
        ..Default::default()
    })
}

/// Value references: 0 time, 1 n (structural), 2 k, 3 u (array of n), 4 x (state), 5 der(x),
/// 6 y, 7 gain (calculated), 8 count, 9 limit (Int8), 10 big (UInt64), 11 on, 12 label,
/// 13 blob, 14 mode, 15 ratio (Float32), 16 v (matrix 2x n).
pub fn sample() -> ModelDescription {
    use Causality as C;
    let mut vars = vec![
        var(
            "time",
            0,
            C::Independent,
            VariableKind::Float64(FloatAttributes {
                unit: Some("s".into()),
                ..Default::default()
            }),
        ),
        var(
            "n",
            1,
            C::StructuralParameter,
            VariableKind::UInt64(IntegerAttributes {
                start: vec![3],
                min: Some(1),
                ..Default::default()
            }),
        ),
        var("k", 2, C::Parameter, float64(&[2.0])),
        var("u", 3, C::Input, float64(&[0.0, 1.5, -2.25])),
        var(
            "x",
            4,
            C::Output,
            VariableKind::Float64(FloatAttributes {
                start: vec![1.0],
                unit: Some("m".into()),
                display_unit: Some("mm".into()),
                nominal: Some(1e-3),
                min: Some(f64::NEG_INFINITY),
                ..Default::default()
            }),
        ),
        var(
            "der(x)",
            5,
            C::Local,
            VariableKind::Float64(FloatAttributes {
                derivative: Some(4),
                ..Default::default()
            }),
        ),
        var("y", 6, C::Output, float64(&[])),
        var("gain", 7, C::CalculatedParameter, float64(&[])),
        var(
            "count",
            8,
            C::Output,
            VariableKind::Int32(IntegerAttributes {
                start: vec![0],
                min: Some(0),
                ..Default::default()
            }),
        ),
        var(
            "limit",
            9,
            C::Parameter,
            VariableKind::Int8(IntegerAttributes {
                start: vec![-128],
                ..Default::default()
            }),
        ),
        var(
            "big",
            10,
            C::Parameter,
            VariableKind::UInt64(IntegerAttributes {
                start: vec![u64::MAX],
                ..Default::default()
            }),
        ),
        var(
            "on",
            11,
            C::Parameter,
            VariableKind::Boolean { start: vec![true] },
        ),
        var(
            "label",
            12,
            C::Parameter,
            VariableKind::String {
                start: vec!["text with <markup> & \"quotes\"".into()],
            },
        ),
        var(
            "blob",
            13,
            C::Parameter,
            VariableKind::Binary(BinaryAttributes {
                mime_type: Some("application/json".into()),
                max_size: Some(64),
                start: vec![b"{}".to_vec()],
            }),
        ),
        var(
            "mode",
            14,
            C::Parameter,
            VariableKind::Enumeration(IntegerAttributes {
                start: vec![2],
                ..Default::default()
            }),
        ),
        var(
            "ratio",
            15,
            C::Input,
            VariableKind::Float32(FloatAttributes {
                start: vec![0.25],
                max: Some(1.0),
                ..Default::default()
            }),
        ),
        var("v", 16, C::Output, float64(&[])),
    ];
    let at =
        |vars: &mut Vec<Variable>, name: &str| vars.iter().position(|v| v.name == name).unwrap();
    let i = at(&mut vars, "n");
    vars[i].variability = Some(Variability::Tunable);
    for (name, variability) in [
        ("k", Variability::Fixed),
        ("gain", Variability::Fixed),
        ("limit", Variability::Fixed),
        ("big", Variability::Fixed),
        ("on", Variability::Tunable),
        ("label", Variability::Fixed),
        ("blob", Variability::Fixed),
        ("mode", Variability::Tunable),
        ("count", Variability::Discrete),
    ] {
        let i = at(&mut vars, name);
        vars[i].variability = Some(variability);
    }
    for name in ["x", "count"] {
        let i = at(&mut vars, name);
        vars[i].initial = Some(Initial::Exact);
    }
    let i = at(&mut vars, "x");
    vars[i].aliases = vec![Alias {
        name: "position".into(),
        description: Some("x by another name".into()),
        display_unit: Some("mm".into()),
    }];
    let i = at(&mut vars, "u");
    vars[i].dimensions = vec![Dimension::structural(1)];
    let i = at(&mut vars, "v");
    vars[i].dimensions = vec![Dimension::fixed(2), Dimension::structural(1)];
    let i = at(&mut vars, "mode");
    vars[i].declared_type = Some("Mode".into());
    let i = at(&mut vars, "y");
    vars[i].declared_type = Some("Length".into());
    vars[i].intermediate_update = Some(false);

    ModelDescription {
        fmi_version: "3.0".into(),
        model_name: "Sample".into(),
        instantiation_token: "{00000000-0000-0000-0000-000000000003}".into(),
        description: Some("a sample".into()),
        author: Some("tests".into()),
        version: Some("1.0".into()),
        copyright: Some("none".into()),
        license: Some("MIT OR Apache-2.0".into()),
        generation_tool: Some("model-description tests".into()),
        generation_date_and_time: Some("2024-01-15T10:00:00Z".into()),
        variable_naming_convention: Some(VariableNamingConvention::Structured),
        co_simulation: Some(CoSimulation {
            model_identifier: "Sample".into(),
            can_handle_variable_communication_step_size: true,
            can_get_and_set_fmu_state: true,
            can_serialize_fmu_state: true,
            fixed_internal_step_size: Some(1e-4),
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
            types: vec![
                TypeDefinition {
                    name: "Length".into(),
                    description: None,
                    kind: TypeKind::Float64(FloatType {
                        quantity: Some("Length".into()),
                        unit: Some("m".into()),
                        ..Default::default()
                    }),
                },
                TypeDefinition {
                    name: "Mode".into(),
                    description: Some("operating mode".into()),
                    kind: TypeKind::Enumeration {
                        quantity: None,
                        min: None,
                        max: None,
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
                    },
                },
            ],
        },
        log_categories: LogCategories {
            categories: vec![Category {
                name: "logEvents".into(),
                description: Some("events".into()),
            }],
        },
        default_experiment: Some(DefaultExperiment {
            start_time: Some(0.0),
            stop_time: Some(10.0),
            tolerance: Some(1e-6),
            step_size: Some(1e-3),
        }),
        model_variables: ModelVariables { variables: vars },
        model_structure: ModelStructure {
            outputs: vec![
                Unknown::new(4, vec![]),
                Unknown {
                    value_reference: 6,
                    dependencies: Some(vec![3, 4]),
                    dependencies_kind: Some(vec![
                        DependencyKind::Dependent,
                        DependencyKind::Dependent,
                    ]),
                },
                Unknown::on_all(8),
                Unknown::new(16, vec![3]),
            ],
            continuous_state_derivatives: vec![Unknown::new(5, vec![3, 4])],
            initial_unknowns: vec![
                Unknown::new(5, vec![2, 3]),
                Unknown::on_all(6),
                Unknown::on_all(7),
                Unknown::on_all(16),
            ],
            ..Default::default()
        },
        ..Default::default()
    }
}
