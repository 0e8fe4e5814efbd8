//! Inputs of a single FMU from a CSV in fmpy's format: first column `time`, then one
//! column per input variable. A [`SignalSource`] slave holds the table and offers each
//! column as an output, connected to the FMU's input of the same name, so the algorithm's
//! exchange applies the value of communication point t before the step from t, as fmpy's
//! `simulate_fmu(input=...)` does with `Input.apply(time)`.
//!
//! The values at t are fmpy's (`fmpy.simulation.Input.interpolate` with `after_event`):
//! before the first row the first value, after the last row the last value; a continuous
//! Real input is interpolated linearly between the rows around t (at a repeated time, the
//! value after the repetition); every other input (Integer, Boolean, discrete Real) holds
//! the value of the last row whose time is <= t (times within `math.isclose` of t count as
//! equal). fmpy also inserts extra communication points at input events when the FMU can
//! vary its step; this master keeps its fixed grid, so put events on the grid.

use std::path::{Path, PathBuf};

use model_description::{Causality, Variability};

use crate::error::{Error, Result};
use crate::slave::{Slave, StepOutcome, VariableInfo};
use crate::value::{Value, ValueType};

/// Python's `math.isclose` with its defaults (relative 1e-9, absolute 0), as fmpy uses it.
fn isclose(a: f64, b: f64) -> bool {
    a == b || (a - b).abs() <= 1e-9 * a.abs().max(b.abs())
}

/// One column of the table: its target's type and whether fmpy interpolates it.
#[derive(Debug, Clone)]
struct Column {
    name: String,
    value_type: ValueType,
    continuous: bool,
    values: Vec<Value>,
}

/// The parsed input CSV, typed by the FMU's input variables.
#[derive(Debug, Clone)]
pub struct InputTable {
    times: Vec<f64>,
    columns: Vec<Column>,
}

impl InputTable {
    /// Reads `path`; every column after `time` must name an input of `variables`. Only a
    /// regular file of at most `max_text_size` bytes (the run's `--max-text-size`) is read
    /// (a FIFO would block, a device or a huge file would exhaust the memory).
    pub fn read(path: &Path, variables: &[VariableInfo], max_text_size: u64) -> Result<Self> {
        let text = untrusted_input::read_text(path, max_text_size)?;
        Self::parse(&text, path, variables)
    }

    /// Parses CSV text (`path` only names the file in errors).
    pub fn parse(text: &str, path: &Path, variables: &[VariableInfo]) -> Result<Self> {
        let bad = |problem: String| Error::InputCsv {
            path: PathBuf::from(path),
            problem,
        };
        let mut reader = csv::ReaderBuilder::new()
            .trim(csv::Trim::All)
            .from_reader(text.as_bytes());
        let header = reader.headers()?.clone();
        if header.get(0) != Some("time") {
            return Err(bad("the first column must be \"time\"".into()));
        }
        let mut columns = Vec::new();
        for name in header.iter().skip(1) {
            let var = variables
                .iter()
                .find(|v| v.name == name && v.causality == Causality::Input)
                .ok_or_else(|| bad(format!("column \"{name}\" is not an input of the FMU")))?;
            if var.value_type == ValueType::String {
                return Err(bad(format!("String input \"{name}\" is not supported")));
            }
            if columns.iter().any(|c: &Column| c.name == name) {
                return Err(bad(format!("column \"{name}\" appears twice")));
            }
            columns.push(Column {
                name: name.to_owned(),
                value_type: var.value_type,
                continuous: var.value_type == ValueType::Real
                    && !matches!(
                        var.variability,
                        Variability::Discrete | Variability::Tunable
                    ),
                values: Vec::new(),
            });
        }
        let mut times = Vec::new();
        for (i, record) in reader.records().enumerate() {
            let record = record?;
            let row = i + 2;
            let time: f64 = record
                .get(0)
                .and_then(|t| t.parse().ok())
                .filter(|t: &f64| t.is_finite())
                .ok_or_else(|| bad(format!("line {row}: the time is not a finite number")))?;
            if times.last().is_some_and(|&last| time < last) {
                return Err(bad(format!("line {row}: the time {time} goes backwards")));
            }
            times.push(time);
            for (j, column) in columns.iter_mut().enumerate() {
                let field = record.get(j + 1).unwrap_or("");
                let what = format!("{} (line {row})", column.name);
                let value = match column.value_type {
                    // fmpy reads "True"/"False" as booleans too.
                    ValueType::Boolean => match field {
                        "True" => Value::Boolean(true),
                        "False" => Value::Boolean(false),
                        _ => Value::parse(ValueType::Boolean, field, &what)?,
                    },
                    ValueType::Integer => Value::parse(ValueType::Real, field, &what)?
                        .convert_to(ValueType::Integer, &what)?,
                    ty => Value::parse(ty, field, &what)?,
                };
                column.values.push(value);
            }
        }
        if times.is_empty() {
            return Err(bad("no rows".into()));
        }
        Ok(InputTable { times, columns })
    }

