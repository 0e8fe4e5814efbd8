//! The identification data as CSV: `time,u,y` (plus `r`, the reference, from a plant
//! FMU's identification), full precision (shortest round-trip decimal), so a file read
//! back is the same data bit for bit. Reading takes the sample time from the time column
//! and refuses one that is not uniform.

use std::path::Path;

use pgnn_physics::identification::IoData;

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

/// How far a time step may be from the first one, relative to the mean one: decimal time stamps
/// `k*ts` of up to 1e9 samples differ from `ts` by far less.
const UNIFORM_TOLERANCE: f64 = 1e-6;

/// The largest data file read (bytes): 1e6 samples of `time,u,y,r` at full precision are
/// below 100 MB.
pub const MAX_DATA_FILE_BYTES: u64 = 256 << 20;

/// Reads a `time,u,y` file; the sample time is taken from the time column. Only a regular
/// file of at most [`MAX_DATA_FILE_BYTES`] is read (a FIFO or a device is refused before
/// it could block or stream forever).
pub fn read(path: &Path) -> Result<IoData, LoopError> {
    let bytes = untrusted_input::read_regular(path, MAX_DATA_FILE_BYTES).map_err(|e| match e {
        // No flag raises this cap (the text-size limit the error would name is another).
        untrusted_input::Error::Limit { what, value, .. } => LoopError::Data {
            path: path.to_owned(),
            problem: format!(
                "{what}, more than the {} a data file may hold",
                untrusted_input::format_size(value)
            ),
        },
        other => LoopError::Read(other),
    })?;
    parse(&bytes, path)
}

/// Parses the bytes of a `time,u,y` file (`path` names it in errors).
pub fn parse(bytes: &[u8], path: &Path) -> Result<IoData, LoopError> {
    let csv_error = |source| LoopError::Csv {
        path: path.to_owned(),
        source,
    };
    let data_error = |problem: String| LoopError::Data {
        path: path.to_owned(),
        problem,
    };
    let mut r = csv::Reader::from_reader(bytes);
    let headers = r.headers().map_err(csv_error)?.clone();
    let col = |name: &str| {
        headers
            .iter()
            .position(|h| h == name)
            .ok_or_else(|| data_error(format!("no column `{name}` (expected time,u,y)")))
    };
    let (ct, cu, cy) = (col("time")?, col("u")?, col("y")?);
    let (mut t, mut u, mut y) = (Vec::new(), Vec::new(), Vec::new());
    for (line, rec) in r.records().enumerate() {
        let rec = rec.map_err(csv_error)?;
        let field = |c: usize| {
            rec.get(c)
                .and_then(|s| s.trim().parse().ok())
                .filter(|x: &f64| x.is_finite())
                .ok_or_else(|| {
                    data_error(format!(
                        "row {}: not a finite number in column {}",
                        line + 2,
                        c + 1
                    ))
                })
        };
        t.push(field(ct)?);
        u.push(field(cu)?);
        y.push(field(cy)?);
    }
    from_columns(t, u, y, path)
}

/// The data of the finite columns `t`, `u`, `y` (one value per sample, as [`parse`] reads
/// them from a file): the sample time from the time column, which must be uniform
/// (`path` names the data in errors).
pub fn from_columns(
    t: Vec<f64>,
    u: Vec<f64>,
    y: Vec<f64>,
    path: &Path,
) -> Result<IoData, LoopError> {
    let data_error = |problem: String| LoopError::Data {
        path: path.to_owned(),
        problem,
    };
    if t.len() != u.len() || t.len() != y.len() {
        return Err(data_error(format!(
            "the columns differ in length: time {}, u {}, y {}",
            t.len(),
            u.len(),
            y.len()
        )));
    }
    if t.len() < 10 {
        return Err(data_error(format!("only {} samples", t.len())));
    }
    let ts = (t[t.len() - 1] - t[0]) / (t.len() - 1) as f64;
    if !(ts > 0.0) {
        return Err(data_error("time does not increase".into()));
    }
    let first = t[1] - t[0];
    let uneven = |k: usize| !((t[k] - t[k - 1] - first).abs() <= UNIFORM_TOLERANCE * ts);
    // Steps in messages to 1e-12 s, without the decimal noise of differences.
    let shown = |dt: f64| (dt * 1e12).round() / 1e12;
    if let Some(k) = (1..t.len()).find(|&k| uneven(k)) {
        return Err(data_error(format!(
            "the time column is not uniformly sampled: row {} steps {} s after row {}, but row 3 steps {} s \
             after row 2; the sample time is taken from the time column, so every step must be the same",
            k + 2,
            shown(t[k] - t[k - 1]),
            k + 1,
            shown(first)
        )));
    }
    // Round to the nearest multiple of 1e-9 s: the file's time column is k*ts in decimal.
    let ts = (ts * 1e9).round() / 1e9;
    Ok(IoData { ts, u, y })
}
