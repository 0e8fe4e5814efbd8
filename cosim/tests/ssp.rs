//! SSP reading, writing, validation and loading, with the C test FMU as components.

mod common;

use std::path::Path;

use pgnn_cosim::algorithm::GaussSeidel;
use pgnn_cosim::execution::{Execution, Experiment};
use pgnn_cosim::observer::MemoryObserver;
use pgnn_cosim::ssp::model::{Component, Connectors, DefaultExperiment};
use pgnn_cosim::ssp::{
    ConnectorKind, LoadOptions, SspConnection, SspConnector, SystemStructure, load, parse_ssd,
    write_ssp,
};
use pgnn_cosim::{Error, Value, ValueType};

/// a.y -> b.u over two instances of the C FMU, a driven by a constant input.
fn two_lags(source: &str) -> SystemStructure {
    let mut ssd = SystemStructure::new("TwoLags");
    let lag = |name: &str| Component {
        name: name.into(),
        source: source.into(),
        connectors: Connectors {
            connectors: vec![
                SspConnector::new("u", ConnectorKind::Input, ValueType::Real),
                SspConnector::new("y", ConnectorKind::Output, ValueType::Real),
                SspConnector::new("z", ConnectorKind::Output, ValueType::Real),
                SspConnector::new("missing", ConnectorKind::Input, ValueType::Real),
            ],
        },
        ..Default::default()
    };
    ssd.system.elements.components = vec![lag("a"), lag("b")];
    ssd.system.connections.connections = vec![SspConnection::new(("a", "y"), ("b", "u"))];
    ssd.default_experiment = Some(DefaultExperiment {
        start_time: Some(0.0),
        stop_time: Some(0.2),
    });
    ssd
}

const HAND_WRITTEN: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"
    xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon"
    xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" version="1.0" name="Hand">
  <ssd:System name="Hand">
    <ssd:ParameterBindings>
      <ssd:ParameterBinding>
        <ssd:ParameterValues>
          <ssv:ParameterSet version="1.0" name="system">
            <ssv:Parameters>
              <ssv:Parameter name="b.T"><ssv:Integer value="1"/></ssv:Parameter>
            </ssv:Parameters>
          </ssv:ParameterSet>
        </ssd:ParameterValues>
      </ssd:ParameterBinding>
    </ssd:ParameterBindings>
    <ssd:Elements>
      <ssd:Component name="a" type="application/x-fmu-sharedlibrary" source="fmus/First%20Order.fmu">
        <ssd:Connectors>
          <ssd:Connector name="y" kind="output"><ssc:Real/></ssd:Connector>
        </ssd:Connectors>
        <ssd:ParameterBindings>
          <ssd:ParameterBinding source="a.ssv" prefix="a."/>
        </ssd:ParameterBindings>
      </ssd:Component>
      <ssd:Component name="b" source="fmus/First%20Order.fmu">
        <ssd:Connectors>
          <ssd:Connector name="u" kind="input"/>
        </ssd:Connectors>
        <ssd:ParameterBindings>
          <ssd:ParameterBinding>
            <ssd:ParameterValues>
              <ssv:ParameterSet version="1.0" name="b">
                <ssv:Parameters>
                  <ssv:Parameter name="k"><ssv:Real value="3"/></ssv:Parameter>
                  <ssv:Parameter name="label"><ssv:String value="second"/></ssv:Parameter>
                </ssv:Parameters>
              </ssv:ParameterSet>
            </ssd:ParameterValues>
          </ssd:ParameterBinding>
        </ssd:ParameterBindings>
      </ssd:Component>
    </ssd:Elements>
    <ssd:Connections>
      <ssd:Connection startElement="a" startConnector="y" endElement="b" endConnector="u"/>
    </ssd:Connections>
  </ssd:System>
  <ssd:DefaultExperiment startTime="0.5" stopTime="1.5"/>
</ssd:SystemStructureDescription>
"#;

const A_SSV: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<ssv:ParameterSet xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" version="1.0" name="a">
  <ssv:Parameters>
    <ssv:Parameter name="a.u"><ssv:Real value="2.0"/></ssv:Parameter>
    <ssv:Parameter name="a.T"><ssv:Real value="0.05"/></ssv:Parameter>
    <ssv:Parameter name="a.hold"><ssv:Boolean value="false"/></ssv:Parameter>
  </ssv:Parameters>
</ssv:ParameterSet>
"#;

