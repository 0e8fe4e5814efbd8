//! Identification data as a MATLAB v7.3 MAT file: HDF5 after a 512-byte text header, read by
//! the pure-Rust `hdf5-reader` crate (no libhdf5). The vectors are datasets at the root,
//! named as in [`DataSpec`], with MATLAB's `MATLAB_class` attribute (`double` or `single`;
//! a plain HDF5 file without it is read by its datatype). MATLAB stores an n×1 vector as an
//! HDF5 dataset of shape (1, n), so either orientation is one vector. Reads are bounded by
//! the crate's limits: no dataset larger than [`MAX_SAMPLES`] doubles is decoded.

use std::path::Path;

use hdf5_reader::{Datatype, Hdf5File, OpenOptions};
use pgnn_physics::identification::IoData;

use crate::error::LoopError;

use super::columns::{self, Column, Rows, Time};
use super::{DataSpec, MAX_SAMPLES};

/// Parses the bytes of an HDF5 (MAT v7.3) file (`path` names it in errors).
pub fn parse(bytes: &[u8], path: &Path, spec: &DataSpec) -> Result<IoData, LoopError> {
    let bad = |problem: String| LoopError::Data {
        path: path.to_owned(),
        problem,
    };
    let budget = MAX_SAMPLES * 8;
    let options = OpenOptions::default()
        .with_max_read_bytes(budget)
        .with_max_chunk_bytes(budget)
        .with_max_object_header_bytes(1 << 20);
    let file = Hdf5File::from_bytes_with_options(bytes, options)
        .map_err(|e| bad(format!("not a readable HDF5 (MAT v7.3) file: {e}")))?;
    let root = file
        .root_group()
        .map_err(|e| bad(format!("no readable root group: {e}")))?;
    let (groups, datasets) = root
        .member_names()
        .map_err(|e| bad(format!("the root group cannot be listed: {e}")))?;
    let mut all: Vec<&str> = datasets.iter().chain(&groups).map(String::as_str).collect();
    all.sort_unstable();
    let listed = if all.is_empty() {
        "no variables".to_string()
    } else {
        all.join(", ")
    };
    let structs: Vec<&str> = groups
        .iter()
        .filter(|g| {
            root.group(g)
                .ok()
                .and_then(|g| g.attribute("MATLAB_class").ok())
                .and_then(|a| a.read_string().ok())
                .is_some_and(|c| c == "struct")
        })
        .map(String::as_str)
        .collect();
    let hint = match structs.first() {
        Some(s) => format!(
            "; `{s}` is a struct: MATLAB's save(FILE, '-struct', '{s}', '-v7.3') saves its fields as variables"
        ),
        None => String::new(),
    };
    let variable = |name: &str, option: &str| -> Result<Column, LoopError> {
        if groups.iter().any(|g| g == name) {
            let class = root
                .group(name)
                .ok()
                .and_then(|g| g.attribute("MATLAB_class").ok())
                .and_then(|a| a.read_string().ok())
                .unwrap_or_default();
            let sparse = root
                .group(name)
                .ok()
                .is_some_and(|g| g.attribute("MATLAB_sparse").is_ok());
            let what = if sparse {
                "is sparse".to_string()
            } else if class == "struct" {
                format!(
                    "is a struct: MATLAB's save(FILE, '-struct', '{name}', '-v7.3') saves its fields as variables"
                )
            } else {
                format!(
                    "is a group ({}), not a vector",
                    class_or(&class, "no MATLAB class")
                )
            };
            return Err(bad(format!("variable `{name}` {what}")));
        }
        if !datasets.iter().any(|d| d == name) {
            return Err(bad(format!(
                "no variable `{name}` (the file holds {listed}; name the data's variables with {option}){hint}"
            )));
        }
        let ds = root
            .dataset(name)
            .map_err(|e| bad(format!("variable `{name}` cannot be read: {e}")))?;
        read(&ds, name).map_err(|p| bad(format!("variable `{name}` {p}")))
    };
    let time = match spec.ts {
        Some(ts) => {
            if all.contains(&spec.time_variable()) {
                return Err(bad(format!(
                    "both a time variable `{}` and --ts were given: the sample time comes from one of \
                     them (without --ts, from the time variable)",
                    spec.time_variable()
                )));
            }
            Time::Given(ts)
        }
        None => Time::Column(variable(
            spec.time_variable(),
            "--time-column, or give the sample time of data without one with --ts",
        )?),
    };
    let u = variable(&spec.input, "--input-column")?;
    let y = variable(&spec.output, "--output-column")?;
    columns::check(path, Rows::Elements, time, u, y)
}

fn class_or<'a>(class: &'a str, none: &'a str) -> &'a str {
    if class.is_empty() { none } else { class }
}

/// A dataset as a real double or single vector.
fn read(ds: &hdf5_reader::Dataset, name: &str) -> Result<Column, String> {
    let class = ds
        .attribute("MATLAB_class")
        .ok()
        .and_then(|a| a.read_string().ok());
    if ds.attribute("MATLAB_empty").is_ok() {
        return Err("is empty".into());
    }
    if ds.attribute("MATLAB_sparse").is_ok() {
        return Err("is sparse".into());
    }
    let width = match (ds.dtype(), class.as_deref()) {
        (Datatype::Compound { .. }, _) => return Err("is complex: the data are real".into()),
        (Datatype::FloatingPoint { size: 8, .. }, None | Some("double")) => 8,
        (Datatype::FloatingPoint { size: 4, .. }, None | Some("single")) => 4,
        (Datatype::FixedPoint { .. }, c) => {
            return Err(format!(
                "is {}, not a vector of doubles or singles: integer data are counts in some unit, so convert \
                 them to the SI unit as double",
                class_or(c.unwrap_or(""), "integer")
            ));
        }
        (_, c) => {
            return Err(format!(
                "is {}, not a vector of doubles or singles",
                class_or(c.unwrap_or(""), "of another type")
            ));
        }
    };
    let shape = ds.shape();
    let n = match shape {
        [n] => *n,
        [1, n] | [n, 1] => *n,
        _ => {
            let shown: Vec<String> = shape.iter().rev().map(u64::to_string).collect();
            return Err(format!(
                "is a {} array, not a vector (1×n or n×1)",
                shown.join("×")
            ));
        }
    };
    if n > MAX_SAMPLES as u64 {
        return Err(format!(
            "has {n} elements, more than the {MAX_SAMPLES} samples a data file may hold"
        ));
    }
    let n = n as usize;
    let decode = |e: hdf5_reader::error::Error| format!("cannot be read: {e}");
    let (values, epsilon) = if width == 8 {
        let mut v = vec![0.0f64; n];
        ds.read_into(&mut v).map_err(decode)?;
        (v, f64::EPSILON)
    } else {
        let mut v = vec![0.0f32; n];
        ds.read_into(&mut v).map_err(decode)?;
        (
            v.into_iter().map(f64::from).collect(),
            f64::from(f32::EPSILON),
        )
    };
    Ok(Column {
        name: name.to_owned(),
        values,
        epsilon,
    })
}
