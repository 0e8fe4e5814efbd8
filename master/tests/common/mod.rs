//! Test support for the `pgnn` command: the cosim crate's C test FMU (a first-order lag
//! with an exact step solution) packed as an FMU and into SSPs, and running `pgnn`.
#![allow(dead_code)]

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use pgnn_cosim::ValueType;
use pgnn_cosim::ssp::model::{Component, Connectors, DefaultExperiment};
use pgnn_cosim::ssp::{ConnectorKind, SspConnection, SspConnector, SystemStructure, write_ssp};

/// The C FMU's source folder.
pub fn c_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../cosim/tests/c_fmu")
}

/// `first_order.so`, compiled into `dir`.
pub fn c_binary(dir: &Path) -> PathBuf {
    compile_so(&c_dir().join("first_order.c"), &dir.join("first_order.so"))
}

/// Compiles the C FMU `source` into the shared library `so`.
fn compile_so(source: &Path, so: &Path) -> PathBuf {
    let status = Command::new("cc")
        .args(["-shared", "-fPIC", "-O2", "-fvisibility=hidden", "-o"])
        .arg(so)
        .arg(source)
        .arg("-lm")
        .status()
        .expect("a C compiler `cc` on PATH");
    assert!(status.success());
    so.to_owned()
}

/// `dir/FirstOrder.fmu`.
pub fn c_fmu(dir: &Path) -> PathBuf {
    let so = c_binary(dir);
    pack_fmu(dir, "FirstOrder", &c_dir(), "first_order", &so)
}

/// `dir/<name>.fmu` of the modelDescription.xml in `source_dir` and the binary `so` as
/// `binaries/linux64/<identifier>.so`.
fn pack_fmu(dir: &Path, name: &str, source_dir: &Path, identifier: &str, so: &Path) -> PathBuf {
    let fmu = dir.join(format!("{name}.fmu"));
    let mut zip = zip::ZipWriter::new(std::fs::File::create(&fmu).unwrap());
    let options = zip::write::SimpleFileOptions::default();
    zip.start_file("modelDescription.xml", options).unwrap();
    zip.write_all(&std::fs::read(source_dir.join("modelDescription.xml")).unwrap())
        .unwrap();
    zip.start_file(format!("binaries/linux64/{identifier}.so"), options)
        .unwrap();
    zip.write_all(&std::fs::read(so).unwrap()).unwrap();
    zip.finish().unwrap();
    fmu
}

/// `dir/Crasher.fmu`: tests/plants/crasher (y integrates k u, y = k t by default; in the
/// fmi2DoStep that would pass `crash_at` it segfaults, aborts, `_exit`s, hangs or fails
/// as `crash_mode` 1..=5 selects).
pub fn crasher_fmu(dir: &Path) -> PathBuf {
    let source = Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/plants/crasher");
    let so = compile_so(&source.join("crasher.c"), &dir.join("crasher.so"));
    pack_fmu(dir, "Crasher", &source, "crasher", &so)
}

/// A lag component with connectors u (in), y and z (out).
pub fn lag(name: &str) -> Component {
    Component {
        name: name.into(),
        source: "resources/FirstOrder.fmu".into(),
        connectors: Connectors {
            connectors: vec![
                SspConnector::new("u", ConnectorKind::Input, ValueType::Real),
                SspConnector::new("y", ConnectorKind::Output, ValueType::Real),
                SspConnector::new("z", ConnectorKind::Output, ValueType::Real),
            ],
        },
        ..Default::default()
    }
}

/// A connection `(component, connector) -> (component, connector)`.
pub type Link<'a> = ((&'a str, &'a str), (&'a str, &'a str));

/// `dir/<name>.ssp` of two lags `src` and `dst` with the given connections; stop 1 s.
pub fn two_lag_ssp(dir: &Path, name: &str, connections: &[Link<'_>]) -> PathBuf {
    let fmu = dir.join("FirstOrder.fmu");
    let fmu = if fmu.exists() { fmu } else { c_fmu(dir) };
    let mut ssd = SystemStructure::new(name);
    ssd.system.elements.components = vec![lag("src"), lag("dst")];
    ssd.system.connections.connections = connections
        .iter()
        .map(|(a, b)| SspConnection::new(*a, *b))
        .collect();
    ssd.default_experiment = Some(DefaultExperiment {
        start_time: Some(0.0),
        stop_time: Some(1.0),
    });
    let ssp = dir.join(format!("{name}.ssp"));
    write_ssp(&ssp, &ssd, &[("resources/FirstOrder.fmu", &fmu)]).unwrap();
    ssp
}

/// src.y -> dst.u, both lags; stop time 1 s.
pub fn chain_ssp(dir: &Path) -> PathBuf {
    two_lag_ssp(dir, "Chain", &[(("src", "y"), ("dst", "u"))])
}

pub fn pgnn(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_pgnn"))
        .args(args)
        .output()
        .unwrap()
}

/// `pgnn` with `TMPDIR` set to `tmp` (where it unpacks archives), to see what it leaves.
pub fn pgnn_in(tmp: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_pgnn"))
        .env("TMPDIR", tmp)
        .args(args)
        .output()
        .unwrap()
}

pub fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// The names in a folder, sorted.
pub fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}
