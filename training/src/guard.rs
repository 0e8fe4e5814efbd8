//! The selection guard. Validation MSE is measured one step ahead on dithered data, which
//! almost never contain standstill, while every reference dwells at rest and the
//! feedforward runs recursively on its own output. A candidate is accepted only if, run
//! as feedforward on the nominal reference (the identification reference, no plant
//! needed):
//! 1. the recursion stays bounded: `|u_ff|` never exceeds `RECURSION_BOUND_FACTOR` times
//!    the largest force in the training data (the pole at z = -1 makes a gain through
//!    `u(t-1)` slightly above one in magnitude grow without bound);
//! 2. at standstill (`r` constant over the window) the net force, the two-sample mean
//!    `|u(t) + u(t-1)|/2` (the alternating part at the Nyquist frequency, the recursion's
//!    pole at z = -1, moves a ZOH-driven mass by nanometres), stays below the largest
//!    force the identification data show holding the mover stuck: a larger force at rest
//!    would break the motor away from a reference that asks it to stand still.

use pgnn_network::Network;
use pgnn_physics::closed_loop::Reference;
use pgnn_physics::feedforward::RecursiveFeedforward;
use pgnn_physics::trajectory::{BackAndForth, Preset};
use serde::{Deserialize, Serialize};

/// A recursion whose output exceeds this many times the largest training force is unbounded.
pub const RECURSION_BOUND_FACTOR: f64 = 3.0;

/// What the guard found for one candidate.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct GuardResult {
    /// Largest `|u_ff|` over the nominal cycle \[N\].
    pub max_force: f64,
    /// Largest net force `|u(t) + u(t-1)|/2` at standstill \[N\].
    pub max_rest_force: f64,
    /// Bounded recursion.
    pub bounded: bool,
    /// Standstill force below the friction bound.
    pub quiet_at_rest: bool,
}

impl GuardResult {
    /// Both checks passed.
    pub fn passed(&self) -> bool {
        self.bounded && self.quiet_at_rest
    }
}

/// Checks `net` on two nominal cycles. `max_training_force` is the largest `|u|` of the
/// training data, `rest_bound` the standstill bound
/// ([`IoData::holding_force_bound`](pgnn_physics::identification::IoData::holding_force_bound)).
pub fn check(net: &Network, ts: f64, max_training_force: f64, rest_bound: f64) -> GuardResult {
    let reference = Reference::new(BackAndForth::preset(Preset::Nominal, ts).positions(2));
    let mut ff = RecursiveFeedforward::new(net);
    let limit = RECURSION_BOUND_FACTOR * max_training_force;
    let (mut max_force, mut max_rest_force) = (0.0_f64, 0.0_f64);
    for k in 0..reference.len() as i64 {
        let w = reference.window(k);
        let u_prev = ff.previous();
        let u = ff.step(&w);
        if !u.is_finite() {
            max_force = f64::INFINITY;
            break;
        }
        max_force = max_force.max(u.abs());
        if w.next == w.now && w.now == w.prev && w.prev == w.prev2 {
            max_rest_force = max_rest_force.max((u + u_prev).abs() / 2.0);
        }
        if max_force > limit {
            break;
        }
    }
    GuardResult {
        max_force,
        max_rest_force,
        bounded: max_force <= limit,
        quiet_at_rest: max_rest_force <= rest_bound,
    }
}
