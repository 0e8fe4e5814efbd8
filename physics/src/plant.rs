//! The coreless linear motor: `m*ddy = u - F_fric(dy, y) - F_rip(y)` (eq. (1) with
//! eq. (2) and the ripple), input force held over each sample (ZOH),
//! position sampled at the sample instants.
//!
//! # Integration
//! `sign(dy)` makes the dynamics discontinuous at rest, and an integrator that
//! steps across `dy = 0` chatters and produces friction forces that do not exist.
//! The integrator here treats rest exactly:
//! - **stick**: at `dy = 0` the mover stays put while the net applied force
//!   `u - c1*sin(omega*y) - F_rip(y)` is within the static friction `fs`. Because `u`
//!   is held over the sample and `y` does not change while stuck, that force is
//!   constant, so the decision holds for the rest of the sample (no approximation).
//! - **slip**: otherwise the mover slides with a fixed direction `s`; the dynamics
//!   are then smooth and are integrated by classical RK4.
//! - **reversal**: when a sub-step ends with the velocity of opposite sign, the
//!   instant where `dy = 0` is located inside the sub-step by a bracketed secant
//!   (Illinois) on the RK4 solution, the state is put there with `dy = 0` exactly, and
//!   the stick/slip rule decides how the sample continues.
//!
//! Step size: in [`IntegrationMode::Adaptive`] (the default) a sample is one RK4 step
//! when the speed stays above `6.5*vs` over the whole sample: there the Stribeck term
//! is below `exp(-42)` of its peak and the remaining dynamics vary on time scales of
//! 0.1 s and longer (viscous `m/fv`, ripple period over speed), so one step over
//! `Ts = 1e-4 s` has a local error below 1e-20 m. Near rest (Stribeck zone,
//! break-away, reversals) every sample is split into `substeps` RK4 steps.
//! [`IntegrationMode::Uniform`] uses `substeps` everywhere and evaluates every
//! function directly: the naive reference against which tests and benchmarks hold
//! the adaptive path.

use serde::{Deserialize, Serialize};

use crate::error::ParameterError;
use crate::params::{PlantParams, TS, sign};
use crate::position_force::PositionForce;

/// Speeds above this many Stribeck velocities make the Stribeck term negligible.
const SMOOTH_SPEED_IN_VS: f64 = 6.5;

/// How the plant integrates inside a sample.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum IntegrationMode {
    /// One RK4 step per sample away from rest, `substeps` near rest.
    #[default]
    Adaptive,
    /// `substeps` RK4 steps in every sample, direct function evaluation.
    Uniform,
}

/// Integrator settings.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct IntegratorConfig {
    /// RK4 sub-steps per sample near rest (every sample in `Uniform` mode).
    pub substeps: u32,
    /// Step-size policy.
    pub mode: IntegrationMode,
}

impl IntegratorConfig {
    /// Default sub-steps per sample near rest.
    pub const DEFAULT_SUBSTEPS: u32 = 10;

    /// Checks that there is at least one sub-step.
    pub fn validate(&self) -> Result<(), ParameterError> {
        if self.substeps == 0 {
            return Err(ParameterError::new("substeps", 0.0, "must be >= 1"));
        }
        Ok(())
    }
}

impl Default for IntegratorConfig {
    fn default() -> Self {
        Self {
            substeps: Self::DEFAULT_SUBSTEPS,
            mode: IntegrationMode::Adaptive,
        }
    }
}

/// Position and velocity of the mover.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PlantState {
    /// Position `y` \[m\].
    pub y: f64,
    /// Velocity `dy` [m/s]; exactly 0.0 means at rest (sticking is decided there).
    pub v: f64,
}

/// The simulated motor. Owns its state; `step` advances one sample.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Plant {
    params: PlantParams,
    config: IntegratorConfig,
    ts: f64,
    state: PlantState,
    /// Direction of sliding, valid while `state.v != 0`.
    dir: f64,
    pos: PositionForce,
    /// Bound on |F| that does not depend on `u` or `v` [N].
    force_bound: f64,
}

impl Plant {
    /// A plant at `initial` with sample time `ts`.
    pub fn new(
        params: PlantParams,
        config: IntegratorConfig,
        ts: f64,
        initial: PlantState,
    ) -> Result<Self, ParameterError> {
        params.validate()?;
        config.validate()?;
        crate::error::positive("ts", ts)?;
        crate::error::finite("y0", initial.y)?;
        crate::error::finite("v0", initial.v)?;
        let pos = PositionForce::new(&params);
        let force_bound = params.friction.fs.max(params.friction.fc) + pos.bound();
        Ok(Self {
            dir: sign(initial.v),
            params,
            config,
            ts,
            state: initial,
            pos,
            force_bound,
        })
    }

    /// Table I plus default ripple, at rest at 0, `Ts = 1e-4 s`.
    pub fn nominal(params: PlantParams) -> Result<Self, ParameterError> {
        Self::new(
            params,
            IntegratorConfig::default(),
            TS,
            PlantState { y: 0.0, v: 0.0 },
        )
    }

    /// The parameters.
    pub fn params(&self) -> &PlantParams {
        &self.params
    }

    /// The sample time \[s\].
    pub fn ts(&self) -> f64 {
        self.ts
    }

    /// Current position and velocity.
    pub fn state(&self) -> PlantState {
        self.state
    }

    /// Current position \[m\].
    pub fn y(&self) -> f64 {
        self.state.y
    }

    /// Sets position and velocity (e.g. restoring a saved state).
    pub fn set_state(&mut self, state: PlantState) {
        self.state = state;
        self.dir = sign(state.v);
    }

    /// Advances one sample with the force `u` held \[N\].
    #[inline]
    pub fn step(&mut self, u: f64) {
        self.advance_sample(u, self.ts);
    }

