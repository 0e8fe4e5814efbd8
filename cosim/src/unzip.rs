//! Unpacking an archive (`.fmu`, `.ssp`) into a temporary folder that is removed on drop.

use std::fs::File;
use std::path::Path;

use tempfile::TempDir;

use crate::error::{Error, Result};

/// Extracts the zip archive at `path` into a new temporary folder named `prefix...`.
pub(crate) fn extract_to_temp(path: &Path, prefix: &str) -> Result<TempDir> {
    let file = File::open(path).map_err(Error::file(path))?;
    let zip_error = |source| Error::Zip {
        path: path.to_owned(),
        source,
    };
    let mut archive = zip::ZipArchive::new(file).map_err(zip_error)?;
    let dir = tempfile::Builder::new()
        .prefix(prefix)
        .tempdir()
        .map_err(Error::file(std::env::temp_dir()))?;
    archive.extract(dir.path()).map_err(zip_error)?;
    Ok(dir)
}
