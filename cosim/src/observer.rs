//! Recording: observers see the system at each communication point, after the exchange
//! (every input set for t_n) and before the step, so a row holds each variable at t_n.
//! They see it through a [`SystemView`], which reads variables but cannot set inputs or
//! step, so recording cannot change a run.
//!
//! [`CsvObserver`] writes fmpy-compatible CSV (first column `time`, then
//! `component.variable` columns) with decimation; it writes whole rows only, periodically
//! and on failure, so a failed run keeps every row recorded before the failure and a
//! crashed one every row but those of the last [`FLUSH_INTERVAL`].

use std::fs::File;
use std::io::Write;
use std::path::Path;
use std::time::{Duration, Instant};

use crate::error::{Error, Result};
use crate::slave::VariableInfo;
use crate::system::{System, VarRef};
use crate::value::Value;

/// A communication point as observers see it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Point {
    pub step: u64,
    pub time: f64,
    /// The last point of the run (stop time), recorded whatever the decimation.
    pub last: bool,
}

/// The system at one communication point, read-only: values by [`VarRef`], names, the
/// slaves' variables and the time. (Reading goes through `&mut self` because an FMU's get
/// functions need the instance exclusively.)
pub struct SystemView<'a> {
    system: &'a mut System,
    point: Point,
}

impl std::fmt::Debug for SystemView<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SystemView")
            .field("system", &self.system)
            .field("point", &self.point)
            .finish()
    }
}

impl<'a> SystemView<'a> {
    pub fn new(system: &'a mut System, point: Point) -> Self {
        SystemView { system, point }
    }

    pub fn point(&self) -> Point {
        self.point
    }

    pub fn time(&self) -> f64 {
        self.point.time
    }

    /// The names of the slaves, in system order (the `slave` index of a [`VarRef`]).
    pub fn slave_names(&self) -> Vec<&str> {
        self.system.slaves().iter().map(|s| s.name()).collect()
    }

    /// The variables of slave `slave`.
    pub fn variables(&self, slave: usize) -> &[VariableInfo] {
        self.system.slaves()[slave].variables()
    }

    /// Resolves `component.variable`.
    pub fn resolve(&self, name: &str) -> Result<VarRef> {
        self.system.resolve(name)
    }

    /// The value of `var` at this point.
    pub fn get(&mut self, var: &VarRef) -> Result<Value> {
        self.system.slaves_mut()[var.slave].get_value(var.value_reference, var.value_type)
    }
}

/// Something that looks at the system at communication points.
pub trait Observer {
    fn observe(&mut self, system: &mut SystemView<'_>) -> Result<()>;
    /// Makes everything observed so far durable; called at the end and when a run fails.
    fn flush(&mut self) -> Result<()>;
}

/// Reads the chosen variables.
fn read_all(columns: &[VarRef], system: &mut SystemView<'_>, row: &mut Vec<Value>) -> Result<()> {
    row.clear();
    for c in columns {
        row.push(system.get(c)?);
    }
    Ok(())
}

/// How often recorded rows are pushed to the file even without a failure, so that a crash
/// inside an FMU (which no error path sees) loses at most this much.
pub const FLUSH_INTERVAL: Duration = Duration::from_millis(250);

/// Rows held back at most (bytes) before they are written, whatever the interval.
const MAX_PENDING: usize = 1 << 20;

/// CSV recording of chosen variables at every `decimation`-th communication point.
///
/// Rows are formatted whole into a buffer and the buffer goes to the writer in one
/// `write_all` at a row boundary, at least every [`FLUSH_INTERVAL`]: a process that dies
/// (a crashing FMU, a kill) leaves a file of whole rows, short of at most the last
/// interval, never a torn row.
#[derive(Debug)]
pub struct CsvObserver<W: Write> {
    out: W,
    /// Whole rows not yet written.
    pending: Vec<u8>,
    format: csv::WriterBuilder,
    columns: Vec<VarRef>,
    decimation: u64,
    row: Vec<Value>,
    fields: Vec<String>,
    last_flush: Instant,
}

impl CsvObserver<File> {
    /// Creates (truncates) `path` and writes the header.
    pub fn create(path: impl AsRef<Path>, columns: Vec<VarRef>, decimation: u64) -> Result<Self> {
        let path = path.as_ref();
        let file = File::create(path).map_err(Error::file(path))?;
        Self::new(file, columns, decimation)
    }
}

impl<W: Write> CsvObserver<W> {
    /// Writes the header `time,<columns>` (at once); `decimation` 0 is taken as 1.
    pub fn new(out: W, columns: Vec<VarRef>, decimation: u64) -> Result<Self> {
        let mut format = csv::WriterBuilder::new();
        // A row's own buffer: what does not fit goes on to `pending` in pieces, still
        // before the row is written.
        format.buffer_capacity(1024);
        let mut observer = CsvObserver {
            out,
            pending: Vec::with_capacity(64 << 10),
            format,
            fields: Vec::with_capacity(columns.len() + 1),
            row: Vec::with_capacity(columns.len()),
            columns,
            decimation: decimation.max(1),
            last_flush: Instant::now(),
        };
        let header: Vec<String> = std::iter::once("time".to_owned())
            .chain(observer.columns.iter().map(|c| c.name.clone()))
            .collect();
        observer.push_row(&header)?;
        observer.flush()?;
        Ok(observer)
    }