#[test]
fn a_hand_written_ssd_beside_its_fmus_loads_with_every_kind_of_binding() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("fmus")).unwrap();
    common::first_order_fmu_named(&dir.path().join("fmus"), "First Order.fmu");
    std::fs::write(dir.path().join("a.ssv"), A_SSV).unwrap();
    let ssd_path = dir.path().join("Hand.ssd");
    std::fs::write(&ssd_path, HAND_WRITTEN).unwrap();

    let mut loaded = load(&ssd_path, &LoadOptions::default()).unwrap();
    assert_eq!(loaded.name, "Hand");
    assert_eq!(
        (loaded.start_time, loaded.stop_time),
        (Some(0.5), Some(1.5))
    );
    assert_eq!(loaded.fmus.len(), 1, "one FMU opened for both components");
    let got: Vec<(String, Value)> = loaded
        .parameters
        .iter()
        .map(|(v, x)| (v.name.clone(), x.clone()))
        .collect();
    assert_eq!(
        got,
        [
            ("b.T".to_owned(), Value::Real(1.0)),
            ("a.u".to_owned(), Value::Real(2.0)),
            ("a.T".to_owned(), Value::Real(0.05)),
            ("a.hold".to_owned(), Value::Boolean(false)),
            ("b.k".to_owned(), Value::Real(3.0)),
            ("b.label".to_owned(), Value::String("second".into())),
        ]
    );
    let system = &mut loaded.system;
    let columns = vec![
        system.resolve("a.y").unwrap(),
        system.resolve("b.label").unwrap(),
    ];
    let mut memory = MemoryObserver::new(columns, 1);
    let mut gs = GaussSeidel::new();
    let experiment = Experiment {
        start: 0.5,
        stop: 1.5,
        step: 0.01,
    };
    let mut exec = Execution::new(system, &mut gs, experiment);
    exec.start_values = loaded.parameters.clone();
    exec.observers.push(&mut memory);
    exec.run().unwrap();
    let a = memory.real_column(0);
    let elapsed = 1.0;
    let exact = common::first_order_exact(1.0, 2.0, 0.05, 0.0, elapsed);
    assert!((a[a.len() - 1] - exact).abs() < 1e-12);
    assert_eq!(memory.rows[0][1], Value::String("second".into()));
}

#[test]
fn a_packed_ssp_runs_like_its_parts() {
    let dir = tempfile::tempdir().unwrap();
    let fmu = common::first_order_fmu(dir.path());
    let mut ssd = two_lags("resources/FirstOrder.fmu");
    // The SSD declares a connector "missing" that is never connected: harmless.
    ssd.system.elements.components[0]
        .parameter_bindings
        .bindings
        .push(pgnn_cosim::ssp::model::ParameterBinding {
            values: Some(pgnn_cosim::ssp::model::ParameterValues {
                parameter_set: pgnn_cosim::ssp::ParameterSet::new("a", &[("u", Value::Real(1.0))]),
            }),
            ..Default::default()
        });
    let ssp = dir.path().join("TwoLags.ssp");
    write_ssp(&ssp, &ssd, &[("resources/FirstOrder.fmu", &fmu)]).unwrap();
    let mut loaded = load(&ssp, &LoadOptions::default()).unwrap();
    assert_eq!(loaded.system.connections().len(), 1);
    assert_eq!(loaded.stop_time, Some(0.2));
    let columns = vec![
        loaded.system.resolve("a.y").unwrap(),
        loaded.system.resolve("b.y").unwrap(),
    ];
    let mut memory = MemoryObserver::new(columns, 1);
    let mut gs = GaussSeidel::new();
    let mut exec = Execution::new(
        &mut loaded.system,
        &mut gs,
        Experiment {
            start: 0.0,
            stop: 0.2,
            step: 0.01,
        },
    );
    exec.start_values = loaded.parameters.clone();
    exec.observers.push(&mut memory);
    exec.run().unwrap();
    let (a, b) = (memory.real_column(0), memory.real_column(1));
    // b follows a: exact discrete recurrence with b.u = a.y at each point.
    let e = (-0.01f64 / 0.1).exp();
    let (mut xa, mut xb) = (0.0f64, 0.0f64);
    for n in 0..a.len() {
        assert!(
            (a[n] - xa).abs() < 1e-14 && (b[n] - xb).abs() < 1e-14,
            "step {n}"
        );
        let ub = xa;
        xa = 1.0 + (xa - 1.0) * e;
        xb = ub + (xb - ub) * e;
    }
    assert!(b[20] > 0.1);
}

fn load_err(ssd: &SystemStructure) -> Error {
    let dir = tempfile::tempdir().unwrap();
    common::first_order_fmu(dir.path());
    let path = dir.path().join("System.ssd");
    std::fs::write(&path, ssd.to_xml().unwrap()).unwrap();
    load(&path, &LoadOptions::default()).unwrap_err()
}

#[test]
fn a_connection_to_a_variable_the_fmu_lacks_names_the_connection() {
    let mut ssd = two_lags("FirstOrder.fmu");
    ssd.system
        .connections
        .connections
        .push(SspConnection::new(("a", "z"), ("b", "missing")));
    assert_eq!(
        load_err(&ssd).to_string(),
        "connection a.z -> b.missing: b has no variable \"missing\""
    );
}

#[test]
fn a_connection_to_an_undeclared_connector_or_component_is_an_error() {
    let mut ssd = two_lags("FirstOrder.fmu");
    ssd.system
        .connections
        .connections
        .push(SspConnection::new(("a", "nope"), ("b", "u")));
    assert_eq!(
        load_err(&ssd).to_string(),
        "connection a.nope -> b.u: component \"a\" has no connector \"nope\""
    );
    let mut ssd = two_lags("FirstOrder.fmu");
    ssd.system.connections.connections[0] = SspConnection::new(("a", "y"), ("c", "u"));
    assert_eq!(
        load_err(&ssd).to_string(),
        "connection a.y -> c.u: no component named \"c\""
    );
}

