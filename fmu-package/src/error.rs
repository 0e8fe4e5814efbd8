//! The crate's error type: every variant names the archive (or file) it is about.

use std::path::PathBuf;

/// Why an FMU could not be written or read.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A file could not be created, read or written.
    #[error("{path}: {source}")]
    File {
        /// The file.
        path: PathBuf,
        /// What the system said.
        #[source]
        source: std::io::Error,
    },
    /// The archive could not be written or is not a readable zip.
    #[error("{path}: {source}")]
    Zip {
        /// The archive.
        path: PathBuf,
        /// What the zip library said.
        #[source]
        source: zip::result::ZipError,
    },
    /// The model description could not be written or parsed.
    #[error("{path}: {source}")]
    ModelDescription {
        /// The archive.
        path: PathBuf,
        /// What the modelDescription library said.
        #[source]
        source: model_description::Error,
    },
    /// The archive's modelDescription.xml does not parse (the parser's message cut to an
    /// excerpt: it may quote the file).
    #[error("{path}: invalid modelDescription.xml: {problem}")]
    InvalidModelDescription {
        /// The archive.
        path: PathBuf,
        /// What the parser said, cut.
        problem: String,
    },
    /// The archive breaks the policy for archives from others (a link, a name that
    /// leaves the folder, a duplicate, a limit).
    #[error(transparent)]
    Archive(#[from] untrusted_input::Error),
    /// The parts do not make an FMU of this layout (a missing or unexpected entry, a
    /// resource name that leaves `resources/`, a description without co-simulation).
    #[error("{path}: {problem}")]
    Layout {
        /// The archive.
        path: PathBuf,
        /// What is wrong, naming the entry.
        problem: String,
    },
}