    /// Advances `duration` seconds with `u` held, in chunks of at most one sample. A
    /// duration that is a whole number of samples up to rounding (a master's step
    /// `t_{n+1} - t_n` differs from `Ts` in the last bits) is integrated as exactly that
    /// many samples, so co-simulation reproduces the sampled loop bit for bit.
    pub fn advance(&mut self, u: f64, duration: f64) {
        if !(duration > 0.0) {
            return;
        }
        let samples = (duration / self.ts).round();
        if samples >= 1.0 && (duration - samples * self.ts).abs() <= 1e-9 * duration {
            for _ in 0..samples as u64 {
                self.advance_sample(u, self.ts);
            }
            return;
        }
        let chunks = (duration / self.ts - 1e-9).ceil().max(1.0);
        let chunk = duration / chunks;
        for _ in 0..chunks as u64 {
            self.advance_sample(u, chunk);
        }
    }

    /// One chunk of at most one sample: the stick/slip/reversal logic of the module docs.
    fn advance_sample(&mut self, u: f64, dt: f64) {
        let uniform = self.config.mode == IntegrationMode::Uniform;
        if !uniform {
            self.pos.rebase(self.state.y);
        }
        let intervals = if !uniform && self.stays_smooth(u, dt) {
            1
        } else {
            self.config.substeps
        };
        let h = dt / f64::from(intervals);
        for i in 0..intervals {
            // Integrate up to the end of interval i; events may split it.
            let end = if i + 1 == intervals {
                dt
            } else {
                h * f64::from(i + 1)
            };
            let mut t = h * f64::from(i);
            while t < end {
                if self.state.v == 0.0 {
                    let net = u - self.position_force(self.state.y, uniform);
                    if net.abs() <= self.params.friction.fs {
                        // Stuck: `net` is constant for the rest of the sample.
                        return;
                    }
                    self.dir = sign(net);
                }
                let len = end - t;
                let from_rest = self.state.v == 0.0;
                let next = self.rk4(self.state, u, len, uniform);
                if next.v * self.dir > 0.0 {
                    self.state = next;
                    t = end;
                } else if from_rest {
                    // The break-away force was exceeded by a rounding error only.
                    return;
                } else {
                    let tau = self.locate_rest(u, len, uniform);
                    let at_rest = self.rk4(self.state, u, tau, uniform);
                    self.state = PlantState {
                        y: at_rest.y,
                        v: 0.0,
                    };
                    t += tau;
                }
            }
        }
    }

    /// True when the speed provably stays above the Stribeck zone for `dt`.
    #[inline]
    fn stays_smooth(&self, u: f64, dt: f64) -> bool {
        let v = self.state.v.abs();
        let f = &self.params.friction;
        let accel_bound = (u.abs() + f.fv * (2.0 * v + 1.0) + self.force_bound) / self.params.mass;
        v - accel_bound * dt > SMOOTH_SPEED_IN_VS * f.vs
    }

    #[inline]
    fn position_force(&self, y: f64, uniform: bool) -> f64 {
        if uniform {
            self.pos.force_direct(y)
        } else {
            self.pos.force(y)
        }
    }

    /// Acceleration while sliding in direction `self.dir` [m/s^2].
    #[inline]
    fn accel(&self, y: f64, v: f64, u: f64, uniform: bool) -> f64 {
        let f = &self.params.friction;
        let x = v / f.vs;
        let x2 = x * x;
        // exp(-40) * 6 N is 2.5e-17 N, below the rounding of the other terms.
        let stribeck = if uniform || x2 < 40.0 {
            (f.fs - f.fc) * (-x2).exp()
        } else {
            0.0
        };
        let fric = f.fv * v + self.dir * (f.fc + stribeck);
        (u - fric - self.position_force(y, uniform)) / self.params.mass
    }

    /// One classical RK4 step of length `h` with the sliding direction held.
    #[inline]
    fn rk4(&self, s: PlantState, u: f64, h: f64, uniform: bool) -> PlantState {
        let half = 0.5 * h;
        let a1 = self.accel(s.y, s.v, u, uniform);
        let v2 = s.v + half * a1;
        let a2 = self.accel(s.y + half * s.v, v2, u, uniform);
        let v3 = s.v + half * a2;
        let a3 = self.accel(s.y + half * v2, v3, u, uniform);
        let v4 = s.v + h * a3;
        let a4 = self.accel(s.y + h * v3, v4, u, uniform);
        PlantState {
            y: s.y + h / 6.0 * (s.v + 2.0 * v2 + 2.0 * v3 + v4),
            v: s.v + h / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4),
        }
    }

    /// The time in `(0, len]` at which the RK4 solution from the current state
    /// reaches `dy = 0` (Illinois variant of regula falsi on `g(tau) = s*v(tau)`).
    fn locate_rest(&self, u: f64, len: f64, uniform: bool) -> f64 {
        let g = |tau: f64| self.rk4(self.state, u, tau, uniform).v * self.dir;
        let (mut a, mut ga) = (0.0, self.state.v * self.dir);
        let (mut b, mut gb) = (len, g(len));
        let mut side = 0i8;
        for _ in 0..100 {
            if gb == 0.0 || (b - a) <= 4.0 * f64::EPSILON * len {
                break;
            }
            let c = (a * gb - b * ga) / (gb - ga);
            let c = if c > a && c < b { c } else { 0.5 * (a + b) };
            let gc = g(c);
            if gc > 0.0 {
                a = c;
                ga = gc;
                if side == 1 {
                    gb *= 0.5;
                }
                side = 1;
            } else {
                b = c;
                gb = gc;
                if side == -1 {
                    ga *= 0.5;
                }
                side = -1;
            }
        }
        b
    }
}
