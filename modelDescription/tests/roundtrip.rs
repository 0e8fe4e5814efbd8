//! Written and parsed by the same types: to_xml then from_xml gives back the same value.

mod common;

use model_description::ModelDescription;

#[test]
fn sample_round_trips_through_xml() {
    let md = common::sample();
    let xml = md.to_xml().unwrap();
    assert!(xml.starts_with("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<fmiModelDescription"));
    let back = ModelDescription::from_xml(&xml).unwrap();
    assert_eq!(back, md);
    assert_eq!(back.to_xml().unwrap(), xml, "writing is deterministic");
}

#[test]
fn xml_is_pretty_printed_with_expected_attributes() {
    let xml = common::sample().to_xml().unwrap();
    println!("{xml}");
    assert!(xml.contains("\n  <CoSimulation modelIdentifier=\"Sample\""));
    assert!(xml.contains("canRunAsynchronuously=\"false\""));
    assert!(xml.contains("canGetAndSetFMUstate=\"true\""));
    assert!(xml.contains("tolerance=\"1e-6\""));
    assert!(xml.contains("<Unknown index=\"5\" dependencies=\"\"/>"));
    assert!(xml.contains("dependencies=\"4 5\" dependenciesKind=\"fixed dependent\""));
    assert!(xml.contains("<Unknown index=\"8\"/>"));
    assert!(xml.contains("text with &lt;markup&gt; &amp; &quot;quotes&quot;"));
    assert!(xml.contains("<Real start=\"2\"/>"));
    assert!(xml.contains("<Enumeration declaredType=\"Mode\" start=\"2\"/>"));
    assert!(xml.contains("<BaseUnit m=\"1\"/>"));
}

#[test]
fn empty_dependencies_differ_from_absent_ones() {
    let md = ModelDescription::from_xml(&common::sample().to_xml().unwrap()).unwrap();
    let outputs = &md.model_structure.outputs.unknowns;
    assert_eq!(outputs[0].dependencies, Some(vec![]));
    assert_eq!(outputs[2].dependencies, None);
}

#[test]
fn missing_type_element_is_a_parse_error() {
    let xml = r#"<?xml version="1.0"?><fmiModelDescription fmiVersion="2.0" modelName="m" guid="g">
      <ModelVariables><ScalarVariable name="a" valueReference="0"/></ModelVariables>
    </fmiModelDescription>"#;
    let err = ModelDescription::from_xml(xml).unwrap_err().to_string();
    assert!(err.contains("\"a\" has no type element"), "{err}");
}
