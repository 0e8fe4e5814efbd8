//! Hostile and careless FMUs and SSPs (docs/hostile_input.md: "archive escape", "crash on a crafted
//! size", "unbounded reads", "accepted nonsense"): each is refused with an error that
//! names the problem, before anything outside the archive or folder is read or loaded.
//! A sentinel file outside holds a secret that would appear in a message if it were read,
//! and a copy of the real binary outside would load if it were followed.

mod common;

use std::path::{Path, PathBuf};

use common::{FIRST_ORDER_XML, first_order_binary, first_order_fmu};
use pgnn_cosim::import::{Fmu, OpenOptions};
use pgnn_cosim::ssp::model::{Component, Connectors, DefaultExperiment, ParameterBinding};
use pgnn_cosim::ssp::{
    ConnectorKind, LoadOptions, SourceOptions, SspConnection, SspConnector, SystemStructure, load,
};
use pgnn_cosim::{Error, ValueType};
use untrusted_input::Limits;
use untrusted_input::craft::{RawEntry, raw_zip};

const SECRET: &str = "SECRET-SENTINEL-7f3a";

/// A folder `outside/` beside the test's files, with a secret file and a copy of the
/// real binary (what a link or `..` would reach).
fn outside(dir: &Path) -> (PathBuf, PathBuf) {
    let out = dir.join("outside");
    std::fs::create_dir_all(&out).unwrap();
    let secret = out.join("secret.xml");
    std::fs::write(&secret, SECRET).unwrap();
    let lib = out.join("first_order.so");
    std::fs::copy(first_order_binary(), &lib).unwrap();
    (secret, lib)
}

fn binary_bytes() -> Vec<u8> {
    std::fs::read(first_order_binary()).unwrap()
}

fn crafted_fmu(dir: &Path, name: &str, entries: &[RawEntry]) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, raw_zip(entries)).unwrap();
    p
}

fn open_err(path: &Path) -> String {
    Fmu::open(path).unwrap_err().to_string()
}

#[test]
fn a_linked_binary_or_model_description_is_refused_unread() {
    let dir = tempfile::tempdir().unwrap();
    let (secret, lib) = outside(dir.path());
    let md = RawEntry::file("modelDescription.xml", FIRST_ORDER_XML.as_bytes());
    let linked_lib = crafted_fmu(
        dir.path(),
        "LinkedLib.fmu",
        &[
            md.clone(),
            RawEntry::symlink("binaries/linux64/first_order.so", lib.to_str().unwrap()),
        ],
    );
    let err = open_err(&linked_lib);
    assert!(
        err.contains("LinkedLib.fmu: entry \"binaries/linux64/first_order.so\" refused: it is a symbolic link"),
        "{err}"
    );
    let linked_md = crafted_fmu(
        dir.path(),
        "LinkedMd.fmu",
        &[
            RawEntry::symlink("modelDescription.xml", secret.to_str().unwrap()),
            RawEntry::file("binaries/linux64/first_order.so", &binary_bytes()),
        ],
    );
    let err = open_err(&linked_md);
    assert!(err.contains("it is a symbolic link"), "{err}");
    assert!(!err.contains(SECRET), "the outside file was read: {err}");
    // The 16 TB link of the issue: refused for what it is, no allocation.
    let huge = crafted_fmu(
        dir.path(),
        "Huge.fmu",
        &[
            md,
            RawEntry::symlink("resources/big", "/dev/zero").declaring(16 << 40),
        ],
    );
    assert!(open_err(&huge).contains("it is a symbolic link"));
}

#[test]
fn duplicate_and_escaping_entries_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let md = RawEntry::file("modelDescription.xml", FIRST_ORDER_XML.as_bytes());
    let bin = RawEntry::file("binaries/linux64/first_order.so", &binary_bytes());
    let twice = crafted_fmu(
        dir.path(),
        "Twice.fmu",
        &[
            md.clone(),
            bin.clone(),
            RawEntry::file("modelDescription.xml", b"<x/>"),
        ],
    );
    assert!(
        open_err(&twice).contains("\"modelDescription.xml\" refused: the archive holds it twice")
    );
    let escape = crafted_fmu(
        dir.path(),
        "Escape.fmu",
        &[md, bin, RawEntry::file("../escaped.txt", b"x")],
    );
    assert!(open_err(&escape).contains("\"../escaped.txt\" refused: the name has a \"..\" part"));
    assert!(!dir.path().join("escaped.txt").exists());
}

