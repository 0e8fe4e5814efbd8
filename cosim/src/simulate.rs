//! One call from an SSP file to a result CSV: what `pgnn simulate` and `pgnn batch` run.

use std::path::Path;

use crate::algorithm::{Algorithm, AlgorithmKind, GaussSeidel, Jacobi};
use crate::error::{Error, Result};
use crate::execution::{Execution, Experiment, ProgressHook, Summary};
use crate::observer::CsvObserver;
use crate::ssp::{LoadOptions, load};
use crate::system::{System, VarRef};
use crate::value::Value;
use model_description::Causality;

/// Options of a simulation run.
#[derive(Debug, Clone)]
pub struct SimulateOptions {
    pub step: f64,
    /// Default: the SSD's DefaultExperiment startTime, else 0.
    pub start_time: Option<f64>,
    /// Default: the SSD's DefaultExperiment stopTime (required from one or the other).
    pub stop_time: Option<f64>,
    pub algorithm: AlgorithmKind,
    /// Jacobi only: step the FMUs in parallel.
    pub parallel: bool,
    /// `component.variable` and its value as text, applied after the parameter bindings.
    pub sets: Vec<(String, String)>,
    /// Columns to record; empty records every output of every component.
    pub record: Vec<String>,
    pub decimation: u64,
    pub load: LoadOptions,
}

impl Default for SimulateOptions {
    fn default() -> Self {
        SimulateOptions {
            step: 1e-4,
            start_time: None,
            stop_time: None,
            algorithm: AlgorithmKind::GaussSeidel,
            parallel: false,
            sets: Vec::new(),
            record: Vec::new(),
            decimation: 1,
            load: LoadOptions::default(),
        }
    }
}

/// Splits `component.variable=value`.
pub fn parse_assignment(text: &str) -> Result<(String, String)> {
    match text.split_once('=') {
        Some((name, value)) if !name.trim().is_empty() => {
            Ok((name.trim().to_owned(), value.to_owned()))
        }
        _ => Err(Error::InvalidValue {
            variable: text.to_owned(),
            value: String::new(),
            expected: "an assignment component.variable=value".into(),
        }),
    }
}

/// Every output of every slave (Real, Integer, Boolean and String), in system order.
pub fn all_outputs(system: &System) -> Vec<VarRef> {
    let mut out = Vec::new();
    for (i, slave) in system.slaves().iter().enumerate() {
        for v in slave.variables() {
            if v.causality == Causality::Output {
                out.push(VarRef {
                    slave: i,
                    value_reference: v.value_reference,
                    value_type: v.value_type,
                    name: format!("{}.{}", slave.name(), v.name),
                });
            }
        }
    }
    out
}

/// Loads `system_path`, runs it and writes the CSV `out`.
pub fn simulate_ssp(
    system_path: &Path,
    out: &Path,
    options: &SimulateOptions,
    progress: Option<ProgressHook<'_>>,
) -> Result<Summary> {
    let mut loaded = load(system_path, &options.load)?;
    let experiment = Experiment {
        start: options.start_time.or(loaded.start_time).unwrap_or(0.0),
        stop: options.stop_time.or(loaded.stop_time).ok_or_else(|| {
            Error::Experiment(format!(
                "{} has no DefaultExperiment stopTime: give a stop time",
                system_path.display()
            ))
        })?,
        step: options.step,
    };
    let mut start_values = loaded.parameters.clone();
    for (name, text) in &options.sets {
        let var = loaded.system.resolve(name)?;
        let value = Value::parse(var.value_type, text, name)?;
        start_values.push((var, value));
    }
    let columns = if options.record.is_empty() {
        all_outputs(&loaded.system)
    } else {
        options
            .record
            .iter()
            .map(|name| loaded.system.resolve(name))
            .collect::<Result<Vec<_>>>()?
    };
    let mut csv = CsvObserver::create(out, columns, options.decimation)?;
    let mut gs = GaussSeidel::new();
    let mut jacobi = if options.parallel {
        Jacobi::parallel()
    } else {
        Jacobi::new()
    };
    let algorithm: &mut dyn Algorithm = match options.algorithm {
        AlgorithmKind::GaussSeidel => &mut gs,
        AlgorithmKind::Jacobi => &mut jacobi,
    };
    let every = progress.as_ref().map_or(0, |p| p.every);
    let mut outer = progress;
    // A local closure, so the hook's lifetime is that of the execution's borrows.
    let mut forward = |p: &crate::execution::Progress| {
        if let Some(hook) = outer.as_mut() {
            (hook.callback)(p);
        }
    };
    let mut exec = Execution::new(&mut loaded.system, algorithm, experiment);
    exec.start_values = start_values;
    exec.observers.push(&mut csv);
    if every > 0 {
        exec.progress = Some(ProgressHook {
            every,
            callback: &mut forward,
        });
    }
    exec.run()
}
