//! Inversion-based feedforward in the paper's recursive form (docs/paper.md §4).
//!
//! Every feedforward of the paper is an inverse model
//! `u(t) = f(r(t+1), r(t), r(t-1), r(t-2), u(t-1))` (eq. (5)). The same
//! function is used two ways:
//! - in identification and training, series-parallel, on measured `y` and the measured
//!   previous input (eq. (4));
//! - as feedforward, recursively, on the reference and its own previous output
//!   ([`RecursiveFeedforward`]).
//!
//! The physics-based forms come from eq. (7):
//! `u(t) = -u(t-1) + m ddr(t) + F(t) + F(t-1)` with `ddr(t) = 2/Ts^2 (r(t+1) - 2 r(t) + r(t-1))`
//! and `dr(t) = (r(t+1) - r(t-1))/(2 Ts)`. The `-u(t-1)` makes the recursion's pole sit at
//! `z = -1` (it inverts the ZOH zero): its output stays bounded only because the
//! forcing telescopes, which is why learned models must be checked before use.

use serde::{Deserialize, Serialize};

use crate::params::{PlantParams, sign};

/// The signal values an inverse model sees at time `t`: `x(t+1), x(t), x(t-1), x(t-2)`
/// of the position (`r` in use, measured `y` in identification).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Window {
    /// `x(t+1)`.
    pub next: f64,
    /// `x(t)`.
    pub now: f64,
    /// `x(t-1)`.
    pub prev: f64,
    /// `x(t-2)`.
    pub prev2: f64,
}

impl Window {
    /// The window of `x` around index `t` (needs `2 <= t < x.len() - 1`).
    pub fn of(x: &[f64], t: usize) -> Self {
        Self {
            next: x[t + 1],
            now: x[t],
            prev: x[t - 1],
            prev2: x[t - 2],
        }
    }

    /// Shifts in a new `x(t+1)`.
    #[inline]
    pub fn shifted(self, next: f64) -> Self {
        Self {
            next,
            now: self.next,
            prev: self.now,
            prev2: self.prev,
        }
    }

    /// ZOH acceleration operator `ddr(t) = 2/Ts^2 (x(t+1) - 2 x(t) + x(t-1))`.
    #[inline]
    pub fn ddx(&self, ts: f64) -> f64 {
        2.0 / (ts * ts) * (self.next - 2.0 * self.now + self.prev)
    }

    /// Central velocity `dx(t) = (x(t+1) - x(t-1)) / (2 Ts)`.
    #[inline]
    pub fn dx(&self, ts: f64) -> f64 {
        (self.next - self.prev) / (2.0 * ts)
    }

    /// Central velocity one sample earlier, `dx(t-1) = (x(t) - x(t-2)) / (2 Ts)`.
    #[inline]
    pub fn dx_prev(&self, ts: f64) -> f64 {
        (self.now - self.prev2) / (2.0 * ts)
    }
}

/// An inverse model `u(t) = f(window(t), u(t-1))` (eq. (5)).
pub trait InverseModel: Send + Sync {
    /// The force at time `t` \[N\].
    fn force(&self, w: &Window, u_prev: f64) -> f64;
}

/// No feedforward.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct NoFeedforward;

impl InverseModel for NoFeedforward {
    fn force(&self, _: &Window, _: f64) -> f64 {
        0.0
    }
}

/// Mass-acceleration feedforward, eq. (8): `u(t) = -u(t-1) + m ddr(t)`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MassFeedforward {
    /// Estimated mass \[kg\].
    pub m: f64,
    /// Sample time \[s\].
    pub ts: f64,
}

impl InverseModel for MassFeedforward {
    #[inline]
    fn force(&self, w: &Window, u_prev: f64) -> f64 {
        -u_prev + self.m * w.ddx(self.ts)
    }
}

/// Friction compensator, eq. (9) (Yuen 2019b):
/// `u(t) = -u(t-1) + m ddr(t) + fv (dr(t) + dr(t-1)) + fc (sign dr(t) + sign dr(t-1))`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FrictionCompensator {
    /// Estimated mass \[kg\].
    pub m: f64,
    /// Estimated viscous friction [N/(m/s)].
    pub fv: f64,
    /// Estimated Coulomb friction \[N\].
    pub fc: f64,
    /// Sample time \[s\].
    pub ts: f64,
}

impl InverseModel for FrictionCompensator {
    #[inline]
    fn force(&self, w: &Window, u_prev: f64) -> f64 {
        let (dr, dr1) = (w.dx(self.ts), w.dx_prev(self.ts));
        -u_prev + self.m * w.ddx(self.ts) + self.fv * (dr + dr1) + self.fc * (sign(dr) + sign(dr1))
    }
}

/// eq. (7) with the true plant's mass and full friction model (Stribeck and
/// the position sinusoid), ripple excluded: the best a friction model can do.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct IdealFeedforward {
    /// The plant whose friction and mass are inverted (its ripple is ignored).
    pub plant: PlantParams,
    /// Sample time \[s\].
    pub ts: f64,
}

impl InverseModel for IdealFeedforward {
    fn force(&self, w: &Window, u_prev: f64) -> f64 {
        let ts = self.ts;
        -u_prev
            + self.plant.mass * w.ddx(ts)
            + self.plant.friction_force(w.dx(ts), w.now)
            + self.plant.friction_force(w.dx_prev(ts), w.prev)
    }
}

impl<M: InverseModel + ?Sized> InverseModel for Box<M> {
    fn force(&self, w: &Window, u_prev: f64) -> f64 {
        (**self).force(w, u_prev)
    }
}

impl<M: InverseModel + ?Sized> InverseModel for &M {
    fn force(&self, w: &Window, u_prev: f64) -> f64 {
        (**self).force(w, u_prev)
    }
}

/// An inverse model run as feedforward: fed the reference and its own previous output.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct RecursiveFeedforward<M> {
    model: M,
    u_prev: f64,
}

impl<M: InverseModel> RecursiveFeedforward<M> {
    /// Starts at rest (`u(t-1) = 0`).
    pub fn new(model: M) -> Self {
        Self { model, u_prev: 0.0 }
    }

    /// The inverse model.
    pub fn model(&self) -> &M {
        &self.model
    }

    /// `u_ff(t)` for the reference window at `t`, without advancing.
    #[inline]
    pub fn output(&self, w: &Window) -> f64 {
        self.model.force(w, self.u_prev)
    }

    /// `u_ff(t)` for the reference window at `t`; remembers it as `u(t-1)` for next time.
    #[inline]
    pub fn step(&mut self, w: &Window) -> f64 {
        let u = self.output(w);
        self.u_prev = u;
        u
    }

    /// The previous output `u(t-1)`.
    pub fn previous(&self) -> f64 {
        self.u_prev
    }

    /// Sets the previous output (restoring a saved state).
    pub fn set_previous(&mut self, u_prev: f64) {
        self.u_prev = u_prev;
    }
}
