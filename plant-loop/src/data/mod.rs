//! Identification data from files of others: `pgnn train --data FILE`.
//!
//! - CSV with a header ([`csv`]): the columns named by [`DataSpec`] (`time`, `u`, `y` by
//!   default), or no time column and a sample time given ([`DataSpec::ts`]);
//! - MATLAB's classic MAT format, v5/v7, compressed or not ([`mat`], through the `matfile`
//!   crate, each compressed variable inflated first under a bound);
//! - MATLAB's v7.3 format, HDF5 after a 512-byte header ([`hdf5`], through the pure-Rust
//!   `hdf5-reader` crate);
//!
//! with vectors `t`, `u`, `y` (names as in [`DataSpec`]), as PGNN-Toolbox's `IOData` file.
//! The format is told by the bytes (an HDF5 signature at 0 or 512, the MAT v5 header's
//! version and byte-order mark), a `.mat` file that is neither is refused, anything else is
//! CSV. Every file is checked the same way ([`columns`]): equal lengths, finite numbers,
//! plausible units, a uniform time column; each refusal names the file, the column or
//! variable and the first bad row or element. Nothing is dropped, filled or resampled.

pub mod columns;
pub mod csv;
pub mod hdf5;
pub mod mat;

use std::io::Read;
use std::path::Path;

use pgnn_physics::identification::IoData;

use crate::error::LoopError;

/// The largest data file read (bytes): 10^7 samples of `time,u,y,r` at full precision are
/// about 800 MB of CSV.
pub const MAX_DATA_FILE_BYTES: u64 = 1 << 30;

/// The most samples a data file may hold: twice the 10^7 the docs measure, so that a MAT
/// variable's inflated size is bounded before it is inflated.
pub const MAX_SAMPLES: usize = 20_000_000;

/// Which columns or variables hold the data, and the sample time when no time column does.
#[derive(Debug, Clone, PartialEq)]
pub struct DataSpec {
    /// The time column (CSV) or variable (MAT) \[s\]; unused when [`DataSpec::ts`] is set.
    pub time: String,
    /// The force column or variable \[N\].
    pub input: String,
    /// The position column or variable \[m\].
    pub output: String,
    /// The sample time \[s\] of data without a time column.
    pub ts: Option<f64>,
}

impl Default for DataSpec {
    /// A CSV's `time`, `u`, `y`; for a MAT file the defaults are the same names, except
    /// that `time` is read as `t` there ([`DataSpec::time_variable`]).
    fn default() -> Self {
        DataSpec {
            time: "time".into(),
            input: "u".into(),
            output: "y".into(),
            ts: None,
        }
    }
}

impl DataSpec {
    /// The time variable of a MAT file: `t` (PGNN-Toolbox's `IOData`) unless another name
    /// than the CSV default `time` was given.
    pub fn time_variable(&self) -> &str {
        if self.time == "time" { "t" } else { &self.time }
    }
}

/// The 8-byte HDF5 signature.
pub const HDF5_SIGNATURE: &[u8; 8] = b"\x89HDF\r\n\x1a\n";

/// The formats read.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// Text with a header row.
    Csv,
    /// MATLAB's classic format (v5, v6, v7).
    Mat5,
    /// HDF5, as MATLAB's v7.3 writes it (after a 512-byte text header) or plain.
    Hdf5,
}

/// The format of a file from its first bytes (at least 520 if the file has them) and its
/// name; a `.mat` file in neither MATLAB format is refused.
pub fn sniff(prefix: &[u8], path: &Path) -> Result<Format, LoopError> {
    if prefix.starts_with(HDF5_SIGNATURE) || prefix.get(512..520) == Some(&HDF5_SIGNATURE[..]) {
        return Ok(Format::Hdf5);
    }
    if mat::is_mat5(prefix) {
        return Ok(Format::Mat5);
    }
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    if matches!(ext.as_deref(), Some("mat" | "h5" | "hdf5")) {
        return Err(LoopError::Data {
            path: path.to_owned(),
            problem: "not a MAT file this reader knows: neither the classic format (a 128-byte header \
                      with version 0x0100 and the byte-order mark IM or MI) nor v7.3 (HDF5 after a 512-byte \
                      header); a MAT v4 file? save it in MATLAB with save(FILE, 't', 'u', 'y', '-v7')"
                .into(),
        });
    }
    Ok(Format::Csv)
}