    /// Formats one record onto `pending`.
    fn push_row(&mut self, fields: &[String]) -> Result<()> {
        // The buffer moves into a writer for the one record and back: no copy.
        let mut writer = self.format.from_writer(std::mem::take(&mut self.pending));
        writer.write_record(fields)?;
        self.pending = writer
            .into_inner()
            .map_err(|e| Error::Io(std::io::Error::other(e.to_string())))?;
        Ok(())
    }

    /// The underlying writer, every row written.
    pub fn into_inner(mut self) -> Result<W> {
        self.flush()?;
        Ok(self.out)
    }
}

impl<W: Write> Observer for CsvObserver<W> {
    fn observe(&mut self, system: &mut SystemView<'_>) -> Result<()> {
        let point = system.point();
        if point.step % self.decimation != 0 && !point.last {
            return Ok(());
        }
        read_all(&self.columns, system, &mut self.row)?;
        let mut fields = std::mem::take(&mut self.fields);
        fields.clear();
        fields.push(format!("{:?}", point.time));
        fields.extend(self.row.iter().map(ToString::to_string));
        let pushed = self.push_row(&fields);
        self.fields = fields;
        pushed?;
        if self.pending.len() >= MAX_PENDING || self.last_flush.elapsed() >= FLUSH_INTERVAL {
            self.flush()?;
        }
        Ok(())
    }

    fn flush(&mut self) -> Result<()> {
        if !self.pending.is_empty() {
            self.out.write_all(&self.pending)?;
            self.pending.clear();
        }
        self.out.flush()?;
        self.last_flush = Instant::now();
        Ok(())
    }
}

/// Keeps the rows in memory (tests, batch studies that post-process in process).
#[derive(Debug, Clone, Default)]
pub struct MemoryObserver {
    pub columns: Vec<VarRef>,
    pub decimation: u64,
    pub times: Vec<f64>,
    pub rows: Vec<Vec<Value>>,
}

impl MemoryObserver {
    pub fn new(columns: Vec<VarRef>, decimation: u64) -> Self {
        MemoryObserver {
            columns,
            decimation: decimation.max(1),
            ..Default::default()
        }
    }

    /// The recorded series of column `i` as reals (NaN for non-numeric values).
    pub fn real_column(&self, i: usize) -> Vec<f64> {
        self.rows
            .iter()
            .map(|r| match r.get(i) {
                Some(Value::Real(x)) => *x,
                Some(Value::Integer(x)) => f64::from(*x),
                Some(Value::Boolean(b)) => f64::from(u8::from(*b)),
                _ => f64::NAN,
            })
            .collect()
    }
}

impl Observer for MemoryObserver {
    fn observe(&mut self, system: &mut SystemView<'_>) -> Result<()> {
        let point = system.point();
        if point.step % self.decimation != 0 && !point.last {
            return Ok(());
        }
        let mut row = Vec::with_capacity(self.columns.len());
        read_all(&self.columns, system, &mut row)?;
        self.times.push(point.time);
        self.rows.push(row);
        Ok(())
    }

    fn flush(&mut self) -> Result<()> {
        Ok(())
    }
}
