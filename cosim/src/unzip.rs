//! Unpacking an archive (`.fmu`, `.ssp`) into a temporary folder that is removed on drop,
//! under the archive policy of `untrusted-input` (checked names and types, bounded sizes).

use std::path::Path;

use tempfile::TempDir;
use untrusted_input::{Archive, Limits};

use crate::error::{Error, Result};

/// Extracts the zip archive at `path` into a new temporary folder named `prefix...`. Every
/// entry is checked before the folder is made; on a refusal part-way (a limit reached
/// while streaming) the folder is removed with the returned error.
pub(crate) fn extract_to_temp(path: &Path, prefix: &str, limits: &Limits) -> Result<TempDir> {
    let mut archive = Archive::open(path, limits)?;
    let dir = tempfile::Builder::new()
        .prefix(prefix)
        .tempdir()
        .map_err(Error::file(std::env::temp_dir()))?;
    archive.extract(dir.path())?;
    Ok(dir)
}

/// Whether `path` is a regular file starting like a zip archive (a local file header).
pub(crate) fn looks_like_zip(path: &Path) -> bool {
    use std::io::Read;
    let Ok(meta) = std::fs::metadata(path) else {
        return false;
    };
    if !meta.is_file() {
        return false;
    }
    let mut magic = [0u8; 4];
    std::fs::File::open(path)
        .and_then(|mut f| f.read_exact(&mut magic))
        .is_ok()
        && magic == *b"PK\x03\x04"
}
