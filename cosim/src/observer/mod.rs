//! Recording: observers see the system at each communication point, after the exchange
//! (every input set for t_n) and before the step, so a row holds each variable at t_n.
//! They see it through a [`SystemView`], which reads variables but cannot set inputs or
//! step, so recording cannot change a run.
//!
//! [`CsvObserver`] writes fmpy-compatible CSV (first column `time`, then
//! `component.variable` columns) with decimation; it writes whole rows only, periodically
//! and on failure, so a failed run keeps every row recorded before the failure and a
//! crashed one every row but those of the last [`FLUSH_INTERVAL`]. [`MemoryObserver`]
//! keeps rows of values in memory, [`RealColumns`] numeric columns.

mod csv_observer;
mod csv_text;
mod real_columns;

pub use csv_observer::{CsvObserver, FLUSH_INTERVAL};
pub use real_columns::RealColumns;

use crate::buffer::Grouped;
use crate::error::Result;
use crate::slave::{ValueRef, VariableInfo};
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

    /// Reads the variables of `columns` at this point, one get call per slave and type.
    pub fn read(&mut self, columns: &mut Grouped) -> Result<()> {
        columns.read(self.system.slaves_mut())
    }
}

/// Something that looks at the system at communication points.
pub trait Observer {
    fn observe(&mut self, system: &mut SystemView<'_>) -> Result<()>;
    /// What `observe` reads (slave index and variable), exposed to the slaves before the
    /// run ([`crate::Slave::expose_for_getting`]). An observer that reads what it did not
    /// declare still reads the right values; of an isolated FMU, at the cost of a round
    /// trip the first time.
    fn reads(&self) -> Vec<(usize, ValueRef)> {
        Vec::new()
    }
    /// Makes everything observed so far durable; called at the end and when a run fails.
    fn flush(&mut self) -> Result<()>;
}

/// Keeps the rows in memory (tests, batch studies that post-process in process).
#[derive(Debug, Clone)]
pub struct MemoryObserver {
    pub columns: Vec<VarRef>,
    pub decimation: u64,
    pub times: Vec<f64>,
    pub rows: Vec<Vec<Value>>,
    /// The columns as read: one buffer per slave and type.
    reader: Grouped,
}

impl MemoryObserver {
    pub fn new(columns: Vec<VarRef>, decimation: u64) -> Self {
        MemoryObserver {
            reader: Grouped::new(&columns),
            columns,
            decimation: decimation.max(1),
            times: Vec::new(),
            rows: Vec::new(),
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
        system.read(&mut self.reader)?;
        let reader = &self.reader;
        let row = (0..self.columns.len()).map(|i| reader.value(i)).collect();
        self.times.push(point.time);
        self.rows.push(row);
        Ok(())
    }

    fn reads(&self) -> Vec<(usize, ValueRef)> {
        self.reader.refs()
    }

    fn flush(&mut self) -> Result<()> {
        Ok(())
    }
}