fn with_identifier(identifier: &str) -> String {
    FIRST_ORDER_XML.replace(
        "modelIdentifier=\"first_order\"",
        &format!("modelIdentifier=\"{identifier}\""),
    )
}

#[test]
fn a_model_identifier_must_be_a_plain_file_name() {
    let dir = tempfile::tempdir().unwrap();
    outside(dir.path());
    for (identifier, why) in [
        ("../../../outside/first_order", "it holds a path separator"),
        ("", "it is empty"),
        ("..", "\"..\" names a folder"),
    ] {
        let xml = with_identifier(identifier);
        let fmu = crafted_fmu(
            dir.path(),
            "Ident.fmu",
            &[
                RawEntry::file("modelDescription.xml", xml.as_bytes()),
                RawEntry::file("binaries/linux64/first_order.so", &binary_bytes()),
            ],
        );
        let err = open_err(&fmu);
        assert!(
            err.contains(&format!(
                "modelIdentifier \"{identifier}\" is not a plain file name: {why}"
            )),
            "{identifier:?}: {err}"
        );
    }
}

#[test]
fn a_binary_for_another_machine_is_named_as_such() {
    let dir = tempfile::tempdir().unwrap();
    let mut bytes = binary_bytes();
    // e_machine: AArch64 (183).
    bytes[18..20].copy_from_slice(&183u16.to_le_bytes());
    let fmu = crafted_fmu(
        dir.path(),
        "Arm.fmu",
        &[
            RawEntry::file("modelDescription.xml", FIRST_ORDER_XML.as_bytes()),
            RawEntry::file("binaries/linux64/first_order.so", &bytes),
        ],
    );
    let err = open_err(&fmu);
    assert!(
        err.contains("Arm.fmu: binaries/linux64/first_order.so is not an x86-64 ELF shared object (found ELF 64-bit AArch64 shared object)"),
        "{err}"
    );
    let fmu = crafted_fmu(
        dir.path(),
        "Windows.fmu",
        &[
            RawEntry::file("modelDescription.xml", FIRST_ORDER_XML.as_bytes()),
            RawEntry::file("binaries/linux64/first_order.so", b"MZ\x90\0\x03\0\0\0"),
        ],
    );
    assert!(open_err(&fmu).contains("(found a Windows PE file)"));
}

#[test]
fn text_files_are_read_with_a_cap_and_quoted_in_excerpts() {
    let dir = tempfile::tempdir().unwrap();
    let fmu = first_order_fmu(dir.path());
    let small = OpenOptions {
        limits: Limits {
            max_text_size: 1024,
            ..Limits::default()
        },
        ..OpenOptions::default()
    };
    let err = Fmu::open_with(&fmu, &small).unwrap_err().to_string();
    assert!(
        err.contains("modelDescription.xml: the file holds")
            && err
                .contains("past the max-text-size limit of 1 KiB (raise it with --max-text-size)"),
        "{err}"
    );
    // A parse error that would echo a 4 MiB attribute quotes an excerpt.
    let long = FIRST_ORDER_XML.replacen(
        "causality=\"input\"",
        &format!("causality=\"{}\"", "x".repeat(4 << 20)),
        1,
    );
    let fmu = crafted_fmu(
        dir.path(),
        "Long.fmu",
        &[RawEntry::file("modelDescription.xml", long.as_bytes())],
    );
    let err = open_err(&fmu);
    assert!(
        err.contains("invalid modelDescription.xml"),
        "{}",
        &err[..200]
    );
    assert!(err.len() < 1000, "{} bytes of message", err.len());
}

