//! Stopping a closed loop that diverges: an observer that checks the controller's
//! tracking error at every communication point and ends the run, with the time and the
//! value, when `|e|` leaves a bound. Without it an unstable loop runs to the stop time
//! with growing numbers (or until the plant gives up), and the user learns nothing.

use pgnn_cosim::Value;
use pgnn_cosim::observer::{Observer, SystemView};
use pgnn_cosim::system::VarRef;

/// Where the error first left the bound.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Crossing {
    /// Communication point time \[s\].
    pub time: f64,
    /// `|e|` there \[m\] (NaN if it was not a number).
    pub error: f64,
}

/// Ends the run when `|e|` of `error` exceeds `bound` (or is not a number).
#[derive(Debug, Clone)]
pub struct DivergenceGuard {
    error: VarRef,
    bound: f64,
    crossing: Option<Crossing>,
}

impl DivergenceGuard {
    /// Watches the variable `error` (the controller's `e`) against `bound` \[m\].
    pub fn new(error: VarRef, bound: f64) -> Self {
        Self {
            error,
            bound,
            crossing: None,
        }
    }

    /// Where the run was stopped, if it was.
    pub fn crossing(&self) -> Option<Crossing> {
        self.crossing
    }
}

impl Observer for DivergenceGuard {
    fn observe(&mut self, system: &mut SystemView<'_>) -> pgnn_cosim::Result<()> {
        let e = match system.get(&self.error)? {
            Value::Real(x) => x.abs(),
            _ => f64::NAN,
        };
        if e <= self.bound {
            return Ok(());
        }
        self.crossing = Some(Crossing {
            time: system.time(),
            error: e,
        });
        Err(pgnn_cosim::Error::Usage {
            instance: system.slave_names()[self.error.slave].to_owned(),
            why: format!(
                "the tracking error |{}| = {e:e} m exceeds the divergence bound {} m",
                self.error.name, self.bound
            ),
        })
    }

    fn flush(&mut self) -> pgnn_cosim::Result<()> {
        Ok(())
    }
}
