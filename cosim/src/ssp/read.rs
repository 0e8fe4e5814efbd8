//! Opening SSP files: a `.ssp` archive (unpacked to a temporary directory), a `.ssd` file
//! (its FMUs beside it), or a directory holding `SystemStructure.ssd`.

use std::path::{Path, PathBuf};

use tempfile::TempDir;

use super::model::{ParameterSet, SystemStructure};
use crate::error::{Error, Result};

/// Parses SSD text; `path` names the file in errors.
pub fn parse_ssd(xml: &str, path: &Path) -> Result<SystemStructure> {
    quick_xml::de::from_str(xml).map_err(|source| Error::Xml {
        path: path.to_owned(),
        source,
    })
}

/// Parses an `.ssv` parameter file.
pub fn parse_ssv(xml: &str, path: &Path) -> Result<ParameterSet> {
    quick_xml::de::from_str(xml).map_err(|source| Error::Xml {
        path: path.to_owned(),
        source,
    })
}

/// A parsed SSD and the directory its relative URIs resolve against.
#[derive(Debug)]
pub struct SspSource {
    pub path: PathBuf,
    pub ssd: SystemStructure,
    /// The directory holding the SSD.
    pub base: PathBuf,
    _unpacked: Option<TempDir>,
}

impl SspSource {
    pub fn open(path: impl AsRef<Path>) -> Result<SspSource> {
        let path = path.as_ref().to_owned();
        if path.is_dir() {
            return Self::from_ssd(path.clone(), &path.join("SystemStructure.ssd"), None);
        }
        let is_ssp = path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("ssp"));
        if !is_ssp {
            let base = path.parent().map(Path::to_owned).unwrap_or_default();
            return Self::from_ssd(base, &path, None);
        }
        let dir = crate::unzip::extract_to_temp(&path, "pgnn-ssp-")?;
        let ssd = dir.path().join("SystemStructure.ssd");
        if !ssd.is_file() {
            return Err(Error::MissingEntry {
                archive: path,
                entry: "SystemStructure.ssd".into(),
            });
        }
        let base = dir.path().to_owned();
        let mut source = Self::from_ssd(base, &ssd, Some(dir))?;
        source.path = path;
        Ok(source)
    }

    fn from_ssd(base: PathBuf, ssd_path: &Path, unpacked: Option<TempDir>) -> Result<SspSource> {
        let xml = std::fs::read_to_string(ssd_path).map_err(Error::file(ssd_path))?;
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
            _unpacked: unpacked,
        })
    }

    /// The file a relative (or `file:`) URI of the SSD names.
    pub fn resolve(&self, uri: &str) -> Result<PathBuf> {
        let bad = |why: &str| Error::Ssp {
            path: self.path.clone(),
            problem: format!("cannot resolve \"{uri}\": {why}"),
        };
        let base = std::path::absolute(&self.base).map_err(|e| bad(&e.to_string()))?;
        let base =
            url::Url::from_directory_path(&base).map_err(|()| bad("the base is not absolute"))?;
        let joined = base.join(uri).map_err(|e| bad(&e.to_string()))?;
        if joined.scheme() != "file" {
            return Err(bad("only relative and file: URIs are supported"));
        }
        joined.to_file_path().map_err(|()| bad("not a local file"))
    }

    /// Reads the `.ssv` file a binding names.
    pub fn read_ssv(&self, uri: &str) -> Result<ParameterSet> {
        let path = self.resolve(uri)?;
        let xml = std::fs::read_to_string(&path).map_err(Error::file(&path))?;
        parse_ssv(&xml, &path)
    }
}