/// One lag whose component `source` is `source`, in a folder SSD `dir/Sys.ssd`.
fn lag_ssd(dir: &Path, source: &str, ty: ValueType) -> PathBuf {
    let mut ssd = SystemStructure::new("Sys");
    ssd.system.elements.components = vec![Component {
        name: "lag".into(),
        source: source.into(),
        connectors: Connectors {
            connectors: vec![
                SspConnector::new("u", ConnectorKind::Input, ty),
                SspConnector::new("y", ConnectorKind::Output, ValueType::Real),
            ],
        },
        ..Default::default()
    }];
    ssd.default_experiment = Some(DefaultExperiment {
        start_time: Some(0.0),
        stop_time: Some(0.1),
    });
    let path = dir.join("Sys.ssd");
    std::fs::write(&path, ssd.to_xml().unwrap()).unwrap();
    path
}

#[test]
fn ssp_resources_resolve_inside_the_folder_unless_allowed() {
    let dir = tempfile::tempdir().unwrap();
    let fmu = first_order_fmu(dir.path());
    let sys = dir.path().join("sys");
    std::fs::create_dir(&sys).unwrap();
    for source in [
        "../FirstOrder.fmu".to_owned(),
        url::Url::from_file_path(&fmu).unwrap().to_string(),
        "%2E%2E/FirstOrder.fmu".to_owned(),
        "sub/..%2F..%2FFirstOrder.fmu".to_owned(),
    ] {
        let ssd = lag_ssd(&sys, &source, ValueType::Real);
        let err = load(&ssd, &LoadOptions::default()).unwrap_err().to_string();
        assert!(
            err.contains("outside the folder of the SSD")
                && err.contains("pass --allow-outside-paths to allow that"),
            "{source}: {err}"
        );
    }
    // A link inside the folder that points out of it.
    std::os::unix::fs::symlink(&fmu, sys.join("Linked.fmu")).unwrap();
    let ssd = lag_ssd(&sys, "Linked.fmu", ValueType::Real);
    let err = load(&ssd, &LoadOptions::default()).unwrap_err().to_string();
    assert!(err.contains("outside the folder of the SSD"), "{err}");
    // Allowed on request.
    let allow = LoadOptions {
        source: SourceOptions {
            allow_outside_paths: true,
            ..SourceOptions::default()
        },
        ..LoadOptions::default()
    };
    let ssd = lag_ssd(&sys, "../FirstOrder.fmu", ValueType::Real);
    assert_eq!(load(&ssd, &allow).unwrap().system.slaves().len(), 1);
}

#[test]
fn a_parameter_file_outside_the_ssp_is_not_read() {
    let dir = tempfile::tempdir().unwrap();
    let (secret, _) = outside(dir.path());
    let fmu = first_order_fmu(dir.path());
    let mut ssd = SystemStructure::new("Sys");
    ssd.system.elements.components = vec![Component {
        name: "lag".into(),
        source: "resources/FirstOrder.fmu".into(),
        ..Default::default()
    }];
    ssd.system.parameter_bindings.bindings = vec![ParameterBinding {
        source: Some("../outside/secret.xml".into()),
        ..Default::default()
    }];
    let ssp = dir.path().join("Sys.ssp");
    pgnn_cosim::ssp::write_ssp(&ssp, &ssd, &[("resources/FirstOrder.fmu", &fmu)]).unwrap();
    let err = load(&ssp, &LoadOptions::default()).unwrap_err().to_string();
    assert!(err.contains("outside the SSP archive"), "{err}");
    assert!(!err.contains(SECRET), "{err}");
    // An absolute file: URI as well.
    ssd.system.parameter_bindings.bindings[0].source =
        Some(url::Url::from_file_path(&secret).unwrap().to_string());
    pgnn_cosim::ssp::write_ssp(&ssp, &ssd, &[("resources/FirstOrder.fmu", &fmu)]).unwrap();
    let err = load(&ssp, &LoadOptions::default()).unwrap_err().to_string();
    assert!(
        err.contains("outside the SSP archive") && !err.contains(SECRET),
        "{err}"
    );
}

#[test]
fn an_integer_connector_on_a_real_variable_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    first_order_fmu(dir.path());
    let ssd = lag_ssd(dir.path(), "FirstOrder.fmu", ValueType::Integer);
    let err = load(&ssd, &LoadOptions::default()).unwrap_err().to_string();
    assert!(
        err.contains(
            "component \"lag\": connector \"u\" is declared Integer, but the FMU's variable is Real"
        ),
        "{err}"
    );
    let ssd = lag_ssd(dir.path(), "FirstOrder.fmu", ValueType::Real);
    assert!(load(&ssd, &LoadOptions::default()).is_ok());
}

