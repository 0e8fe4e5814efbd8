//! What the toolkit does with files and archives from other people (FMUs, SSPs, parameter
//! and model files): the one place its containment rules live, so the master (`cosim`),
//! the FMU packaging (`fmu-package`) and, through them, the study apply the same ones.
//!
//! - [`Archive`]: a zip whose every entry was checked before anything is unpacked: plain
//!   relative names (no absolute path, `..`, backslash or NUL), no symbolic links or
//!   special files, no duplicates, and the entry count, the unpacked size and the
//!   compression ratio within [`Limits`]. Entries are streamed with a cap, never read into
//!   a buffer sized from what the archive declares.
//! - [`read_text`], [`read_regular`] and [`open_regular`]: a file read only if it is a regular file below a
//!   size cap (a FIFO would block forever, a device or a huge file would exhaust memory).
//! - [`excerpt`]: at most a short piece of text an error may quote.
//! - [`check_file_name`]: a name that must stay one file name (an FMU's `modelIdentifier`).
//!
//! Every limit has a name (`max-unpacked-size`, ...) that the errors quote and that the
//! `pgnn` command takes as a flag (`--max-unpacked-size`) to raise it.

mod archive;
mod central;
mod error;
mod excerpt;
mod limits;
mod names;
mod text;

pub use archive::{Archive, EntryKind};
pub use error::Error;
pub use excerpt::{EXCERPT_CHARS, excerpt};
pub use limits::{Limit, Limits, format_size, parse_size};
pub use names::{check_entry_name, check_file_name};
pub use text::{open_regular, read_regular, read_text, too_large};

#[cfg(feature = "craft")]
pub mod craft;
