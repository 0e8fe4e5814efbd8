//! Reading an FMU of this crate's layout back into its parts, so that an FMU can be
//! rebuilt from another one's (the study's controller FMUs from the packaged template).
//!
//! The archive may come from anyone: it is opened under the policy of `untrusted-input`
//! (names, types, duplicates and sizes checked before anything is read, every entry
//! streamed through the limits), every entry is checked against the layout, and a
//! resource name must stay inside `resources/`. What the layout does not hold (another
//! platform's binary, a `sources/` folder, further documentation files) is refused by
//! name rather than dropped, so writing the parts back loses nothing.

use std::path::Path;

use model_description::ModelDescription;
use untrusted_input::{Archive, EXCERPT_CHARS, EntryKind, Limits, check_file_name, excerpt};

use crate::contents::FmuContents;
use crate::error::Error;
use crate::platform::Platform;
use crate::write::check_resource_name;
use crate::{BINARIES, DOCUMENTATION, MODEL_DESCRIPTION, RESOURCES};

/// Reads the FMU `path` into its parts, within the default [`Limits`].
pub fn read_fmu(path: &Path) -> Result<FmuContents, Error> {
    read_fmu_with(path, &Limits::default())
}

/// Reads the FMU `path` into its parts, within `limits`.
pub fn read_fmu_with(path: &Path, limits: &Limits) -> Result<FmuContents, Error> {
    let layout = |problem: String| Error::Layout {
        path: path.to_owned(),
        problem,
    };
    let mut archive = Archive::open(path, limits)?;
    let entries: Vec<(String, EntryKind)> = archive
        .entries()
        .map(|(name, kind)| (name.to_owned(), kind))
        .collect();

    let mut xml = None;
    let mut documentation = None;
    let mut binaries: Vec<(Platform, String, Vec<u8>)> = Vec::new();
    let mut resources: Vec<(String, Vec<u8>)> = Vec::new();
    for (position, (name, kind)) in entries.into_iter().enumerate() {
        if kind == EntryKind::Folder {
            continue;
        }
        let bytes = archive.read(position)?;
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
        ModelDescription::from_xml(&xml).map_err(|e| Error::InvalidModelDescription {
            path: path.to_owned(),
            problem: excerpt(&e.to_string(), EXCERPT_CHARS).into_owned(),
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
    check_file_name(&identifier).map_err(|why| {
        layout(format!(
            "modelIdentifier \"{}\" is not a plain file name: {why}",
            excerpt(&identifier, EXCERPT_CHARS)
        ))
    })?;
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
