//! The operating envelope: what the user declares the machine will run (its velocity and
//! acceleration limits, positions over its stroke). It is a statement about the machine,
//! never read off data, and two things are built from it:
//!
//! - the extrapolation set of the physics-compliance regularization (the authors'
//!   PGNN-Toolbox cost function, docs "Off the training motion"): a grid of states
//!   `(p, v, a)` spanning the envelope, each turned into a regressor window by
//!   constant-acceleration kinematics, `r(t + k) = p + v k Ts + a (k Ts)^2 / 2`;
//! - the envelope identification experiment: back-and-forth motions at velocities and
//!   accelerations spread up to the envelope's limits.

use serde::{Deserialize, Serialize};

use crate::error::{ParameterError, finite, positive};
use crate::feedforward::Window;
use crate::trajectory::{Kinematics, MotionLimits};

/// Points per axis of the extrapolation grid: 20 x 20 x 20 states, as the toolbox's grid.
pub const GRID_POINTS_PER_AXIS: usize = 20;

/// The machine's operating envelope.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Envelope {
    /// Largest speed the machine runs [m/s] (velocities from `-velocity` to `velocity`).
    pub velocity: f64,
    /// Largest acceleration the machine runs [m/s^2].
    pub acceleration: f64,
    /// Positions of the stroke, `[min, max]` \[m\].
    pub position: [f64; 2],
}

impl Envelope {
    /// Checks that the limits are finite, positive and the stroke not empty.
    pub fn validate(&self) -> Result<(), ParameterError> {
        positive("envelope velocity", self.velocity)?;
        positive("envelope acceleration", self.acceleration)?;
        let [lo, hi] = self.position;
        finite("envelope position (min)", lo)?;
        finite("envelope position (max)", hi)?;
        if !(hi >= lo) {
            return Err(ParameterError::new(
                "envelope position (max)",
                hi,
                format!("must be >= the minimum position {lo}"),
            ));
        }
        Ok(())
    }

    /// The grid of `n` x `n` x `n` states: `n` positions over the stroke, `n` velocities in
    /// `[-velocity, velocity]`, `n` accelerations in `[-acceleration, acceleration]`, each
    /// axis evenly spaced with both ends included (one point at the middle for `n = 1`).
    /// Order: position slowest, acceleration fastest.
    pub fn grid(&self, n: usize) -> Vec<Kinematics> {
        let axis = |lo: f64, hi: f64| -> Vec<f64> {
            match n {
                0 => Vec::new(),
                1 => vec![0.5 * (lo + hi)],
                _ => (0..n)
                    .map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64)
                    .collect(),
            }
        };
        let ps = axis(self.position[0], self.position[1]);
        let vs = axis(-self.velocity, self.velocity);
        let accs = axis(-self.acceleration, self.acceleration);
        let mut out = Vec::with_capacity(ps.len() * vs.len() * accs.len());
        for &p in &ps {
            for &v in &vs {
                for &a in &accs {
                    out.push(Kinematics { p, v, a, j: 0.0 });
                }
            }
        }
        out
    }

    /// The identification motions over the envelope: back-and-forth moves over the
    /// stroke at `levels` speeds, `velocity / 2^k` with acceleration `acceleration / 2^k`
    /// (k = 0 .. levels - 1), jerk `jerk`, fastest first.
    pub fn motions(&self, levels: u32, jerk: f64) -> Vec<MotionLimits> {
        (0..levels)
            .map(|k| {
                let s = 0.5f64.powi(k as i32);
                MotionLimits {
                    distance: self.position[1] - self.position[0],
                    velocity: self.velocity * s,
                    acceleration: self.acceleration * s,
                    jerk,
                }
            })
            .collect()
    }
}

/// The reference window `r(t+1), r(t), r(t-1), r(t-2)` of a motion at constant
/// acceleration through state `k` at time `t`, sampled at `ts`.
pub fn window_at(k: &Kinematics, ts: f64) -> Window {
    let r = |i: f64| k.p + k.v * i * ts + 0.5 * k.a * (i * ts) * (i * ts);
    Window {
        next: r(1.0),
        now: r(0.0),
        prev: r(-1.0),
        prev2: r(-2.0),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::TS;

    const ENV: Envelope = Envelope {
        velocity: 0.25,
        acceleration: 20.0,
        position: [0.0, 0.05],
    };

    #[test]
    fn the_grid_spans_the_envelope_with_both_ends() {
        let g = ENV.grid(GRID_POINTS_PER_AXIS);
        assert_eq!(g.len(), 8000);
        let max = |f: fn(&Kinematics) -> f64| g.iter().map(f).fold(f64::MIN, f64::max);
        let min = |f: fn(&Kinematics) -> f64| g.iter().map(f).fold(f64::MAX, f64::min);
        assert_eq!((min(|k| k.v), max(|k| k.v)), (-0.25, 0.25));
        assert_eq!((min(|k| k.a), max(|k| k.a)), (-20.0, 20.0));
        assert_eq!((min(|k| k.p), max(|k| k.p)), (0.0, 0.05));
        assert_eq!(
            ENV.grid(1),
            vec![Kinematics {
                p: 0.025,
                v: 0.0,
                a: 0.0,
                j: 0.0
            }]
        );
        assert!(ENV.grid(0).is_empty());
    }

    #[test]
    fn the_window_has_the_state_s_velocity_and_acceleration() {
        let k = Kinematics {
            p: 0.01,
            v: 0.2,
            a: -8.0,
            j: 0.0,
        };
        let w = window_at(&k, TS);
        assert_eq!(w.now, 0.01);
        // Central differences of a parabola are exact (up to rounding); `ddx` is the
        // paper's `2 (r(t+1) - 2 r(t) + r(t-1)) / Ts^2`, twice the acceleration.
        assert!((w.dx(TS) - 0.2).abs() < 1e-9);
        assert!((w.ddx(TS) - 2.0 * -8.0).abs() < 1e-4);
    }

    #[test]
    fn bad_envelopes_are_refused_by_name() {
        let bad = Envelope {
            velocity: 0.0,
            ..ENV
        };
        assert_eq!(bad.validate().unwrap_err().name, "envelope velocity");
        let bad = Envelope {
            position: [0.1, 0.0],
            ..ENV
        };
        assert_eq!(bad.validate().unwrap_err().name, "envelope position (max)");
        let bad = Envelope {
            acceleration: f64::NAN,
            ..ENV
        };
        assert_eq!(bad.validate().unwrap_err().name, "envelope acceleration");
        assert!(ENV.validate().is_ok());
    }

    #[test]
    fn the_motions_halve_speed_and_acceleration_per_level() {
        let m = ENV.motions(3, 1000.0);
        assert_eq!(m.len(), 3);
        assert_eq!((m[0].velocity, m[0].acceleration), (0.25, 20.0));
        assert_eq!((m[2].velocity, m[2].acceleration), (0.0625, 5.0));
        assert!(m.iter().all(|l| l.distance == 0.05 && l.jerk == 1000.0));
    }
}