#[test]
fn an_fmu_where_an_ssp_is_expected_is_named_as_an_fmu() {
    let dir = tempfile::tempdir().unwrap();
    let fmu = first_order_fmu(dir.path());
    let err = load(&fmu, &LoadOptions::default()).unwrap_err().to_string();
    assert!(
        err.contains(
            "FirstOrder.fmu is not an SSP system: it is an FMU; an SSP system (an .ssp archive"
        ),
        "{err}"
    );
    let renamed = dir.path().join("Renamed.ssp");
    std::fs::copy(&fmu, &renamed).unwrap();
    let err = load(&renamed, &LoadOptions::default())
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("it holds a modelDescription.xml and no SystemStructure.ssd, so it is an FMU"),
        "{err}"
    );
    let as_ssd = dir.path().join("Renamed.ssd");
    std::fs::copy(&fmu, &as_ssd).unwrap();
    let err = load(&as_ssd, &LoadOptions::default())
        .unwrap_err()
        .to_string();
    assert!(err.contains("so it is an FMU"), "{err}");
}

#[test]
fn a_huge_or_garbage_ssd_is_refused_briefly() {
    let dir = tempfile::tempdir().unwrap();
    let ssd = dir.path().join("Big.ssd");
    // A connector kind that is no kind: the parser's message would quote all 3 MiB.
    let garbage = format!(
        "<SystemStructureDescription version=\"1.0\" name=\"x\"><System name=\"s\"><Elements>\
         <Component name=\"a\" source=\"a.fmu\"><Connectors><Connector name=\"c\" kind=\"{}\"/>\
         </Connectors></Component></Elements></System></SystemStructureDescription>",
        "n".repeat(3 << 20)
    );
    std::fs::write(&ssd, &garbage).unwrap();
    let small = LoadOptions {
        source: SourceOptions {
            limits: Limits {
                max_text_size: 1 << 20,
                ..Limits::default()
            },
            ..SourceOptions::default()
        },
        ..LoadOptions::default()
    };
    let err = load(&ssd, &small).unwrap_err().to_string();
    assert!(
        err.contains("past the max-text-size limit of 1 MiB"),
        "{err}"
    );
    let err = load(&ssd, &LoadOptions::default()).unwrap_err();
    assert!(
        matches!(err, Error::Xml { .. } | Error::Ssp { .. }),
        "{err}"
    );
    assert!(
        err.to_string().len() < 1000,
        "{} bytes",
        err.to_string().len()
    );
    // A FIFO is not opened (it would block).
    let fifo = dir.path().join("Fifo.ssd");
    assert!(
        std::process::Command::new("mkfifo")
            .arg(&fifo)
            .status()
            .unwrap()
            .success()
    );
    let err = load(&fifo, &LoadOptions::default())
        .unwrap_err()
        .to_string();
    assert!(err.contains("is a FIFO, not a regular file"), "{err}");
}

#[test]
fn a_connection_between_the_lags_still_loads() {
    // The policy lets an ordinary packed SSP through unchanged.
    let dir = tempfile::tempdir().unwrap();
    let fmu = first_order_fmu(dir.path());
    let mut ssd = SystemStructure::new("Two");
    let lag = |name: &str| Component {
        name: name.into(),
        source: "resources/FirstOrder.fmu".into(),
        connectors: Connectors {
            connectors: vec![
                SspConnector::new("u", ConnectorKind::Input, ValueType::Real),
                SspConnector::new("y", ConnectorKind::Output, ValueType::Real),
            ],
        },
        ..Default::default()
    };
    ssd.system.elements.components = vec![lag("a"), lag("b")];
    ssd.system.connections.connections = vec![SspConnection::new(("a", "y"), ("b", "u"))];
    let ssp = dir.path().join("Two.ssp");
    pgnn_cosim::ssp::write_ssp(&ssp, &ssd, &[("resources/FirstOrder.fmu", &fmu)]).unwrap();
    assert_eq!(
        load(&ssp, &LoadOptions::default())
            .unwrap()
            .system
            .slaves()
            .len(),
        2
    );
}
