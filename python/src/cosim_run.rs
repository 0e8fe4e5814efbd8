//! `pgnn simulate` for Python: the same run (`simulate_ssp_observed`,
//! `simulate_fmu_observed`) with the recorded columns kept in memory instead of a CSV.

use std::path::PathBuf;
use std::sync::Arc;
use std::time::Duration;

use pgnn_cosim::algorithm::AlgorithmKind;
use pgnn_cosim::execution::{Progress, ProgressHook};
use pgnn_cosim::isolate::HostCommand;
use pgnn_cosim::observer::{MemoryObserver, Observer, SystemView};
use pgnn_cosim::simulate::{SimulateOptions, simulate_ssp_observed};
use pgnn_cosim::single_fmu::{instance_name, simulate_fmu_observed};
use pgnn_cosim::system::VarRef;
use pgnn_cosim::{Causality, Value, ValueType};
use serde_json::{Value as Json, json};

use crate::errors::Failure;
use crate::job::Reporter;

/// What a simulation is given.
#[derive(Debug, Clone)]
pub struct Simulate {
    pub system: PathBuf,
    pub input: Option<PathBuf>,
    /// `None`: the FMUs' DefaultExperiment step, as `pgnn simulate`.
    pub step: Option<f64>,
    pub start_time: Option<f64>,
    pub stop_time: Option<f64>,
    pub algorithm: String,
    pub sets: Vec<(String, String)>,
    pub record: Vec<String>,
    pub decimation: u64,
    /// The host command of isolated FMUs (`None`: in process).
    pub isolate: Option<(PathBuf, Vec<String>)>,
    pub call_timeout: Option<f64>,
}

/// One recorded column.
#[derive(Debug, Clone)]
pub enum Column {
    Real(Vec<f64>),
    Integer(Vec<i32>),
    Boolean(Vec<bool>),
    String(Vec<String>),
}

/// The recorded run: the time column, then each variable by name.
#[derive(Debug, Clone)]
pub struct Recorded {
    pub time: Vec<f64>,
    pub columns: Vec<(String, Column)>,
    pub summary: Json,
}

/// The recording: the columns the CSV would hold, resolved at the first communication
/// point (the system exists only inside the run), then a [`MemoryObserver`] of them.
struct Recorder {
    /// The FMU's instance name when the system is one FMU (columns by bare name).
    single: Option<String>,
    record: Vec<String>,
    decimation: u64,
    memory: Option<MemoryObserver>,
}

impl Recorder {
    fn columns(&self, view: &SystemView<'_>) -> pgnn_cosim::Result<Vec<VarRef>> {
        let full = |name: &str| match &self.single {
            Some(instance) => format!("{instance}.{name}"),
            None => name.to_owned(),
        };
        let names: Vec<String> = if !self.record.is_empty() {
            self.record.clone()
        } else {
            let slaves: Vec<String> = view.slave_names().iter().map(|s| s.to_string()).collect();
            let mut names = Vec::new();
            for (i, slave) in slaves.iter().enumerate() {
                if self.single.as_ref().is_some_and(|s| s != slave) {
                    continue;
                }
                for v in view.variables(i) {
                    if v.causality == Causality::Output {
                        names.push(match &self.single {
                            Some(_) => v.name.clone(),
                            None => format!("{slave}.{}", v.name),
                        });
                    }
                }
            }
            names
        };
        names
            .iter()
            .map(|n| {
                let mut var = view.resolve(&full(n))?;
                var.name = n.clone();
                Ok(var)
            })
            .collect()
    }
}

impl Observer for Recorder {
    fn observe(&mut self, view: &mut SystemView<'_>) -> pgnn_cosim::Result<()> {
        if self.memory.is_none() {
            self.memory = Some(MemoryObserver::new(self.columns(view)?, self.decimation));
        }
        match self.memory.as_mut() {
            Some(m) => m.observe(view),
            None => Ok(()),
        }
    }

    fn flush(&mut self) -> pgnn_cosim::Result<()> {
        Ok(())
    }
}

fn algorithm(name: &str) -> Result<(AlgorithmKind, bool), Failure> {
    match name {
        "gauss-seidel" => Ok((AlgorithmKind::GaussSeidel, false)),
        "jacobi" => Ok((AlgorithmKind::Jacobi, false)),
        "jacobi-parallel" => Ok((AlgorithmKind::Jacobi, true)),
        other => Err(Failure::setting(format!(
            "unknown algorithm `{other}`; expected gauss-seidel, jacobi or jacobi-parallel"
        ))),
    }
}

