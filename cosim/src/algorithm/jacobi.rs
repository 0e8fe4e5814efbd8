//! Jacobi at a communication point: all connected outputs read, then all inputs set, then
//! every slave steps, optionally in parallel.

use rayon::prelude::*;

use super::plan::{Stage, jacobi_stages};
use super::{Algorithm, SystemStep, step_all};
use crate::error::Result;
use crate::system::System;

/// See the [module documentation](super).
#[derive(Debug, Default)]
pub struct Jacobi {
    parallel: bool,
    /// The connections grouped by source slave and type.
    plan: Vec<Stage>,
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
        self.plan = jacobi_stages(system);
        Ok(())
    }

    fn exchange(&mut self, system: &mut System) -> Result<()> {
        for stage in &mut self.plan {
            stage.read(system)?;
        }
        for stage in &self.plan {
            stage.write(system)?;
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
