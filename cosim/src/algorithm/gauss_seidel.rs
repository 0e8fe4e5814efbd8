//! Gauss-Seidel at a communication point: connections resolved in feedthrough order, then
//! every slave steps.

use super::plan::{Stage, gauss_seidel_stages};
use super::{Algorithm, SystemStep, exchange_order, step_all};
use crate::error::Result;
use crate::system::System;

/// See the [module documentation](super).
#[derive(Debug, Default)]
pub struct GaussSeidel {
    /// The connections in feedthrough order, in stages that read one slave's outputs at
    /// once.
    plan: Vec<Stage>,
}

impl GaussSeidel {
    pub fn new() -> Self {
        Self::default()
    }
}

impl Algorithm for GaussSeidel {
    fn name(&self) -> &'static str {
        "gauss-seidel"
    }

    fn prepare(&mut self, system: &System) -> Result<()> {
        let order = exchange_order(system)?;
        self.plan = gauss_seidel_stages(system, &order);
        Ok(())
    }

    fn exchange(&mut self, system: &mut System) -> Result<()> {
        for stage in &mut self.plan {
            stage.read(system)?;
            stage.write(system)?;
        }
        Ok(())
    }

    fn step(&mut self, system: &mut System, t: f64, h: f64) -> Result<SystemStep> {
        step_all(system, t, h)
    }
}
