//! The checks every data file passes, whatever its format: columns of one length, finite
//! numbers, plausible units, a uniform time column (or a given sample time). A refusal names
//! the file, the column or variable and the first bad row or element.

use std::path::Path;

use pgnn_physics::identification::IoData;

use crate::error::LoopError;

use super::MAX_SAMPLES;

/// How far a time step may be from the first one, relative to the mean one: decimal time
/// stamps `k*ts` of up to 1e9 samples differ from `ts` by far less.
pub const UNIFORM_TOLERANCE: f64 = 1e-6;

/// The largest |position| taken as metres: beyond, the column is in another unit
/// (millimetres, micrometres, encoder counts), since no linear motor's stroke reaches it.
pub const MAX_POSITION: f64 = 10.0;

/// The largest |force| taken as newtons: beyond, the column is in another unit (millinewtons)
/// or not a force, since no linear motor pushes a meganewton.
pub const MAX_FORCE: f64 = 1e6;

/// A value as a message shows it: short, in exponent form when large or small.
fn shown(x: f64) -> String {
    if x != 0.0 && !(1e-4..1e6).contains(&x.abs()) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

/// How a file counts its samples, for messages.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Rows {
    /// CSV rows as a spreadsheet shows them: the header is row 1, sample `k` (from 0) is
    /// row `k + 2`.
    Csv,
    /// MAT elements counted from 1, as MATLAB indexes: sample `k` is element `k + 1`.
    Elements,
    /// Samples counted from 0, as Python indexes (the columns given in memory).
    Samples,
}

impl Rows {
    /// Sample `k` (from 0) as the file counts it.
    pub fn name(self, k: usize) -> String {
        match self {
            Rows::Csv => format!("row {}", k + 2),
            Rows::Elements => format!("element {}", k + 1),
            Rows::Samples => format!("sample {k}"),
        }
    }

    /// What a column is called.
    pub fn column(self) -> &'static str {
        match self {
            Rows::Csv | Rows::Samples => "column",
            Rows::Elements => "variable",
        }
    }

    /// How the rows are counted, appended to messages that name one.
    pub fn note(self) -> &'static str {
        match self {
            Rows::Csv => " (rows as a spreadsheet counts them: the header is row 1)",
            Rows::Elements => " (elements counted from 1, as MATLAB indexes)",
            Rows::Samples => " (samples counted from 0)",
        }
    }
}

/// One column as read, with the relative precision of its values (`f64::EPSILON`, or
/// `f32::EPSILON` for single precision) for the time step's tolerance.
#[derive(Debug, Clone)]
pub struct Column {
    /// The column's or variable's name.
    pub name: String,
    /// The values, one per sample.
    pub values: Vec<f64>,
    /// The relative precision the values were stored with.
    pub epsilon: f64,
}

impl Column {
    /// A column of doubles.
    pub fn new(name: &str, values: Vec<f64>) -> Self {
        Column {
            name: name.to_owned(),
            values,
            epsilon: f64::EPSILON,
        }
    }
}

/// Where the sample time comes from.
#[derive(Debug, Clone)]
pub enum Time {
    /// A time column \[s\].
    Column(Column),
    /// Given \[s\].
    Given(f64),
}

