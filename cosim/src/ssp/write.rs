//! Writing SSD text and packing `.ssp` archives, and the project's `ClmLoop` system.

use std::fs::File;
use std::io::Write;
use std::path::Path;

use serde::Serialize;

use super::model::{
    Component, ConnectorKind, Connectors, DefaultExperiment, SspConnection, SspConnector,
    SystemStructure,
};
use super::validate::validate;
use crate::error::{Error, Result};
use crate::value::ValueType;

const HEADER: &str = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";

impl SystemStructure {
    /// The SSD as a pretty-printed UTF-8 document.
    pub fn to_xml(&self) -> Result<String> {
        let mut out = String::from(HEADER);
        let mut ser = quick_xml::se::Serializer::new(&mut out);
        ser.indent(' ', 2);
        self.serialize(ser)?;
        out.push('\n');
        Ok(out)
    }
}

/// Packs an `.ssp`: `SystemStructure.ssd` plus each `(entry, file)`, where `entry` is the
/// path inside the archive (e.g. `resources/ClmPlant.fmu`). The SSD is validated and every
/// component's source must be one of the entries.
pub fn write_ssp(out: &Path, ssd: &SystemStructure, files: &[(&str, &Path)]) -> Result<()> {
    validate(ssd, out)?;
    for c in &ssd.system.elements.components {
        let source = c.source.trim_start_matches("./");
        if !files.iter().any(|(entry, _)| *entry == source) {
            return Err(Error::Ssp {
                path: out.to_owned(),
                problem: format!(
                    "component \"{}\" has source \"{}\", which is not among the packed files",
                    c.name, c.source
                ),
            });
        }
    }
    let xml = ssd.to_xml()?;
    let file = File::create(out).map_err(Error::file(out))?;
    let mut zip = zip::ZipWriter::new(file);
    let options = zip::write::SimpleFileOptions::default();
    zip.start_file("SystemStructure.ssd", options)?;
    zip.write_all(xml.as_bytes()).map_err(Error::file(out))?;
    for (entry, path) in files {
        let bytes = std::fs::read(path).map_err(Error::file(path))?;
        // FMUs are zips already: store them rather than deflate them again.
        let stored = options.compression_method(zip::CompressionMethod::Stored);
        zip.start_file(*entry, stored)?;
        zip.write_all(&bytes).map_err(Error::file(out))?;
    }
    zip.finish()?;
    Ok(())
}

/// Component source names inside `ClmLoop.ssp`.
pub const CLM_PLANT_SOURCE: &str = "resources/ClmPlant.fmu";
pub const CLM_CONTROLLER_SOURCE: &str = "resources/PgnnController.fmu";

/// The motor loop: component `plant` (`ClmPlant.fmu`: input `u`, output `y`) and
/// `controller` (`PgnnController.fmu`: input `y`, output `u`), connected plant.y ->
/// controller.y and controller.u -> plant.u, with a default experiment from 0 to
/// `stop_time`.
pub fn clm_loop_ssd(stop_time: f64) -> SystemStructure {
    let mut ssd = SystemStructure::new("ClmLoop");
    let component = |name: &str, source: &str, connectors: Vec<SspConnector>| Component {
        name: name.into(),
        component_type: Some("application/x-fmu-sharedlibrary".into()),
        source: source.into(),
        connectors: Connectors { connectors },
        ..Default::default()
    };
    ssd.system.elements.components = vec![
        component(
            "plant",
            CLM_PLANT_SOURCE,
            vec![
                SspConnector::new("u", ConnectorKind::Input, ValueType::Real),
                SspConnector::new("y", ConnectorKind::Output, ValueType::Real),
            ],
        ),
        component(
            "controller",
            CLM_CONTROLLER_SOURCE,
            vec![
                SspConnector::new("y", ConnectorKind::Input, ValueType::Real),
                SspConnector::new("u", ConnectorKind::Output, ValueType::Real),
            ],
        ),
    ];
    ssd.system.connections.connections = vec![
        SspConnection::new(("plant", "y"), ("controller", "y")),
        SspConnection::new(("controller", "u"), ("plant", "u")),
    ];
    ssd.default_experiment = Some(DefaultExperiment {
        start_time: Some(0.0),
        stop_time: Some(stop_time),
    });
    ssd
}

/// Writes `ClmLoop.ssp` at `out` from the two FMUs: what `cargo xtask fmu` calls.
pub fn write_clm_loop_ssp(
    out: &Path,
    plant_fmu: &Path,
    controller_fmu: &Path,
    stop_time: f64,
) -> Result<()> {
    write_ssp(
        out,
        &clm_loop_ssd(stop_time),
        &[
            (CLM_PLANT_SOURCE, plant_fmu),
            (CLM_CONTROLLER_SOURCE, controller_fmu),
        ],
    )
}
