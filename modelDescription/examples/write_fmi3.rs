//! Writes FMI 3.0 descriptions into the folder given as the argument, for the Python test
//! that validates them against the standard's XML schema and fmpy's checks
//! (`tests/test_fmi3_model_description.py`): `sample.xml`, the description of the crate's
//! tests with every modelled part, and `from_fmi2.xml`, an FMI 2.0 description of the kind
//! the export layer writes converted by `from_fmi2`.

#[path = "../tests/fmi3_common/mod.rs"]
mod fmi3_common;

use model_description as md;

/// A small FMI 2.0 co-simulation description with value references unique across types.
fn fmi2_description() -> md::ModelDescription {
    let real = |name: &str, vr, causality, variability, start| md::ScalarVariable {
        name: name.into(),
        value_reference: vr,
        description: None,
        causality,
        variability: Some(variability),
        initial: None,
        can_handle_multiple_set_per_time_instant: None,
        kind: md::VariableType::Real(md::RealVariable {
            start,
            ..Default::default()
        }),
    };
    md::ModelDescription {
        fmi_version: "2.0".into(),
        model_name: "Gain".into(),
        guid: "{00000000-0000-0000-0000-000000000002}".into(),
        co_simulation: Some(md::CoSimulation {
            model_identifier: "Gain".into(),
            can_handle_variable_communication_step_size: true,
            can_get_and_set_fmu_state: true,
            can_serialize_fmu_state: true,
            can_not_use_memory_management_functions: true,
            ..Default::default()
        }),
        unit_definitions: md::UnitDefinitions {
            units: vec![md::Unit::new(
                "s",
                md::BaseUnit {
                    s: Some(1),
                    ..Default::default()
                },
            )],
        },
        model_variables: md::ModelVariables {
            variables: vec![
                real(
                    "k",
                    0,
                    md::Causality::Parameter,
                    md::Variability::Fixed,
                    Some(2.0),
                ),
                real(
                    "u",
                    1,
                    md::Causality::Input,
                    md::Variability::Continuous,
                    Some(0.0),
                ),
                real(
                    "y",
                    2,
                    md::Causality::Output,
                    md::Variability::Continuous,
                    None,
                ),
            ],
        },
        model_structure: md::ModelStructure {
            outputs: md::UnknownList {
                unknowns: vec![md::Unknown::new(3, vec![2])],
            },
            initial_unknowns: md::UnknownList {
                unknowns: vec![md::Unknown::new(3, vec![1, 2])],
            },
            ..Default::default()
        },
        ..Default::default()
    }
}

fn main() {
    let dir = std::env::args()
        .nth(1)
        .expect("usage: write_fmi3 <output folder>");
    let dir = std::path::Path::new(&dir);
    std::fs::create_dir_all(dir).unwrap();
    let converted = md::fmi3::ModelDescription::from_fmi2(&fmi2_description()).unwrap();
    for (name, description) in [
        ("sample.xml", fmi3_common::sample()),
        ("from_fmi2.xml", converted),
    ] {
        if let Err(problems) = description.validate() {
            panic!("{name} is not valid: {problems:?}");
        }
        std::fs::write(dir.join(name), description.to_xml().unwrap()).unwrap();
    }
}
