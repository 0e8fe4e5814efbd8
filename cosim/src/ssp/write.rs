//! Writing SSD text and packing `.ssp` archives.

use std::fs::File;
use std::io::Write;
use std::path::Path;

use serde::Serialize;

use super::model::SystemStructure;
use super::validate::validate;
use crate::error::{Error, Result};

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
