//! Opening SSP files: a `.ssp` archive (unpacked to a temporary directory), a `.ssd` file
//! (its FMUs beside it), or a directory holding `SystemStructure.ssd`.
//!
//! An SSP comes from someone else: the archive is unpacked under the policy of
//! `untrusted-input`, the SSD and `.ssv` files are read with a size cap, parser errors
//! quote only an excerpt, and the resources the SSD names (component `source`, parameter
//! binding `source`) resolve inside the archive or folder only, unless
//! [`SourceOptions::allow_outside_paths`] says otherwise.

use std::path::{Component, Path, PathBuf};

use tempfile::TempDir;
use untrusted_input::{EXCERPT_CHARS, Limits, excerpt, read_text};

use super::model::{ParameterSet, SystemStructure};
use crate::error::{Error, Result};

/// How to open an SSP.
#[derive(Debug, Clone, Copy, Default)]
pub struct SourceOptions {
    /// What the archive may unpack to and each text file may hold.
    pub limits: Limits,
    /// Let component and parameter sources name files outside the archive or folder
    /// (`../x.fmu`, `file:///...`).
    pub allow_outside_paths: bool,
}

fn xml_error(path: &Path, e: quick_xml::DeError) -> Error {
    Error::Xml {
        path: path.to_owned(),
        problem: excerpt(&e.to_string(), EXCERPT_CHARS).into_owned(),
    }
}

/// Parses SSD text; `path` names the file in errors.
pub fn parse_ssd(xml: &str, path: &Path) -> Result<SystemStructure> {
    quick_xml::de::from_str(xml).map_err(|e| xml_error(path, e))
}

/// Parses an `.ssv` parameter file.
pub fn parse_ssv(xml: &str, path: &Path) -> Result<ParameterSet> {
    quick_xml::de::from_str(xml).map_err(|e| xml_error(path, e))
}

/// A parsed SSD and the directory its relative URIs resolve against.
#[derive(Debug)]
pub struct SspSource {
    pub path: PathBuf,
    pub ssd: SystemStructure,
    /// The directory holding the SSD.
    pub base: PathBuf,
    options: SourceOptions,
    _unpacked: Option<TempDir>,
}

const NOT_AN_FMU: &str = "an SSP system (an .ssp archive, an .ssd file or a folder holding SystemStructure.ssd) whose components name FMUs is expected here; put the FMU in one (pgnn simulate also runs a single FMU named *.fmu)";

impl SspSource {
    /// Opens `path` with the default limits, resources inside the SSP only.
    pub fn open(path: impl AsRef<Path>) -> Result<SspSource> {
        Self::open_with(path, &SourceOptions::default())
    }

    pub fn open_with(path: impl AsRef<Path>, options: &SourceOptions) -> Result<SspSource> {
        let path = path.as_ref().to_owned();
        if path.is_dir() {
            return Self::from_ssd(
                path.clone(),
                &path.join("SystemStructure.ssd"),
                None,
                options,
            );
        }
        let extension = |e: &str| path.extension().is_some_and(|x| x.eq_ignore_ascii_case(e));
        if extension("fmu") {
            return Err(Error::NotAnSsp {
                path,
                why: format!("it is an FMU; {NOT_AN_FMU}"),
            });
        }
        if !extension("ssp") && !crate::unzip::looks_like_zip(&path) {
            let base = path.parent().map(Path::to_owned).unwrap_or_default();
            return Self::from_ssd(base, &path, None, options);
        }
        let dir = crate::unzip::extract_to_temp(&path, "pgnn-ssp-", &options.limits)?;
        let ssd = dir.path().join("SystemStructure.ssd");
        if !ssd.is_file() {
            if dir.path().join("modelDescription.xml").is_file() {
                return Err(Error::NotAnSsp {
                    path,
                    why: format!(
                        "it holds a modelDescription.xml and no SystemStructure.ssd, so it is an FMU; {NOT_AN_FMU}"
                    ),
                });
            }
            return Err(Error::MissingEntry {
                archive: path,
                entry: "SystemStructure.ssd".into(),
            });
        }
        let base = dir.path().to_owned();
        let mut source = Self::from_ssd(base, &ssd, Some(dir), options)?;
        source.path = path;
        Ok(source)
    }

    fn from_ssd(
        base: PathBuf,
        ssd_path: &Path,
        unpacked: Option<TempDir>,
        options: &SourceOptions,
    ) -> Result<SspSource> {
        let xml = read_text(ssd_path, options.limits.max_text_size)?;
        let ssd = parse_ssd(&xml, ssd_path)?;
        let base = if base.as_os_str().is_empty() {
            PathBuf::from(".")
        } else {
            base
        };
        Ok(SspSource {
            path: ssd_path.to_owned(),
            ssd,
            base,
            options: *options,
            _unpacked: unpacked,
        })
    }

    /// What the SSD's resources must stay inside, in words.
    fn container(&self) -> &'static str {
        if self._unpacked.is_some() {
            "the SSP archive"
        } else {
            "the folder of the SSD"
        }
    }

    /// The file a relative (or `file:`) URI of the SSD names, inside the archive or the
    /// SSD's folder unless outside paths are allowed. The check is made on the resolved
    /// path (no `..` left after decoding) before the file is touched, and again on the
    /// real path (a link inside a folder that points out of it).
    pub fn resolve(&self, uri: &str) -> Result<PathBuf> {
        let bad = |why: &str| Error::Ssp {
            path: self.path.clone(),
            problem: format!("cannot resolve \"{}\": {why}", excerpt(uri, EXCERPT_CHARS)),
        };
        // The real folder (it exists: the SSD was read from it), so that `..` in the path
        // the user gave and links above the folder do not confuse the containment check.
        let base = std::fs::canonicalize(&self.base)
            .or_else(|_| std::path::absolute(&self.base))
            .map_err(|e| bad(&e.to_string()))?;
        let base_url =
            url::Url::from_directory_path(&base).map_err(|()| bad("the base is not absolute"))?;
        let joined = base_url.join(uri).map_err(|e| bad(&e.to_string()))?;
        if joined.scheme() != "file" {
            return Err(bad("only relative and file: URIs are supported"));
        }
        let path = joined
            .to_file_path()
            .map_err(|()| bad("not a local file"))?;
        if self.options.allow_outside_paths {
            return Ok(path);
        }
        let outside = |shown: &Path| {
            bad(&format!(
                "it names {}, outside {} ({}); pass --allow-outside-paths to allow that",
                shown.display(),
                self.container(),
                base.display()
            ))
        };
        let inside = path.starts_with(&base)
            && !path
                .components()
                .any(|c| matches!(c, Component::ParentDir | Component::CurDir));
        if !inside {
            return Err(outside(&path));
        }
        if let Ok(real) = std::fs::canonicalize(&path) {
            if !real.starts_with(&base) {
                return Err(outside(&real));
            }
        }
        Ok(path)
    }

    /// Reads the `.ssv` file a binding names.
    pub fn read_ssv(&self, uri: &str) -> Result<ParameterSet> {
        let path = self.resolve(uri)?;
        let xml = read_text(&path, self.options.limits.max_text_size)?;
        parse_ssv(&xml, &path)
    }
}
