//! Gauss-Seidel at a communication point: connections resolved in feedthrough order, then
//! every slave steps.

use super::{Algorithm, SystemStep, exchange_order, read, step_all, write};
use crate::error::Result;
use crate::system::{Connection, System};

/// See the [module documentation](super).
#[derive(Debug, Default)]
pub struct GaussSeidel {
    order: Vec<usize>,
    /// The connections in that order, copied once so a step allocates nothing.
    plan: Vec<Connection>,
}

impl GaussSeidel {
    pub fn new() -> Self {
        Self::default()
    }

    /// The planned connection order (after `prepare`).
    pub fn order(&self) -> &[usize] {
        &self.order
    }
}

impl Algorithm for GaussSeidel {
    fn name(&self) -> &'static str {
        "gauss-seidel"
    }

    fn prepare(&mut self, system: &System) -> Result<()> {
        self.order = exchange_order(system)?;
        self.plan = self
            .order
            .iter()
            .map(|&i| system.connections()[i].clone())
            .collect();
        Ok(())
    }

    fn exchange(&mut self, system: &mut System) -> Result<()> {
        for c in &self.plan {
            let value = read(system, c)?;
            write(system, c, &value)?;
        }
        Ok(())
    }

    fn step(&mut self, system: &mut System, t: f64, h: f64) -> Result<SystemStep> {
        step_all(system, t, h)
    }
}