/// Reads identification data from `path` (see the module's documentation). Only a regular
/// file of at most [`MAX_DATA_FILE_BYTES`] is read (a FIFO or a device is refused before
/// it could block or stream forever); a CSV is streamed, a MAT file read whole.
pub fn read_identification_data(path: &Path, spec: &DataSpec) -> Result<IoData, LoopError> {
    let limit_error = |e| match e {
        // No flag raises this cap (the text-size limit the error would name is another).
        untrusted_input::Error::Limit { what, value, .. } => LoopError::Data {
            path: path.to_owned(),
            problem: format!(
                "{what}, more than the {} a data file may hold",
                untrusted_input::format_size(value)
            ),
        },
        other => LoopError::Read(other),
    };
    let (file, len) =
        untrusted_input::open_regular(path, MAX_DATA_FILE_BYTES).map_err(limit_error)?;
    let mut file = Capped {
        inner: file,
        left: MAX_DATA_FILE_BYTES,
    };
    let mut prefix = Vec::with_capacity(1024);
    (&mut file)
        .take(1024)
        .read_to_end(&mut prefix)
        .map_err(|e| read_error(path, e))?;
    match sniff(&prefix, path)? {
        Format::Csv => csv::read(prefix.as_slice().chain(file), path, spec),
        format => {
            let mut bytes = Vec::with_capacity(len as usize);
            bytes.extend_from_slice(&prefix);
            file.read_to_end(&mut bytes)
                .map_err(|e| read_error(path, e))?;
            parse_format(format, &bytes, path, spec)
        }
    }
}

/// Parses the bytes of a data file in any format (`path` names it in errors and, for a
/// `.mat` name, asks for a MAT format).
pub fn parse_identification_data(
    bytes: &[u8],
    path: &Path,
    spec: &DataSpec,
) -> Result<IoData, LoopError> {
    let format = sniff(&bytes[..bytes.len().min(1024)], path)?;
    parse_format(format, bytes, path, spec)
}

fn parse_format(
    format: Format,
    bytes: &[u8],
    path: &Path,
    spec: &DataSpec,
) -> Result<IoData, LoopError> {
    match format {
        Format::Csv => csv::read(bytes, path, spec),
        Format::Mat5 => mat::parse(bytes, path, spec),
        Format::Hdf5 => hdf5::parse(bytes, path, spec),
    }
}

/// A read error of the data file: past the cap (the file grew while it was read) or what
/// the system said.
fn read_error(path: &Path, e: std::io::Error) -> LoopError {
    if e.kind() == std::io::ErrorKind::FileTooLarge {
        LoopError::Data {
            path: path.to_owned(),
            problem: format!(
                "the file grew past the {} a data file may hold while it was read",
                untrusted_input::format_size(MAX_DATA_FILE_BYTES)
            ),
        }
    } else {
        LoopError::File {
            path: path.to_owned(),
            source: e,
        }
    }
}

/// A reader that fails (rather than stopping short, as `take` would) once more than `left`
/// bytes were read: a streamed file is never parsed cut off.
struct Capped<R> {
    inner: R,
    left: u64,
}

impl<R: Read> Read for Capped<R> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        let n = self.inner.read(buf)?;
        if n as u64 > self.left {
            return Err(std::io::Error::new(
                std::io::ErrorKind::FileTooLarge,
                "past the data file cap",
            ));
        }
        self.left -= n as u64;
        Ok(n)
    }
}
