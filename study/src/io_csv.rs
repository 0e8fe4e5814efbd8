//! The identification data as CSV: `time,u,y`, full precision (shortest round-trip
//! decimal), so a file read back is the same data bit for bit.

use std::path::Path;

use pgnn_physics::identification::IoData;

use crate::error::StudyError;

/// Writes `data` to `path`.
pub fn write(path: &Path, data: &IoData) -> Result<(), StudyError> {
    let csv_error = |source| StudyError::Csv {
        path: path.to_owned(),
        source,
    };
    let mut w = csv::Writer::from_path(path).map_err(csv_error)?;
    w.write_record(["time", "u", "y"]).map_err(csv_error)?;
    for k in 0..data.u.len() {
        w.write_record([
            (k as f64 * data.ts).to_string(),
            data.u[k].to_string(),
            data.y[k].to_string(),
        ])
        .map_err(csv_error)?;
    }
    w.flush().map_err(StudyError::file(path))?;
    Ok(())
}

/// Reads a `time,u,y` file; the sample time is taken from the time column.
pub fn read(path: &Path) -> Result<IoData, StudyError> {
    let csv_error = |source| StudyError::Csv {
        path: path.to_owned(),
        source,
    };
    let data_error = |problem: String| StudyError::Data {
        path: path.to_owned(),
        problem,
    };
    let mut r = csv::Reader::from_path(path).map_err(csv_error)?;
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
    if t.len() < 10 {
        return Err(data_error(format!("only {} samples", t.len())));
    }
    let ts = (t[t.len() - 1] - t[0]) / (t.len() - 1) as f64;
    if !(ts > 0.0) {
        return Err(data_error("time does not increase".into()));
    }
    // Round to the nearest multiple of 1e-9 s: the file's time column is k*ts in decimal.
    let ts = (ts * 1e9).round() / 1e9;
    Ok(IoData { ts, u, y })
}
