//! A system: named slaves and checked connections between their variables.
//!
//! Connections are checked against what the slaves declare (causality and type), whatever
//! described them (an SSP file, code, a test), so the algorithms can rely on every
//! connection going from an output to an input of the same type, and on every input being
//! driven at most once.

use std::fmt;

use model_description::Causality;

use crate::error::{Error, Result};
use crate::slave::{Slave, ValueRef, VariableInfo};
use crate::value::{Value, ValueType};

/// A resolved variable: which slave, which value reference, and its `component.variable`
/// name for headers and messages.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct VarRef {
    pub slave: usize,
    pub value_reference: u32,
    pub value_type: ValueType,
    pub name: String,
}

impl VarRef {
    /// The slave index and the variable as the get functions name it.
    pub fn value_ref(&self) -> (usize, ValueRef) {
        (self.slave, (self.value_type, self.value_reference))
    }
}

impl fmt::Display for VarRef {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.name)
    }
}

/// An output driving an input.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Connection {
    pub source: VarRef,
    pub target: VarRef,
}

impl fmt::Display for Connection {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} -> {}", self.source, self.target)
    }
}

/// The slaves of a co-simulation and their connections.
#[derive(Default)]
pub struct System {
    slaves: Vec<Box<dyn Slave>>,
    connections: Vec<Connection>,
}

impl fmt::Debug for System {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let names: Vec<&str> = self.slaves.iter().map(|s| s.name()).collect();
        f.debug_struct("System")
            .field("slaves", &names)
            .field("connections", &self.connections)
            .finish()
    }
}

/// Splits `component.variable` at the first dot (variable names may hold dots).
pub fn split_name(name: &str) -> Result<(&str, &str)> {
    match name.split_once('.') {
        Some((c, v)) if !c.is_empty() && !v.is_empty() => Ok((c, v)),
        _ => Err(Error::BadVariableName(name.to_owned())),
    }
}

impl System {
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds a slave; its name must be unique. Returns its index.
    pub fn add_slave(&mut self, slave: Box<dyn Slave>) -> Result<usize> {
        if self.slave_index(slave.name()).is_some() {
            return Err(Error::Usage {
                instance: slave.name().to_owned(),
                why: "a component of that name is already in the system".into(),
            });
        }
        self.slaves.push(slave);
        Ok(self.slaves.len() - 1)
    }

    pub fn slave_index(&self, name: &str) -> Option<usize> {
        self.slaves.iter().position(|s| s.name() == name)
    }

    pub fn slaves(&self) -> &[Box<dyn Slave>] {
        &self.slaves
    }

    pub fn slaves_mut(&mut self) -> &mut [Box<dyn Slave>] {
        &mut self.slaves
    }

    pub fn connections(&self) -> &[Connection] {
        &self.connections
    }

    /// Tells each slave which of its variables `reads` (slave index and variable) holds,
    /// each once ([`Slave::expose_for_getting`]).
    pub fn expose_for_getting(&mut self, reads: &[(usize, ValueRef)]) -> Result<()> {
        for (i, slave) in self.slaves.iter_mut().enumerate() {
            let mut refs: Vec<ValueRef> = Vec::new();
            for (_, r) in reads.iter().filter(|(s, _)| *s == i) {
                if !refs.contains(r) {
                    refs.push(*r);
                }
            }
            slave.expose_for_getting(&refs)?;
        }
        Ok(())
    }

    /// Resolves `component.variable`.
    pub fn resolve(&self, name: &str) -> Result<VarRef> {
        let (component, variable) = split_name(name)?;
        let slave = self
            .slave_index(component)
            .ok_or_else(|| Error::UnknownComponent(component.to_owned()))?;
        let info = self.slaves[slave]
            .variable(variable)
            .ok_or_else(|| Error::UnknownVariable {
                component: component.to_owned(),
                variable: variable.to_owned(),
            })?;
        Ok(VarRef {
            slave,
            value_reference: info.value_reference,
            value_type: info.value_type,
            name: name.to_owned(),
        })
    }

    /// What the slave says about a resolved variable.
    pub fn info(&self, var: &VarRef) -> Option<&VariableInfo> {
        self.slaves
            .get(var.slave)?
            .variables()
            .iter()
            .find(|v| v.value_reference == var.value_reference && v.value_type == var.value_type)
    }

    /// `value` as `var`'s type; for an Enumeration a String names an item
    /// ([`VariableInfo::coerce`]).
    pub fn coerce(&self, var: &VarRef, value: &Value) -> Result<Value> {
        match self.info(var) {
            Some(info) => info.coerce(value, &var.name),
            None => value.convert_to(var.value_type, &var.name),
        }
    }

    /// Parses `text` as a value of `var` (an Enumeration's item names included).
    pub fn parse_value(&self, var: &VarRef, text: &str, label: &str) -> Result<Value> {
        match self.info(var) {
            Some(info) => info.parse(text, label),
            None => Value::parse(var.value_type, text, label),
        }
    }

    fn causality(&self, var: &VarRef) -> Causality {
        let (_, variable) = split_name(&var.name).unwrap_or(("", ""));
        self.slaves[var.slave]
            .variable(variable)
            .map_or(Causality::Local, |v| v.causality)
    }

    /// Connects output `from` to input `to` (both `component.variable`), checking that
    /// both exist, that `from` is an output and `to` an input of the same type, and that
    /// nothing drives `to` yet.
    pub fn connect(&mut self, from: &str, to: &str) -> Result<()> {
        let connection = format!("{from} -> {to}");
        let problem = |problem: String| Error::Connection {
            connection: connection.clone(),
            problem,
        };
        let source = self.resolve(from).map_err(|e| problem(e.to_string()))?;
        let target = self.resolve(to).map_err(|e| problem(e.to_string()))?;
        let (sc, tc) = (self.causality(&source), self.causality(&target));
        if sc != Causality::Output {
            return Err(problem(match (sc, tc) {
                (Causality::Input, Causality::Input) => {
                    format!("connects two inputs ({from} and {to} are both inputs)")
                }
                _ => format!("the source {from} is {sc}, not an output"),
            }));
        }
        if tc != Causality::Input {
            return Err(problem(match tc {
                Causality::Output => {
                    format!("connects two outputs ({from} and {to} are both outputs)")
                }
                _ => format!("the target {to} is {tc}, not an input"),
            }));
        }
        if source.value_type != target.value_type {
            return Err(problem(format!(
                "{from} is {} but {to} is {}",
                source.value_type, target.value_type
            )));
        }
        if let Some(other) = self.connections.iter().find(|c| c.target == target) {
            return Err(problem(format!(
                "{to} is already driven by {}; an input takes one source",
                other.source
            )));
        }
        self.connections.push(Connection { source, target });
        Ok(())
    }
}
