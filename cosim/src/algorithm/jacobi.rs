//! Jacobi at a communication point: all connected outputs read, then all inputs set, then
//! every slave steps, optionally in parallel.

use rayon::prelude::*;

use super::{Algorithm, SystemStep, read, step_all, write};
use crate::error::Result;
use crate::system::{Connection, System};
use crate::value::Value;

/// See the [module documentation](super).
#[derive(Debug, Default)]
pub struct Jacobi {
    parallel: bool,
    connections: Vec<Connection>,
    values: Vec<Value>,
}

impl Jacobi {
    pub fn new() -> Self {
        Self::default()
    }

    /// Steps the slaves on rayon's pool. Worth it only when steps are expensive: for cheap
    /// FMUs the hand-off costs more than the step.
    pub fn parallel() -> Self {
        Jacobi {
            parallel: true,
            ..Self::default()
        }
    }
}

impl Algorithm for Jacobi {
    fn name(&self) -> &'static str {
        "jacobi"
    }

    fn prepare(&mut self, system: &System) -> Result<()> {
        self.connections = system.connections().to_vec();
        self.values = vec![Value::Real(0.0); self.connections.len()];
        Ok(())
    }

    fn exchange(&mut self, system: &mut System) -> Result<()> {
        for (c, v) in self.connections.iter().zip(self.values.iter_mut()) {
            *v = read(system, c)?;
        }
        for (c, v) in self.connections.iter().zip(&self.values) {
            write(system, c, v)?;
        }
        Ok(())
    }

    /// In parallel every slave steps; the first error, else the first incomplete step, in
    /// system order, is the outcome.
    fn step(&mut self, system: &mut System, t: f64, h: f64) -> Result<SystemStep> {
        if self.parallel {
            let outcomes: Vec<_> = system
                .slaves_mut()
                .par_iter_mut()
                .map(|s| s.do_step(t, h))
                .collect();
            SystemStep::first_of(outcomes)
        } else {
            step_all(system, t, h)
        }
    }
}
