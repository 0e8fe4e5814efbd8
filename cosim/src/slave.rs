//! The [`Slave`] trait: what the algorithms and the execution need from a simulation unit.
//! FMU instances implement it ([`crate::import::Fmu2Instance`]); so do the tests' mocks.

use model_description::{Causality, Variability};

use crate::error::Result;
use crate::value::{Value, ValueType};

/// One variable a slave exposes.
#[derive(Debug, Clone, PartialEq)]
pub struct VariableInfo {
    pub name: String,
    pub value_reference: u32,
    pub value_type: ValueType,
    pub causality: Causality,
    pub variability: Variability,
    /// For an output: the inputs (by name) it depends on directly, at the same
    /// communication point (direct feedthrough), from the ModelStructure `<Outputs>`.
    /// Empty for other causalities.
    pub feedthrough: Vec<String>,
}

impl VariableInfo {
    /// A variable without feedthrough (tests and simple slaves).
    pub fn new(
        name: &str,
        value_reference: u32,
        value_type: ValueType,
        causality: Causality,
    ) -> Self {
        VariableInfo {
            name: name.to_owned(),
            value_reference,
            value_type,
            causality,
            variability: match causality {
                Causality::Parameter => Variability::Fixed,
                _ => Variability::Continuous,
            },
            feedthrough: Vec::new(),
        }
    }

    /// The same, with the inputs this output feeds through directly.
    pub fn with_feedthrough(mut self, inputs: &[&str]) -> Self {
        self.feedthrough = inputs.iter().map(|s| (*s).to_owned()).collect();
        self
    }
}

/// What a slave's `do_step` from t did. fmi2OK and fmi2Warning complete the step; an
/// fmi2Discard does not, and then the slave either can still be driven (from a restored
/// state or with another step: [`StepOutcome::Discarded`]) or says it cannot go further
/// (`fmi2GetBooleanStatus(fmi2Terminated)`: [`StepOutcome::Terminated`]). fmi2Error and
/// fmi2Fatal are errors, not outcomes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum StepOutcome {
    /// The slave is at t + h.
    Completed,
    /// fmi2Discard: the slave did not complete the step; `reason` is what it logged.
    Discarded { reason: String },
    /// fmi2Discard and fmi2Terminated: the slave ends at t, the last communication point it
    /// completed (the FMI 2.0 way for an FMU to stop a simulation); `reason` is what it
    /// logged.
    Terminated { reason: String },
}

/// A co-simulation unit driven by the master. The calling sequence is that of FMI 2.0:
/// `setup_experiment`, sets of start values, `enter_initialization_mode`,
/// `exit_initialization_mode`, then gets, sets and `do_step`s, and `terminate`.
///
/// `Send` so that Jacobi can step slaves on several threads (each from one thread at a
/// time).
pub trait Slave: Send {
    /// The instance name (the SSP component name).
    fn name(&self) -> &str;
    fn variables(&self) -> &[VariableInfo];

    fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> Result<()>;
    fn enter_initialization_mode(&mut self) -> Result<()>;
    fn exit_initialization_mode(&mut self) -> Result<()>;
    /// Steps from `t` by `h`; an `Err` is a failure of the slave (fmi2Error, fmi2Fatal).
    fn do_step(&mut self, t: f64, h: f64) -> Result<StepOutcome>;
    fn terminate(&mut self) -> Result<()>;

    fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<()>;
    fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<()>;
    fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> Result<()>;
    fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<()>;
    fn get_boolean(&mut self, vrs: &[u32], out: &mut [bool]) -> Result<()>;
    fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Result<()>;
    fn get_string(&mut self, vrs: &[u32]) -> Result<Vec<String>>;
    fn set_string(&mut self, vrs: &[u32], values: &[&str]) -> Result<()>;

    /// The variable named `name`.
    fn variable(&self, name: &str) -> Option<&VariableInfo> {
        self.variables().iter().find(|v| v.name == name)
    }

    /// Gets one value of type `ty`.
    fn get_value(&mut self, vr: u32, ty: ValueType) -> Result<Value> {
        Ok(match ty {
            ValueType::Real => {
                let mut x = [0.0];
                self.get_real(&[vr], &mut x)?;
                Value::Real(x[0])
            }
            ValueType::Integer => {
                let mut x = [0];
                self.get_integer(&[vr], &mut x)?;
                Value::Integer(x[0])
            }
            ValueType::Boolean => {
                let mut x = [false];
                self.get_boolean(&[vr], &mut x)?;
                Value::Boolean(x[0])
            }
            ValueType::String => Value::String(
                self.get_string(&[vr])?
                    .into_iter()
                    .next()
                    .unwrap_or_default(),
            ),
        })
    }

    /// Sets one value, by its own type.
    fn set_value(&mut self, vr: u32, value: &Value) -> Result<()> {
        match value {
            Value::Real(x) => self.set_real(&[vr], &[*x]),
            Value::Integer(x) => self.set_integer(&[vr], &[*x]),
            Value::Boolean(x) => self.set_boolean(&[vr], &[*x]),
            Value::String(x) => self.set_string(&[vr], &[x.as_str()]),
        }
    }
}
