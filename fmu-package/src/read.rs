//! Reading an FMU of this crate's layout back into its parts, so that an FMU can be
//! rebuilt from another one's (the study's controller FMUs from the packaged template).
//!
//! The archive may come from anyone: every entry is checked against the layout, a
//! resource name must stay inside `resources/`, and no entry is read past
//! [`MAX_ENTRY_BYTES`]. What the layout does not hold (another platform's binary, a
//! `sources/` folder, further documentation files) is refused by name rather than
//! dropped, so writing the parts back loses nothing.

use std::io::Read;
use std::path::Path;

use model_description::ModelDescription;

use crate::contents::FmuContents;
use crate::error::Error;
use crate::platform::Platform;
use crate::write::check_resource_name;
use crate::{BINARIES, DOCUMENTATION, MODEL_DESCRIPTION, RESOURCES};

/// The largest entry read (uncompressed): far above any model's library or resources,
/// far below what would exhaust memory.
pub const MAX_ENTRY_BYTES: u64 = 512 << 20;

/// Reads the FMU `path` into its parts.
pub fn read_fmu(path: &Path) -> Result<FmuContents, Error> {
    let layout = |problem: String| Error::Layout {
        path: path.to_owned(),
        problem,
    };
    let zip_error = |source| Error::Zip {
        path: path.to_owned(),
        source,
    };
    let file = std::fs::File::open(path).map_err(|source| Error::File {
        path: path.to_owned(),
        source,
    })?;
    let mut zip = zip::ZipArchive::new(file).map_err(zip_error)?;

    let mut xml = None;
    let mut documentation = None;
    let mut binaries: Vec<(Platform, String, Vec<u8>)> = Vec::new();
    let mut resources: Vec<(String, Vec<u8>)> = Vec::new();
    for i in 0..zip.len() {
        let mut entry = zip.by_index(i).map_err(zip_error)?;
        let name = entry.name().to_owned();
        if entry.is_dir() {
            continue;
        }
        if entry.size() > MAX_ENTRY_BYTES {
            return Err(layout(format!(
                "entry \"{name}\" is {} bytes, more than the {MAX_ENTRY_BYTES} read",
                entry.size()
            )));
        }
        let mut bytes = Vec::new();
        (&mut entry)
            .take(MAX_ENTRY_BYTES + 1)
            .read_to_end(&mut bytes)
            .map_err(|e| layout(format!("entry \"{name}\": {e}")))?;
        if bytes.len() as u64 > MAX_ENTRY_BYTES {
            return Err(layout(format!(
                "entry \"{name}\" holds more than the {MAX_ENTRY_BYTES} bytes read"
            )));
        }
        let text = |bytes: Vec<u8>| {
            String::from_utf8(bytes).map_err(|_| layout(format!("entry \"{name}\" is not UTF-8")))
        };
        if name == MODEL_DESCRIPTION {
            xml = Some(text(bytes)?);
        } else if name == DOCUMENTATION {
            documentation = Some(text(bytes)?);
        } else if let Some(resource) = name.strip_prefix(RESOURCES) {
            check_resource_name(resource).map_err(|p| layout(format!("entry \"{name}\": {p}")))?;
            if resources.iter().any(|(n, _)| n == resource) {
                return Err(layout(format!("entry \"{name}\" appears twice")));
            }
            resources.push((resource.to_owned(), bytes));
        } else if let Some(rest) = name.strip_prefix(BINARIES) {
            let (folder, file) = rest
                .split_once('/')
                .ok_or_else(|| layout(format!("entry \"{name}\" is not in a platform folder")))?;
            let platform = Platform::from_folder(folder).ok_or_else(|| {
                let known: Vec<&str> = Platform::ALL.iter().map(|p| p.folder()).collect();
                layout(format!(
                    "entry \"{name}\": platform \"{folder}\" is not one this crate packages ({})",
                    known.join(", ")
                ))
            })?;
            if binaries.iter().any(|(p, _, _)| *p == platform) {
                return Err(layout(format!(
                    "entry \"{name}\": a second file for {platform}"
                )));
            }
            binaries.push((platform, file.to_owned(), bytes));
        } else {
            return Err(layout(format!(
                "entry \"{name}\" is not part of the layout ({MODEL_DESCRIPTION}, {BINARIES}, {RESOURCES}, {DOCUMENTATION})"
            )));
        }
    }

    let xml = xml.ok_or_else(|| layout(format!("no {MODEL_DESCRIPTION}")))?;
    let model_description =
        ModelDescription::from_xml(&xml).map_err(|source| Error::ModelDescription {
            path: path.to_owned(),
            source,
        })?;
    let contents = FmuContents {
        model_description,
        binaries: Vec::new(),
        resources,
        documentation,
    };
    let identifier = contents
        .model_identifier()
        .ok_or_else(|| layout("the model description has no <CoSimulation> element".into()))?
        .to_owned();
    let binaries = binaries
        .into_iter()
        .map(|(platform, file, bytes)| {
            let expected = platform.binary_entry(&identifier);
            if format!("{BINARIES}{}/{file}", platform.folder()) == expected {
                Ok((platform, bytes))
            } else {
                Err(layout(format!(
                    "binary \"{BINARIES}{}/{file}\" does not match the model identifier (expected \"{expected}\")",
                    platform.folder()
                )))
            }
        })
        .collect::<Result<_, _>>()?;
    Ok(FmuContents {
        binaries,
        ..contents
    })
}
