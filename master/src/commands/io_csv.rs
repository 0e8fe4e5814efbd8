//! The identification data as CSV: `time,u,y`, full precision (shortest round-trip
//! decimal), so a file read back is the same data bit for bit.

use std::path::Path;

use pgnn_physics::identification::IoData;

/// Writes `data` to `path`.
pub fn write(path: &Path, data: &IoData) -> Result<(), Box<dyn std::error::Error>> {
    let mut w = csv::Writer::from_path(path)
        .map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    w.write_record(["time", "u", "y"])?;
    for k in 0..data.u.len() {
        w.write_record([
            (k as f64 * data.ts).to_string(),
            data.u[k].to_string(),
            data.y[k].to_string(),
        ])?;
    }
    w.flush()?;
    Ok(())
}

/// Reads a `time,u,y` file; the sample time is taken from the time column.
pub fn read(path: &Path) -> Result<IoData, Box<dyn std::error::Error>> {
    let mut r =
        csv::Reader::from_path(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    let headers = r.headers()?.clone();
    let col = |name: &str| {
        headers
            .iter()
            .position(|h| h == name)
            .ok_or_else(|| format!("{}: no column `{name}` (expected time,u,y)", path.display()))
    };
    let (ct, cu, cy) = (col("time")?, col("u")?, col("y")?);
    let (mut t, mut u, mut y) = (Vec::new(), Vec::new(), Vec::new());
    for (line, rec) in r.records().enumerate() {
        let rec = rec?;
        let field = |c: usize| -> Result<f64, String> {
            rec.get(c)
                .and_then(|s| s.trim().parse().ok())
                .filter(|x: &f64| x.is_finite())
                .ok_or_else(|| {
                    format!(
                        "{}: row {}: not a finite number in column {}",
                        path.display(),
                        line + 2,
                        c + 1
                    )
                })
        };
        t.push(field(ct)?);
        u.push(field(cu)?);
        y.push(field(cy)?);
    }
    if t.len() < 10 {
        return Err(format!("{}: only {} samples", path.display(), t.len()).into());
    }
    let ts = (t[t.len() - 1] - t[0]) / (t.len() - 1) as f64;
    if !(ts > 0.0) {
        return Err(format!("{}: time does not increase", path.display()).into());
    }
    // Round to the nearest multiple of 1e-9 s: the file's time column is k*ts in decimal.
    let ts = (ts * 1e9).round() / 1e9;
    Ok(IoData { ts, u, y })
}
