//! Identification data as CSV with a header: the columns [`DataSpec`] names (other columns
//! ignored), streamed row by row into the three columns, each field a finite number.

use std::io::Read;
use std::path::Path;

use pgnn_physics::identification::IoData;

use crate::error::LoopError;

use super::DataSpec;
use super::columns::{self, Column, Rows, Time};

/// Reads a CSV from `reader` (`path` names it in errors).
pub fn read<R: Read>(reader: R, path: &Path, spec: &DataSpec) -> Result<IoData, LoopError> {
    let csv_error = |source| LoopError::Csv {
        path: path.to_owned(),
        source,
    };
    let bad = |problem: String| LoopError::Data {
        path: path.to_owned(),
        problem,
    };
    let mut r = ::csv::Reader::from_reader(reader);
    let headers = r.headers().map_err(csv_error)?.clone();
    if headers.is_empty() || (headers.len() == 1 && headers[0].trim().is_empty()) {
        return Err(bad(
            "the file is empty: a header row naming the columns is expected".into(),
        ));
    }
    let names: Vec<&str> = headers.iter().map(str::trim).collect();
    let col = |name: &str| -> Result<Option<usize>, LoopError> {
        let mut at = names.iter().enumerate().filter(|(_, h)| **h == name);
        match (at.next(), at.next()) {
            (Some((c, _)), None) => Ok(Some(c)),
            (None, _) => Ok(None),
            (Some(_), Some(_)) => Err(bad(format!(
                "two columns are named `{name}`: which one is meant?"
            ))),
        }
    };
    let missing = |name: &str, option: &str| {
        bad(format!(
            "no column `{name}` (the columns are {}; name the data's columns with {option})",
            names.join(", ")
        ))
    };
    let cu = col(&spec.input)?.ok_or_else(|| missing(&spec.input, "--input-column"))?;
    let cy = col(&spec.output)?.ok_or_else(|| missing(&spec.output, "--output-column"))?;
    // The time column's index, or the sample time given.
    let ct: Result<usize, f64> = match (col(&spec.time)?, spec.ts) {
        (Some(c), None) => Ok(c),
        (None, Some(ts)) => Err(ts),
        (None, None) => {
            return Err(missing(
                &spec.time,
                "--time-column, or give the sample time of data without one with --ts",
            ));
        }
        (Some(_), Some(_)) => {
            return Err(bad(format!(
                "both a time column `{}` and --ts were given: the sample time comes from one of them \
                 (without --ts, from the time column)",
                spec.time
            )));
        }
    };
    let (mut t, mut u, mut y) = (Vec::new(), Vec::new(), Vec::new());
    let mut record = ::csv::StringRecord::new();
    let mut k = 0;
    while r.read_record(&mut record).map_err(csv_error)? {
        let field = |c: usize, name: &str| -> Result<f64, LoopError> {
            let text = record.get(c).unwrap_or("").trim();
            let shown = untrusted_input::excerpt(text, 40);
            let problem = if text.is_empty() {
                "is empty".to_string()
            } else {
                match text.parse::<f64>() {
                    Ok(x) if x.is_finite() => return Ok(x),
                    Ok(_) => format!("`{shown}` is not a finite number"),
                    Err(_) => format!("`{shown}` is not a number"),
                }
            };
            Err(bad(format!(
                "column `{name}`, {}: {problem}; gaps and NaN rows are not filled or dropped, so cut the \
                 record where it is whole{}",
                Rows::Csv.name(k),
                Rows::Csv.note()
            )))
        };
        if let Ok(ct) = ct {
            t.push(field(ct, &spec.time)?);
        }
        u.push(field(cu, &spec.input)?);
        y.push(field(cy, &spec.output)?);
        k += 1;
        if k > super::MAX_SAMPLES {
            return Err(bad(format!(
                "more than the {} samples a data file may hold",
                super::MAX_SAMPLES
            )));
        }
    }
    let time = match ct {
        Ok(_) => Time::Column(Column::new(&spec.time, t)),
        Err(ts) => Time::Given(ts),
    };
    columns::check(
        path,
        Rows::Csv,
        time,
        Column::new(&spec.input, u),
        Column::new(&spec.output, y),
    )
}
