//! The identification data as CSV: `time,u,y` (plus `r`, the reference, from a plant
//! FMU's identification), full precision (shortest round-trip decimal), so a file read
//! back is the same data bit for bit. Reading takes the sample time from the time column
//! and refuses one that is not uniform; it is [`crate::data`]'s reader with the default
//! column names (which also reads MAT files and other names).

use std::path::Path;

use pgnn_physics::identification::IoData;

use crate::data::columns::{self, Column, Rows, Time};
use crate::data::{self, DataSpec};
use crate::error::LoopError;

/// Writes `data` to `path` as `time,u,y`.
pub fn write(path: &Path, data: &IoData) -> Result<(), LoopError> {
    write_columns(path, data, None)
}

/// Writes `data` and the reference `r` (one value per sample) to `path` as `time,u,y,r`.
pub fn write_with_reference(path: &Path, data: &IoData, r: &[f64]) -> Result<(), LoopError> {
    if r.len() != data.u.len() {
        return Err(LoopError::Data {
            path: path.to_owned(),
            problem: format!("{} reference samples for {} samples", r.len(), data.u.len()),
        });
    }
    write_columns(path, data, Some(r))
}

fn write_columns(path: &Path, data: &IoData, r: Option<&[f64]>) -> Result<(), LoopError> {
    let csv_error = |source| LoopError::Csv {
        path: path.to_owned(),
        source,
    };
    let mut w = csv::Writer::from_path(path).map_err(csv_error)?;
    let header: &[&str] = if r.is_some() {
        &["time", "u", "y", "r"]
    } else {
        &["time", "u", "y"]
    };
    w.write_record(header).map_err(csv_error)?;
    for k in 0..data.u.len() {
        let mut row = vec![
            (k as f64 * data.ts).to_string(),
            data.u[k].to_string(),
            data.y[k].to_string(),
        ];
        if let Some(r) = r {
            row.push(r[k].to_string());
        }
        w.write_record(&row).map_err(csv_error)?;
    }
    w.flush().map_err(LoopError::file(path))?;
    Ok(())
}

/// The largest data file read (bytes).
pub use crate::data::MAX_DATA_FILE_BYTES;

/// Reads a `time,u,y` file (other columns ignored) as [`crate::data::read_identification_data`]
/// does with the default names: the sample time is taken from the time column.
pub fn read(path: &Path) -> Result<IoData, LoopError> {
    data::read_identification_data(path, &DataSpec::default())
}

/// Parses the bytes of a `time,u,y` file (`path` names it in errors).
pub fn parse(bytes: &[u8], path: &Path) -> Result<IoData, LoopError> {
    data::csv::read(bytes, path, &DataSpec::default())
}

/// The data of the finite columns `t`, `u`, `y` (one value per sample, as [`parse`] reads
/// them from a file): the sample time from the time column, which must be uniform
/// (`path` names the data in errors, samples counted from 0).
pub fn from_columns(
    t: Vec<f64>,
    u: Vec<f64>,
    y: Vec<f64>,
    path: &Path,
) -> Result<IoData, LoopError> {
    columns::check(
        path,
        Rows::Samples,
        Time::Column(Column::new("time", t)),
        Column::new("u", u),
        Column::new("y", y),
    )
}
