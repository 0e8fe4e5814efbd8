//! The loop topology and `ClmLoop.ssp` written from it (what `cargo xtask fmu` writes and
//! `tests/test_masters.py` runs in other tools).

use std::io::Read;
use std::path::Path;

use pgnn_cosim::ssp::parse_ssd;
use pgnn_plant_loop::LoopTopology;
use pgnn_plant_loop::ssp::{clm_loop_ssd, loop_ssd, write_clm_loop_ssp};

#[test]
fn the_clm_loop_ssd_round_trips_and_says_what_xtask_needs() {
    let ssd = clm_loop_ssd(4.0);
    let xml = ssd.to_xml().unwrap();
    for part in [
        r#"xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription""#,
        r#"name="ClmLoop">"#,
        r#"<ssd:Component name="plant" type="application/x-fmu-sharedlibrary" source="resources/ClmPlant.fmu">"#,
        r#"<ssd:Component name="controller" type="application/x-fmu-sharedlibrary" source="resources/PgnnController.fmu">"#,
        r#"<ssd:Connector name="u" kind="input">"#,
        "<ssc:Real/>",
        r#"<ssd:Connection startElement="plant" startConnector="y" endElement="controller" endConnector="y"/>"#,
        r#"<ssd:Connection startElement="controller" startConnector="u" endElement="plant" endConnector="u"/>"#,
        r#"<ssd:DefaultExperiment startTime="0" stopTime="4"/>"#,
    ] {
        assert!(xml.contains(part), "{part} missing in\n{xml}");
    }
    assert_eq!(parse_ssd(&xml, Path::new("x.ssd")).unwrap(), ssd);
}

#[test]
fn write_clm_loop_ssp_packs_both_fmus_and_the_ssd() {
    let dir = tempfile::tempdir().unwrap();
    let (plant, controller) = (dir.path().join("p.fmu"), dir.path().join("c.fmu"));
    std::fs::write(&plant, b"plant bytes").unwrap();
    std::fs::write(&controller, b"controller bytes").unwrap();
    let out = dir.path().join("ClmLoop.ssp");
    write_clm_loop_ssp(&out, &plant, &controller, 3.934).unwrap();
    let mut zip = zip::ZipArchive::new(std::fs::File::open(&out).unwrap()).unwrap();
    let mut names: Vec<String> = zip.file_names().map(str::to_owned).collect();
    names.sort();
    assert_eq!(
        names,
        [
            "SystemStructure.ssd",
            "resources/ClmPlant.fmu",
            "resources/PgnnController.fmu"
        ]
    );
    let mut packed = Vec::new();
    zip.by_name("resources/PgnnController.fmu")
        .unwrap()
        .read_to_end(&mut packed)
        .unwrap();
    assert_eq!(packed, b"controller bytes");
    let mut xml = String::new();
    zip.by_name("SystemStructure.ssd")
        .unwrap()
        .read_to_string(&mut xml)
        .unwrap();
    assert_eq!(parse_ssd(&xml, &out).unwrap(), clm_loop_ssd(3.934));
    assert!(xml.contains(r#"stopTime="3.934""#), "{xml}");
}

#[test]
fn a_plant_with_other_names_gets_the_same_loop_under_its_names() {
    let topology = LoopTopology {
        plant_input: "F".into(),
        plant_output: "x".into(),
    };
    let connections: Vec<(String, String)> = topology
        .connections()
        .iter()
        .map(|(a, b)| (a.to_string(), b.to_string()))
        .collect();
    assert_eq!(
        connections,
        [
            ("plant.x".to_string(), "controller.y".to_string()),
            ("controller.u".to_string(), "plant.F".to_string())
        ]
    );
    assert_eq!(topology.plant_position().to_string(), "plant.x");
    let xml = loop_ssd(
        &topology,
        "MyLoop",
        "resources/Mine.fmu",
        "resources/C.fmu",
        1.0,
    )
    .to_xml()
    .unwrap();
    for part in [
        r#"<ssd:Connector name="F" kind="input">"#,
        r#"<ssd:Connector name="x" kind="output">"#,
        r#"<ssd:Connection startElement="plant" startConnector="x" endElement="controller" endConnector="y"/>"#,
        r#"<ssd:Connection startElement="controller" startConnector="u" endElement="plant" endConnector="F"/>"#,
    ] {
        assert!(xml.contains(part), "{part} missing in\n{xml}");
    }
}