/// The checked data: the sample time from the time column (uniform, rounded to 1e-9 s, as
/// the file's time column is `k*ts` in decimal) or as given.
pub fn check(
    path: &Path,
    rows: Rows,
    time: Time,
    u: Column,
    y: Column,
) -> Result<IoData, LoopError> {
    let bad = |problem: String| LoopError::Data {
        path: path.to_owned(),
        problem,
    };
    let what = rows.column();
    let n = u.values.len();
    let mut lengths = vec![(&u.name, n), (&y.name, y.values.len())];
    if let Time::Column(t) = &time {
        lengths.insert(0, (&t.name, t.values.len()));
    }
    if lengths.iter().any(|&(_, len)| len != n) {
        let list: Vec<String> = lengths
            .iter()
            .map(|(name, len)| format!("`{name}` {len}"))
            .collect();
        return Err(bad(format!(
            "the {what}s differ in length: {}; every sample needs each of them",
            list.join(", ")
        )));
    }
    if n == 0 {
        return Err(bad("no samples".into()));
    }
    if n < 10 {
        return Err(bad(format!("only {n} samples")));
    }
    if n > MAX_SAMPLES {
        return Err(bad(format!(
            "{n} samples, more than the {MAX_SAMPLES} a data file may hold"
        )));
    }
    let mut all = vec![&u, &y];
    if let Time::Column(t) = &time {
        all.insert(0, t);
    }
    for c in &all {
        if let Some(k) = c.values.iter().position(|x| !x.is_finite()) {
            return Err(bad(format!(
                "{what} `{}`, {}: {} is not a finite number; gaps and NaN rows are not filled or dropped, \
                 so cut the record where it is whole{}",
                c.name,
                rows.name(k),
                c.values[k],
                rows.note()
            )));
        }
    }
    let ts = match &time {
        Time::Given(ts) => {
            if !(ts.is_finite() && *ts > 0.0) {
                return Err(bad(format!(
                    "the sample time {ts} s is not a positive number"
                )));
            }
            *ts
        }
        Time::Column(t) => sample_time(t, rows).map_err(bad)?,
    };
    for (c, max, unit, hint) in [
        (
            &y,
            MAX_POSITION,
            "m",
            "positions are read in metres: millimetres or encoder counts? convert them to metres",
        ),
        (
            &u,
            MAX_FORCE,
            "N",
            "forces are read in newtons: millinewtons, or not the force? convert it to newtons",
        ),
    ] {
        if let Some(k) = c.values.iter().position(|x| x.abs() > max) {
            return Err(bad(format!(
                "{what} `{}`, {}: {} is beyond ±{} {unit}; {hint}{}",
                c.name,
                rows.name(k),
                shown(c.values[k]),
                shown(max),
                rows.note()
            )));
        }
    }
    Ok(IoData {
        ts,
        u: u.values,
        y: y.values,
    })
}

/// The sample time of the time column `t` (at least two finite values), which must increase
/// uniformly: every step equal to the first within [`UNIFORM_TOLERANCE`] of the mean step
/// and the rounding of the stored values.
fn sample_time(t: &Column, rows: Rows) -> Result<f64, String> {
    let v = &t.values;
    let ts = (v[v.len() - 1] - v[0]) / (v.len() - 1) as f64;
    if !(ts > 0.0) {
        return Err(format!(
            "the time does not increase ({} `{}`)",
            rows.column(),
            t.name
        ));
    }
    let first = v[1] - v[0];
    let uneven = |k: usize| {
        let rounding = 4.0 * t.epsilon * v[k].abs().max(v[k - 1].abs());
        !((v[k] - v[k - 1] - first).abs() <= UNIFORM_TOLERANCE * ts + rounding)
    };
    // Steps in messages to 1e-12 s, without the decimal noise of differences.
    let shown = |dt: f64| (dt * 1e12).round() / 1e12;
    if let Some(k) = (1..v.len()).find(|&k| uneven(k)) {
        return Err(format!(
            "the time column is not uniformly sampled: {} steps {} s after {}, but {} steps {} s \
             after {}; the sample time is taken from the time {} `{}`, so every step must be the same \
             (a gap? cut the record where it is whole){}",
            rows.name(k),
            shown(v[k] - v[k - 1]),
            rows.name(k - 1),
            rows.name(1),
            shown(first),
            rows.name(0),
            rows.column(),
            t.name,
            rows.note()
        ));
    }
    // Round to the nearest multiple of 1e-9 s: the file's time column is k*ts in decimal.
    Ok((ts * 1e9).round() / 1e9)
}
