//! Mock slaves: a few real variables, outputs computed from inputs on get (direct
//! feedthrough where declared), a state updated by `do_step`, and a shared call log. A mock
//! can fail, discard or terminate from a given time on.

use std::sync::{Arc, Mutex};

use pgnn_cosim::Causality;
use pgnn_cosim::import::Status;
use pgnn_cosim::{
    Error, FmuLog, InstanceError, Result, Slave, StepOutcome, ValueType, VariableInfo,
};

pub type Log = Arc<Mutex<Vec<String>>>;

/// Recomputes outputs from inputs and state (`reals` indexed by value reference).
pub type Outputs = fn(&mut [f64]);
/// Advances the state from t by h.
pub type Step = fn(&mut [f64], f64, f64);

pub struct Mock {
    name: String,
    variables: Vec<VariableInfo>,
    reals: Vec<f64>,
    outputs: Outputs,
    step: Step,
    /// From this time on, do_step fails with fmi2Error.
    pub fail_at: Option<f64>,
    /// From this time on, do_step returns Discarded (fmi2Discard, not terminated).
    pub discard_at: Option<f64>,
    /// From this time on, do_step returns Terminated (fmi2Discard and fmi2Terminated).
    pub terminate_at: Option<f64>,
    log: Log,
    /// Every (t, h) passed to do_step.
    pub steps: Arc<Mutex<Vec<(f64, f64)>>>,
}

impl Mock {
    pub fn new(
        name: &str,
        variables: Vec<VariableInfo>,
        outputs: Outputs,
        step: Step,
        log: &Log,
    ) -> Self {
        let n = variables
            .iter()
            .map(|v| v.value_reference as usize + 1)
            .max()
            .unwrap_or(0);
        Mock {
            name: name.into(),
            variables,
            reals: vec![0.0; n],
            outputs,
            step,
            fail_at: None,
            discard_at: None,
            terminate_at: None,
            log: Arc::clone(log),
            steps: Arc::default(),
        }
    }

    fn note(&self, what: &str, vrs: &[u32]) {
        let names: Vec<&str> = vrs
            .iter()
            .filter_map(|vr| self.variables.iter().find(|v| v.value_reference == *vr))
            .map(|v| v.name.as_str())
            .collect();
        self.log
            .lock()
            .unwrap()
            .push(format!("{what} {}.{}", self.name, names.join(",")));
    }

    fn unsupported(&self, function: &str) -> Error {
        InstanceError::Fmi {
            instance: self.name.clone(),
            function: function.into(),
            status: Status::Error,
            log: FmuLog::default(),
        }
        .into()
    }
}

/// Source: output y (vr 0) = state; the state is the time, so y(t_n) = t_n.
pub fn source(name: &str, log: &Log) -> Mock {
    Mock::new(
        name,
        vec![VariableInfo::new(
            "y",
            0,
            ValueType::Real,
            Causality::Output,
        )],
        |_| {},
        |r, t, h| r[0] = t + h,
        log,
    )
}

/// Gain: input u (vr 0), output z = 2*u (vr 1) with direct feedthrough.
pub fn gain(name: &str, log: &Log) -> Mock {
    Mock::new(
        name,
        vec![
            VariableInfo::new("u", 0, ValueType::Real, Causality::Input),
            VariableInfo::new("z", 1, ValueType::Real, Causality::Output).with_feedthrough(&["u"]),
        ],
        |r| r[1] = 2.0 * r[0],
        |_, _, _| {},
        log,
    )
}

/// Delay: input u (vr 0), output y (vr 1) = u of the previous step, no feedthrough.
pub fn delay(name: &str, log: &Log) -> Mock {
    Mock::new(
        name,
        vec![
            VariableInfo::new("u", 0, ValueType::Real, Causality::Input),
            VariableInfo::new("y", 1, ValueType::Real, Causality::Output),
        ],
        |_| {},
        |r, _, _| r[1] = r[0],
        log,
    )
}

/// Sink: input u (vr 0), parameter p (vr 1).
pub fn sink(name: &str, log: &Log) -> Mock {
    Mock::new(
        name,
        vec![
            VariableInfo::new("u", 0, ValueType::Real, Causality::Input),
            VariableInfo::new("p", 1, ValueType::Real, Causality::Parameter),
        ],
        |_| {},
        |_, _, _| {},
        log,
    )
}

impl Slave for Mock {
    fn name(&self) -> &str {
        &self.name
    }
    fn variables(&self) -> &[VariableInfo] {
        &self.variables
    }
    fn setup_experiment(&mut self, _start: f64, _stop: Option<f64>) -> Result<()> {
        Ok(())
    }
    fn enter_initialization_mode(&mut self) -> Result<()> {
        Ok(())
    }
    fn exit_initialization_mode(&mut self) -> Result<()> {
        Ok(())
    }
    fn do_step(&mut self, t: f64, h: f64) -> Result<StepOutcome> {
        self.log.lock().unwrap().push(format!("step {}", self.name));
        if self.fail_at.is_some_and(|f| t >= f) {
            return Err(Error::Instance(InstanceError::Fmi {
                instance: self.name.clone(),
                function: format!("fmi2DoStep(t={t}, h={h})"),
                status: Status::Error,
                log: FmuLog::default(),
            }));
        }
        if self.discard_at.is_some_and(|f| t >= f) {
            let reason = format!("mock discards at t = {t}");
            return Ok(StepOutcome::Discarded { reason });
        }
        if self.terminate_at.is_some_and(|f| t >= f) {
            let reason = format!("mock ends at t = {t}");
            return Ok(StepOutcome::Terminated { reason });
        }
        self.steps.lock().unwrap().push((t, h));
        (self.step)(&mut self.reals, t, h);
        Ok(StepOutcome::Completed)
    }
    fn terminate(&mut self) -> Result<()> {
        self.log
            .lock()
            .unwrap()
            .push(format!("terminate {}", self.name));
        Ok(())
    }
    fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<()> {
        self.note("get", vrs);
        (self.outputs)(&mut self.reals);
        for (o, vr) in out.iter_mut().zip(vrs) {
            *o = self.reals[*vr as usize];
        }
        Ok(())
    }
    fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<()> {
        self.note("set", vrs);
        for (v, vr) in values.iter().zip(vrs) {
            self.reals[*vr as usize] = *v;
        }
        Ok(())
    }
    fn get_integer(&mut self, _: &[u32], _: &mut [i32]) -> Result<()> {
        Err(self.unsupported("fmi2GetInteger"))
    }
    fn set_integer(&mut self, _: &[u32], _: &[i32]) -> Result<()> {
        Err(self.unsupported("fmi2SetInteger"))
    }
    fn get_boolean(&mut self, _: &[u32], _: &mut [bool]) -> Result<()> {
        Err(self.unsupported("fmi2GetBoolean"))
    }
    fn set_boolean(&mut self, _: &[u32], _: &[bool]) -> Result<()> {
        Err(self.unsupported("fmi2SetBoolean"))
    }
    fn get_string(&mut self, _: &[u32]) -> Result<Vec<String>> {
        Err(self.unsupported("fmi2GetString"))
    }
    fn set_string(&mut self, _: &[u32], _: &[&str]) -> Result<()> {
        Err(self.unsupported("fmi2SetString"))
    }
}
