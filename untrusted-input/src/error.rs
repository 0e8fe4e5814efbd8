//! Why an input was refused: every variant names the file (and the entry), and a limit
//! names itself and the flag that raises it.

use std::path::PathBuf;

use crate::limits::Limit;

#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The file could not be opened, read or written.
    #[error("{path}: {source}")]
    File {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// Not a readable zip archive.
    #[error("{path} is not a readable zip archive: {source}")]
    Zip {
        path: PathBuf,
        #[source]
        source: zip::result::ZipError,
    },
    /// An entry the policy refuses (its name, its type, a duplicate).
    #[error("{archive}: entry \"{entry}\" refused: {problem}")]
    Entry {
        archive: PathBuf,
        entry: String,
        problem: String,
    },
    /// An archive or file past one of the [`crate::Limits`].
    #[error(
        "{path}: {what}, past the {limit} limit of {} (raise it with --{limit})",
        limit.format(*value)
    )]
    Limit {
        path: PathBuf,
        /// What went past it, with the number found.
        what: String,
        limit: Limit,
        value: u64,
    },
    /// A file that is not a regular file (a FIFO, a device, a socket, a folder).
    #[error("{path} is {kind}, not a regular file")]
    NotRegular { path: PathBuf, kind: &'static str },
    /// A text file that is not UTF-8.
    #[error("{path} is not UTF-8 text")]
    NotUtf8 { path: PathBuf },
}
