//! [`RealColumns`]: numeric columns in memory, one `Vec<f64>` per column. A loop that
//! reads its trace as columns (the study's tracking runs and candidates) needs neither a
//! row per point nor the values' type: the [`super::MemoryObserver`]'s `Vec<Value>` per
//! row was an allocation per communication point, and page faults and allocator work
//! were a third of a short run's time.

use super::{Observer, SystemView};
use crate::buffer::Grouped;
use crate::error::Result;
use crate::slave::ValueRef;
use crate::system::VarRef;
use crate::value::Value;

/// Records `columns` at every communication point as reals (integers and Booleans as
/// numbers, strings as NaN).
#[derive(Debug, Clone)]
pub struct RealColumns {
    reader: Grouped,
    data: Vec<Vec<f64>>,
}

impl RealColumns {
    /// Records `columns`, with room for `points` points before any reallocation.
    pub fn new(columns: &[VarRef], points: usize) -> Self {
        RealColumns {
            reader: Grouped::new(columns),
            data: columns.iter().map(|_| Vec::with_capacity(points)).collect(),
        }
    }

    /// Column `i` as recorded so far.
    pub fn column(&self, i: usize) -> &[f64] {
        &self.data[i]
    }

    /// The columns, in the order given.
    pub fn into_columns(self) -> Vec<Vec<f64>> {
        self.data
    }
}

impl Observer for RealColumns {
    fn observe(&mut self, system: &mut SystemView<'_>) -> Result<()> {
        system.read(&mut self.reader)?;
        for (i, column) in self.data.iter_mut().enumerate() {
            column.push(match self.reader.value(i) {
                Value::Real(x) => x,
                Value::Integer(x) => f64::from(x),
                Value::Boolean(b) => f64::from(u8::from(b)),
                Value::String(_) => f64::NAN,
            });
        }
        Ok(())
    }

    fn reads(&self) -> Vec<(usize, ValueRef)> {
        self.reader.refs()
    }

    fn flush(&mut self) -> Result<()> {
        Ok(())
    }
}