    /// A table of one Real column `name` held between its rows (not interpolated): the
    /// value at a communication point is exactly the row's whose time is that point. For a
    /// signal computed in the program rather than read from a file (the study's envelope
    /// reference); `times` must increase and match `values` in length.
    pub fn held_real(name: &str, times: Vec<f64>, values: Vec<f64>) -> Result<Self> {
        let bad = |problem: String| Error::InputCsv {
            path: PathBuf::from(format!("<{name} signal>")),
            problem,
        };
        if times.is_empty() || times.len() != values.len() {
            return Err(bad(format!(
                "{} times for {} values",
                times.len(),
                values.len()
            )));
        }
        if let Some(i) = (1..times.len()).find(|&i| !(times[i] > times[i - 1])) {
            return Err(bad(format!("time does not increase at row {i}")));
        }
        Ok(InputTable {
            times,
            columns: vec![Column {
                name: name.to_owned(),
                value_type: ValueType::Real,
                continuous: false,
                values: values.into_iter().map(Value::Real).collect(),
            }],
        })
    }

    /// The input names, in column order.
    pub fn names(&self) -> impl Iterator<Item = &str> {
        self.columns.iter().map(|c| c.name.as_str())
    }

    /// The value of column `j` at time `time`, as fmpy's `Input.apply(time,
    /// after_event=True)` computes it.
    pub fn value(&self, j: usize, time: f64) -> Value {
        let column = &self.columns[j];
        let (t, v) = (&self.times, &column.values);
        let n = t.len();
        if n < 2 {
            return v[0].clone();
        }
        // numpy.searchsorted(t, time), side left.
        let i0 = t.partition_point(|&x| x < time);
        if i0 == 0 {
            return v[0].clone();
        }
        if i0 == n {
            return v[n - 1].clone();
        }
        if !column.continuous {
            let mut i = i0 - 1;
            while i + 1 < n && (t[i + 1] < time || isclose(time, t[i + 1])) {
                i += 1;
            }
            return v[i].clone();
        }
        let mut i0 = i0;
        if isclose(time, t[i0]) && i0 < n - 1 && isclose(t[i0], t[i0 + 1]) {
            while i0 < n - 1 && isclose(t[i0], t[i0 + 1]) {
                i0 += 1;
            }
            return v[i0].clone();
        }
        let (t0, t1) = (t[i0 - 1], t[i0]);
        let w0 = (t1 - time) / (t1 - t0);
        let w1 = 1.0 - w0;
        match (&v[i0 - 1], &v[i0]) {
            (Value::Real(v0), Value::Real(v1)) => Value::Real(w0 * v0 + w1 * v1),
            _ => v[i0].clone(),
        }
    }
}

/// A slave whose outputs are the table's columns at its current time (the communication
/// point it last stepped to).
#[derive(Debug)]
pub struct SignalSource {
    name: String,
    table: InputTable,
    variables: Vec<VariableInfo>,
    time: f64,
}

impl SignalSource {
    pub fn new(name: &str, table: InputTable) -> Self {
        let variables = table
            .columns
            .iter()
            .enumerate()
            .map(|(j, c)| VariableInfo::new(&c.name, j as u32, c.value_type, Causality::Output))
            .collect();
        SignalSource {
            name: name.to_owned(),
            table,
            variables,
            time: 0.0,
        }
    }

    /// The values at `time` of every column, as start values before initialization (fmpy
    /// applies the inputs in initialization mode).
    pub fn values_at(&self, time: f64) -> Vec<(String, Value)> {
        (0..self.table.columns.len())
            .map(|j| {
                (
                    self.table.columns[j].name.clone(),
                    self.table.value(j, time),
                )
            })
            .collect()
    }

    fn get(&self, vr: u32) -> Result<Value> {
        let j = vr as usize;
        if j >= self.table.columns.len() {
            return Err(Error::Usage {
                instance: self.name.clone(),
                why: format!("no input column with value reference {vr}"),
            });
        }
        Ok(self.table.value(j, self.time))
    }

    fn read_only(&self) -> Result<()> {
        Err(Error::Usage {
            instance: self.name.clone(),
            why: "the input table has no inputs".into(),
        })
    }
}

