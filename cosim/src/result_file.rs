//! A result file that replaces its target only when complete: rows go to a temporary file
//! beside the target (same folder, so the rename is atomic), which becomes the target at
//! the end of a successful run, or `<target>.partial` at the end of a failed one. The
//! previous results are never truncated by a run that fails or never starts.

use std::ffi::OsString;
use std::fs::File;
use std::path::{Path, PathBuf};

use tempfile::NamedTempFile;

use crate::error::{Error, Result};

/// The file a run writes until it knows how the run ended.
#[derive(Debug)]
pub struct ResultFile {
    target: PathBuf,
    temp: NamedTempFile,
}

impl ResultFile {
    /// A new temporary file `.<name>.<random>.tmp` beside `target`.
    pub fn create(target: &Path) -> Result<ResultFile> {
        let name = target.file_name().ok_or_else(|| {
            Error::Experiment(format!("--out {} names no file", target.display()))
        })?;
        let dir = match target.parent() {
            Some(p) if !p.as_os_str().is_empty() => p,
            _ => Path::new("."),
        };
        let mut prefix = OsString::from(".");
        prefix.push(name);
        prefix.push(".");
        // What `File::create` would give (0o666 less the usual umask), not the private
        // 0o600 of a temporary file: the file becomes the user's result.
        use std::os::unix::fs::PermissionsExt;
        let temp = tempfile::Builder::new()
            .permissions(std::fs::Permissions::from_mode(0o644))
            .prefix(&prefix)
            .suffix(".tmp")
            .tempfile_in(dir)
            .map_err(Error::file(dir))?;
        Ok(ResultFile {
            target: target.to_owned(),
            temp,
        })
    }

    /// A handle to write the rows through.
    pub fn file(&self) -> Result<File> {
        self.temp
            .as_file()
            .try_clone()
            .map_err(Error::file(self.temp.path()))
    }

    /// Where a failed run's rows are kept: `<target>.partial`.
    pub fn partial_path(&self) -> PathBuf {
        let mut name = self.target.clone().into_os_string();
        name.push(".partial");
        PathBuf::from(name)
    }

    /// The run succeeded: the file becomes the target.
    pub fn commit(self) -> Result<()> {
        let target = self.target;
        self.temp.persist(&target).map_err(|e| Error::File {
            path: target,
            source: e.error,
        })?;
        Ok(())
    }

    /// The run failed: the file becomes `<target>.partial` (replacing an older one), and
    /// its path is returned for the message.
    pub fn keep_partial(self) -> Result<PathBuf> {
        let partial = self.partial_path();
        self.temp.persist(&partial).map_err(|e| Error::File {
            path: partial.clone(),
            source: e.error,
        })?;
        Ok(partial)
    }
}
