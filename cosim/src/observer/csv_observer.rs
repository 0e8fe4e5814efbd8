//! [`CsvObserver`]: the result CSV of a run, formatted straight into a large buffer.

use std::fs::File;
use std::io::Write;
use std::path::Path;
use std::time::{Duration, Instant};

use super::csv_text::{push_real, push_text, push_value};
use super::{Observer, SystemView};
use crate::buffer::Grouped;
use crate::error::{Error, Result};
use crate::slave::ValueRef;
use crate::system::VarRef;

/// How often recorded rows are pushed to the file even without a failure, so that a crash
/// inside an FMU (which no error path sees) loses at most this much.
pub const FLUSH_INTERVAL: Duration = Duration::from_millis(250);

/// Rows held back at most (bytes) before they are written, whatever the interval.
const MAX_PENDING: usize = 1 << 20;

/// The clock is asked at most once per this many rows whether [`FLUSH_INTERVAL`] has
/// passed: at fractions of a microsecond a row that is still thousands of times per
/// interval, and reading the clock for every row would cost a tenth of a step.
const MAX_ROWS_PER_CLOCK: u32 = 64;

/// The stride between clock reads grows (doubling) only while the rows between two reads
/// took less than this, so slow rows (a slow FMU) are still checked every row.
const FAST_ROWS: Duration = Duration::from_millis(1);

/// CSV recording of chosen variables at every `decimation`-th communication point.
///
/// The columns are read in one get call per slave and type ([`Grouped`]) and formatted
/// into `pending` (shortest round-trip reals, `csv_text`), which goes to the
/// writer in one `write_all` at a row boundary, at least every [`FLUSH_INTERVAL`]: a
/// process that dies (a crashing FMU, a kill) leaves a file of whole rows, short of at
/// most the last interval, never a torn row.
#[derive(Debug)]
pub struct CsvObserver<W: Write> {
    out: W,
    /// Whole rows not yet written.
    pending: Vec<u8>,
    columns: Grouped,
    decimation: u64,
    /// Rows since the clock was last read, and the rows between reads.
    rows_since_clock: u32,
    rows_per_clock: u32,
    last_clock: Instant,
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
        let mut pending = Vec::with_capacity(MAX_PENDING + (64 << 10));
        pending.extend_from_slice(b"time");
        for c in &columns {
            pending.push(b',');
            push_text(&mut pending, &c.name);
        }
        pending.push(b'\n');
        let mut observer = CsvObserver {
            out,
            pending,
            columns: Grouped::new(&columns),
            decimation: decimation.max(1),
            rows_since_clock: 0,
            rows_per_clock: 1,
            last_clock: Instant::now(),
            last_flush: Instant::now(),
        };
        observer.flush()?;
        Ok(observer)
    }

    /// The underlying writer, every row written.
    pub fn into_inner(mut self) -> Result<W> {
        self.flush()?;
        Ok(self.out)
    }

    /// Whether the rows held back are due to be written.
    fn due(&mut self) -> bool {
        if self.pending.len() >= MAX_PENDING {
            return true;
        }
        self.rows_since_clock += 1;
        if self.rows_since_clock < self.rows_per_clock {
            return false;
        }
        self.rows_since_clock = 0;
        let now = Instant::now();
        self.rows_per_clock = if now - self.last_clock < FAST_ROWS {
            (self.rows_per_clock * 2).min(MAX_ROWS_PER_CLOCK)
        } else {
            1
        };
        self.last_clock = now;
        now - self.last_flush >= FLUSH_INTERVAL
    }
}

impl<W: Write> Observer for CsvObserver<W> {
    fn observe(&mut self, system: &mut SystemView<'_>) -> Result<()> {
        let point = system.point();
        if point.step % self.decimation != 0 && !point.last {
            return Ok(());
        }
        system.read(&mut self.columns)?;
        push_real(&mut self.pending, point.time);
        for &(buffer, at) in &self.columns.slots {
            self.pending.push(b',');
            push_value(&mut self.pending, &self.columns.buffers[buffer].values, at);
        }
        self.pending.push(b'\n');
        if self.due() {
            self.flush()?;
        }
        Ok(())
    }

    fn reads(&self) -> Vec<(usize, ValueRef)> {
        self.columns.refs()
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