impl Slave for SignalSource {
    fn name(&self) -> &str {
        &self.name
    }

    fn variables(&self) -> &[VariableInfo] {
        &self.variables
    }

    fn setup_experiment(&mut self, start: f64, _stop: Option<f64>) -> Result<()> {
        self.time = start;
        Ok(())
    }

    fn enter_initialization_mode(&mut self) -> Result<()> {
        Ok(())
    }

    fn exit_initialization_mode(&mut self) -> Result<()> {
        Ok(())
    }

    /// Moves to t + h: the execution computes h as t_{n+1} - t_n, so t + h is t_{n+1}
    /// exactly whenever t_n and t_{n+1} are within a factor of two (Sterbenz), as on a
    /// grid from 0.
    fn do_step(&mut self, t: f64, h: f64) -> Result<StepOutcome> {
        self.time = t + h;
        Ok(StepOutcome::Completed)
    }

    fn terminate(&mut self) -> Result<()> {
        Ok(())
    }

    fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<()> {
        for (vr, o) in vrs.iter().zip(out.iter_mut()) {
            if let Value::Real(x) = self.get(*vr)? {
                *o = x;
            }
        }
        Ok(())
    }

    fn set_real(&mut self, _: &[u32], _: &[f64]) -> Result<()> {
        self.read_only()
    }

    fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> Result<()> {
        for (vr, o) in vrs.iter().zip(out.iter_mut()) {
            if let Value::Integer(x) = self.get(*vr)? {
                *o = x;
            }
        }
        Ok(())
    }

    fn set_integer(&mut self, _: &[u32], _: &[i32]) -> Result<()> {
        self.read_only()
    }

    fn get_boolean(&mut self, vrs: &[u32], out: &mut [bool]) -> Result<()> {
        for (vr, o) in vrs.iter().zip(out.iter_mut()) {
            if let Value::Boolean(x) = self.get(*vr)? {
                *o = x;
            }
        }
        Ok(())
    }

    fn set_boolean(&mut self, _: &[u32], _: &[bool]) -> Result<()> {
        self.read_only()
    }

    fn get_string(&mut self, vrs: &[u32]) -> Result<Vec<String>> {
        Ok(vec![String::new(); vrs.len()])
    }

    fn set_string(&mut self, _: &[u32], _: &[&str]) -> Result<()> {
        self.read_only()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn vars() -> Vec<VariableInfo> {
        vec![
            VariableInfo::new("u", 0, ValueType::Real, Causality::Input),
            VariableInfo::new("k", 1, ValueType::Integer, Causality::Input),
            VariableInfo::new("b", 2, ValueType::Boolean, Causality::Input),
            VariableInfo::new("y", 3, ValueType::Real, Causality::Output),
        ]
    }

    fn table(text: &str) -> Result<InputTable> {
        InputTable::parse(text, Path::new("in.csv"), &vars())
    }

    #[test]
    fn reals_interpolate_and_discrete_values_hold_as_in_fmpy() {
        let t = table("time,u,k,b\n0,0,1,0\n1,10,2,1\n1,20,3,0\n2,40,4,1\n").unwrap();
        let r = |time| t.value(0, time);
        assert_eq!(r(-1.0), Value::Real(0.0));
        assert_eq!(r(0.25), Value::Real(2.5));
        // At the repeated time: the value after the event.
        assert_eq!(r(1.0), Value::Real(20.0));
        assert_eq!(r(1.5), Value::Real(30.0));
        assert_eq!(r(3.0), Value::Real(40.0));
        assert_eq!(t.value(1, 0.999), Value::Integer(1));
        assert_eq!(t.value(1, 1.0), Value::Integer(3));
        assert_eq!(t.value(1, 1.0 - 1e-12), Value::Integer(3));
        assert_eq!(t.value(1, 1.999), Value::Integer(3));
        assert_eq!(t.value(2, 1.5), Value::Boolean(false));
        assert_eq!(t.value(2, 2.0), Value::Boolean(true));
    }

    #[test]
    fn bad_tables_are_refused_with_the_reason() {
        let msg = |text| table(text).unwrap_err().to_string();
        assert!(msg("t,u\n0,1\n").contains("first column must be \"time\""));
        assert!(msg("time,y\n0,1\n").contains("\"y\" is not an input"));
        assert!(msg("time,u\n1,1\n0,2\n").contains("line 3: the time 0 goes backwards"));
        assert!(msg("time,k\n0,1.5\n").contains("k (line 2)"));
        assert!(msg("time,u\n").contains("no rows"));
    }
}