/// Whether `path` is a single FMU (by its extension, as fmpy decides).
fn is_fmu(path: &std::path::Path) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("fmu"))
}

/// Runs the system and returns what it recorded.
pub fn simulate(a: Simulate, rep: &Reporter) -> Result<Recorded, Failure> {
    if let Some(step) = a.step {
        if !(step > 0.0 && step.is_finite()) {
            return Err(Failure::setting(format!(
                "{step} is not a positive finite number"
            )));
        }
    }
    if a.decimation == 0 {
        return Err(Failure::setting("decimation must be at least 1"));
    }
    let (kind, parallel) = algorithm(&a.algorithm)?;
    let mut options = SimulateOptions {
        step: a.step,
        start_time: a.start_time,
        stop_time: a.stop_time,
        algorithm: kind,
        parallel,
        sets: a.sets.clone(),
        record: a.record.clone(),
        decimation: a.decimation,
        interrupt: Some(Arc::clone(&rep.interrupt)),
        ..SimulateOptions::default()
    };
    options.load.instantiate.echo_log = true;
    if let Some((program, args)) = &a.isolate {
        let timeout = match a.call_timeout {
            Some(s) if s > 0.0 && s.is_finite() && s < 1e9 => Some(Duration::from_secs_f64(s)),
            Some(s) => {
                return Err(Failure::setting(format!(
                    "call_timeout {s} is not a number of seconds > 0"
                )));
            }
            None => None,
        };
        options.load.isolate = Some(HostCommand {
            program: program.clone(),
            args: args.iter().map(Into::into).collect(),
            call_timeout: timeout,
        });
    } else if a.call_timeout.is_some() {
        return Err(Failure::setting("call_timeout goes with isolate=True"));
    }
    let single = is_fmu(&a.system);
    if a.input.is_some() && !single {
        return Err(Failure::setting(
            "input applies to a single .fmu; an SSP connects its inputs",
        ));
    }
    let mut recorder = Recorder {
        single: single.then(|| instance_name(&a.system)),
        record: a.record.clone(),
        decimation: a.decimation,
        memory: None,
    };
    let mut update = |p: &Progress| rep.notify("simulate", p.step, p.steps);
    let hook = Some(ProgressHook {
        every: 1000,
        callback: &mut update,
    });
    let summary = {
        let extra: &mut [&mut dyn Observer] = &mut [&mut recorder];
        if single {
            simulate_fmu_observed(&a.system, a.input.as_deref(), None, &options, hook, extra)
        } else {
            simulate_ssp_observed(&a.system, None, &options, hook, extra)
        }
    }?;
    let summary = json!({
        "steps": summary.steps,
        "end_time": summary.end_time,
        "wall_s": summary.wall.as_secs_f64(),
        "ended_by": summary.ended_by.as_ref().map(|e| json!({
            "component": e.slave, "time": e.time, "reason": e.reason,
        })),
    });
    let Some(memory) = recorder.memory else {
        return Ok(Recorded {
            time: Vec::new(),
            columns: Vec::new(),
            summary,
        });
    };
    let columns = memory
        .columns
        .iter()
        .enumerate()
        .map(|(i, var)| {
            let cells = memory.rows.iter().map(|r| &r[i]);
            let column = match var.value_type {
                ValueType::Real => Column::Real(
                    cells
                        .map(|v| match v {
                            Value::Real(x) => *x,
                            _ => f64::NAN,
                        })
                        .collect(),
                ),
                ValueType::Integer => Column::Integer(
                    cells
                        .map(|v| match v {
                            Value::Integer(x) => *x,
                            _ => 0,
                        })
                        .collect(),
                ),
                ValueType::Boolean => {
                    Column::Boolean(cells.map(|v| matches!(v, Value::Boolean(true))).collect())
                }
                ValueType::String => Column::String(
                    cells
                        .map(|v| match v {
                            Value::String(s) => s.clone(),
                            other => other.to_string(),
                        })
                        .collect(),
                ),
            };
            (var.name.clone(), column)
        })
        .collect();
    Ok(Recorded {
        time: memory.times,
        columns,
        summary,
    })
}