#[test]
fn connecting_two_outputs_or_two_inputs_or_driving_an_input_twice_is_an_error() {
    let mut ssd = two_lags("FirstOrder.fmu");
    ssd.system
        .connections
        .connections
        .push(SspConnection::new(("a", "z"), ("b", "y")));
    assert_eq!(
        load_err(&ssd).to_string(),
        "connection a.z -> b.y: connects two outputs"
    );
    let mut ssd = two_lags("FirstOrder.fmu");
    ssd.system
        .connections
        .connections
        .push(SspConnection::new(("a", "u"), ("b", "missing")));
    assert_eq!(
        load_err(&ssd).to_string(),
        "connection a.u -> b.missing: connects two inputs"
    );
    let mut ssd = two_lags("FirstOrder.fmu");
    ssd.system
        .connections
        .connections
        .push(SspConnection::new(("a", "z"), ("b", "u")));
    assert_eq!(
        load_err(&ssd).to_string(),
        "connection a.z -> b.u: b.u is driven by more than one connection"
    );
}

#[test]
fn a_binding_naming_an_unknown_parameter_is_an_error() {
    let mut ssd = two_lags("FirstOrder.fmu");
    ssd.system.elements.components[1]
        .parameter_bindings
        .bindings
        .push(pgnn_cosim::ssp::model::ParameterBinding {
            values: Some(pgnn_cosim::ssp::model::ParameterValues {
                parameter_set: pgnn_cosim::ssp::ParameterSet::new(
                    "set1",
                    &[("gain", Value::Real(1.0))],
                ),
            }),
            ..Default::default()
        });
    let msg = load_err(&ssd).to_string();
    assert!(
        msg.ends_with("parameter set \"set1\": b has no variable \"gain\""),
        "{msg}"
    );
}

#[test]
fn broken_ssp_files_are_clear_errors() {
    let dir = tempfile::tempdir().unwrap();
    let corrupt = dir.path().join("Corrupt.ssp");
    std::fs::write(&corrupt, b"not a zip").unwrap();
    let err = load(&corrupt, &LoadOptions::default()).unwrap_err();
    assert!(
        err.to_string()
            .contains("Corrupt.ssp is not a readable zip archive"),
        "{err}"
    );

    let empty = dir.path().join("Empty.ssp");
    let mut zip = zip::ZipWriter::new(std::fs::File::create(&empty).unwrap());
    zip.start_file("readme.txt", zip::write::SimpleFileOptions::default())
        .unwrap();
    zip.finish().unwrap();
    let err = load(&empty, &LoadOptions::default()).unwrap_err();
    assert!(
        err.to_string()
            .contains("Empty.ssp holds no SystemStructure.ssd"),
        "{err}"
    );

    let bad_xml = dir.path().join("Bad.ssd");
    std::fs::write(
        &bad_xml,
        "<ssd:SystemStructureDescription name=\"x\"><ssd:System",
    )
    .unwrap();
    let err = load(&bad_xml, &LoadOptions::default()).unwrap_err();
    assert!(matches!(err, Error::Xml { .. }), "{err}");

    let mut ssd = two_lags("FirstOrder.fmu");
    ssd.system.elements.components[1].source = "Elsewhere.fmu".into();
    let err = load_err(&ssd);
    assert!(err.to_string().contains("Elsewhere.fmu: "), "{err}");
}

#[test]
fn a_written_ssd_parses_back_to_the_same_system() {
    let ssd = two_lags("resources/FirstOrder.fmu");
    let xml = ssd.to_xml().unwrap();
    for part in [
        r#"xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription""#,
        r#"<ssd:Component name="a" source="resources/FirstOrder.fmu">"#,
        r#"<ssd:Connector name="u" kind="input">"#,
        "<ssc:Real/>",
        r#"<ssd:Connection startElement="a" startConnector="y" endElement="b" endConnector="u"/>"#,
        r#"<ssd:DefaultExperiment startTime="0" stopTime="0.2"/>"#,
    ] {
        assert!(xml.contains(part), "{part} missing in\n{xml}");
    }
    assert_eq!(parse_ssd(&xml, Path::new("x.ssd")).unwrap(), ssd);
}

#[test]
fn write_ssp_refuses_a_component_whose_fmu_is_not_packed() {
    let dir = tempfile::tempdir().unwrap();
    let fmu = common::first_order_fmu(dir.path());
    let out = dir.path().join("TwoLags.ssp");
    let err = write_ssp(
        &out,
        &two_lags("resources/FirstOrder.fmu"),
        &[("resources/Other.fmu", &fmu)],
    )
    .unwrap_err();
    assert!(
        err.to_string().contains("component \"a\" has source \"resources/FirstOrder.fmu\", which is not among the packed files"),
        "{err}"
    );
}
