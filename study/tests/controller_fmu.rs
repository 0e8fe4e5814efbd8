//! A model's controller FMU: the template's parts with the model as the shipped
//! feedforward, nothing else changed.

use fmu_package::{FmuContents, Platform, documentation, read_fmu, write_fmu};
use model_description::{CoSimulation, ModelDescription};
use pgnn_models::{DEFAULT_FILE, FeedforwardModel};
use pgnn_physics::feedforward::MassFeedforward;
use pgnn_study::StudyError;
use pgnn_study::controller_fmu::{read_template, write_controller_fmu};

fn template(resources: Vec<(String, Vec<u8>)>) -> FmuContents {
    let md = ModelDescription {
        fmi_version: "2.0".into(),
        model_name: "PgnnController".into(),
        guid: "{abc}".into(),
        co_simulation: Some(CoSimulation {
            model_identifier: "PgnnController".into(),
            ..Default::default()
        }),
        ..Default::default()
    };
    FmuContents {
        documentation: Some(documentation(&md, "note")),
        model_description: md,
        binaries: vec![(Platform::Linux64, b"library".to_vec())],
        resources,
    }
}

#[test]
fn the_model_replaces_the_shipped_feedforward_and_nothing_else() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("PgnnController.fmu");
    let original = template(vec![
        ("friction.json".into(), b"{\"kind\": \"friction\"}".to_vec()),
        (DEFAULT_FILE.into(), b"{\"kind\": \"friction\"}".to_vec()),
    ]);
    write_fmu(&path, &original).unwrap();
    let model = FeedforwardModel::Mass(MassFeedforward { m: 19.5, ts: 1e-4 });
    let out = dir.path().join("PgnnController-mass.fmu");
    write_controller_fmu(&read_template(&path).unwrap(), &model, &out).unwrap();
    let written = read_fmu(&out).unwrap();
    assert_eq!(
        written.resource(DEFAULT_FILE),
        Some(model.to_json().as_bytes())
    );
    let mut expected = original.clone();
    expected.set_resource(DEFAULT_FILE, model.to_json().into_bytes());
    assert_eq!(written, expected);
    assert_eq!(written.model_description.guid, "{abc}");
}

#[test]
fn a_template_without_a_shipped_feedforward_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("Other.fmu");
    write_fmu(&path, &template(Vec::new())).unwrap();
    let err = read_template(&path).unwrap_err();
    assert!(matches!(err, StudyError::Setting(_)), "{err}");
    assert!(
        err.to_string().contains("no resources/feedforward.json"),
        "{err}"
    );
}
