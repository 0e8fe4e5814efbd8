//! Third-order (jerk-limited) point-to-point references (Lambrechts,
//! Boerlage, Steinbuch 2005) and the back-and-forth cycles of the study.
//!
//! A move of distance `p` has seven segments of durations `t1 t2 t1 t3 t1 t2 t1`
//! with jerk `+j, 0, -j, 0, -j, 0, +j`. In discrete time every duration is rounded
//! up to a whole number of samples and the jerk lowered so that the distance is met
//! exactly: `p = j t1 (t1 + t2)(2 t1 + t2 + t3)`, linear in `j`.

use serde::{Deserialize, Serialize};

use crate::error::{ParameterError, positive};

/// Limits of a point-to-point move.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MotionLimits {
    /// Distance of the move `p` \[m\].
    pub distance: f64,
    /// Maximum velocity [m/s].
    pub velocity: f64,
    /// Maximum acceleration [m/s^2].
    pub acceleration: f64,
    /// Maximum jerk [m/s^3].
    pub jerk: f64,
}

/// The three references of the paper (Sec. IV).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Preset {
    /// 0 -> 0.05 m, 0.05 m/s, 4 m/s^2, 1000 m/s^3.
    Nominal,
    /// Velocity and acceleration times 4.
    Fast,
    /// Velocity and acceleration divided by 4.
    Slow,
}

impl Preset {
    /// All presets in the paper's order.
    pub const ALL: [Preset; 3] = [Preset::Nominal, Preset::Fast, Preset::Slow];

    /// Lower-case name (`nominal`, `fast`, `slow`).
    pub fn name(self) -> &'static str {
        match self {
            Preset::Nominal => "nominal",
            Preset::Fast => "fast",
            Preset::Slow => "slow",
        }
    }

    /// Parses a lower-case name.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|p| p.name() == name)
    }

    /// The limits of this preset.
    pub const fn limits(self) -> MotionLimits {
        let nominal = MotionLimits {
            distance: 0.05,
            velocity: 0.05,
            acceleration: 4.0,
            jerk: 1000.0,
        };
        let scale = match self {
            Preset::Nominal => 1.0,
            Preset::Fast => 4.0,
            Preset::Slow => 0.25,
        };
        MotionLimits {
            distance: nominal.distance,
            velocity: nominal.velocity * scale,
            acceleration: nominal.acceleration * scale,
            jerk: nominal.jerk,
        }
    }
}

impl MotionLimits {
    /// Rejects zero, negative and non-finite limits, naming the limit.
    pub fn validate(&self) -> Result<(), ParameterError> {
        positive("distance", self.distance)?;
        positive("velocity", self.velocity)?;
        positive("acceleration", self.acceleration)?;
        positive("jerk", self.jerk)?;
        Ok(())
    }
}

/// Kinematic state on the reference.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Kinematics {
    /// Position \[m\].
    pub p: f64,
    /// Velocity [m/s].
    pub v: f64,
    /// Acceleration [m/s^2].
    pub a: f64,
    /// Jerk [m/s^3] in the segment.
    pub j: f64,
}

/// A planned point-to-point move from 0 to `distance`, durations in samples.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PointToPoint {
    distance: f64,
    ts: f64,
    /// Segment durations in samples: t1, t2, t3.
    samples: [u64; 3],
    /// Jerk after lowering for the exact distance [m/s^3].
    jerk: f64,
    /// Segment start times [s] and jerks, 7 segments.
    segments: [(f64, f64); 7],
    /// Kinematic state at each segment start.
    starts: [Kinematics; 7],
}

/// Rounds a duration up to whole samples, ignoring rounding noise of 1e-9 samples.
fn samples_up(t: f64, ts: f64) -> u64 {
    let n = t / ts;
    if n <= 1e-9 {
        0
    } else {
        (n - 1e-9).ceil() as u64
    }
}

impl PointToPoint {
    /// Plans a move under `limits` with sample time `ts` (steps 1-4 below).
    pub fn plan(limits: MotionLimits, ts: f64) -> Result<Self, ParameterError> {
        limits.validate()?;
        positive("ts", ts)?;
        let MotionLimits {
            distance: p,
            velocity: v,
            acceleration: a,
            jerk: j,
        } = limits;
        // 1. Jerk phase.
        let mut t1 = (p / (2.0 * j)).cbrt();
        if j * t1 * t1 > v {
            t1 = (v / j).sqrt();
        }
        if j * t1 > a {
            t1 = a / j;
        }
        // 2. Constant-acceleration phase.
        let mut t2 = (t1 * t1 / 4.0 + p / (j * t1)).sqrt() - 1.5 * t1;
        if j * t1 * t1 + j * t1 * t2 > v {
            t2 = v / (j * t1) - t1;
        }
        let t2 = t2.max(0.0);
        // 3. Constant-velocity phase.
        let t3 =
            ((p - 2.0 * j * t1.powi(3) - 3.0 * j * t1 * t1 * t2 - j * t1 * t2 * t2) / v).max(0.0);
        // 4. Whole samples, jerk lowered to meet p exactly.
        let samples = [
            samples_up(t1, ts).max(1),
            samples_up(t2, ts),
            samples_up(t3, ts),
        ];
        let [t1, t2, t3] = samples.map(|n| n as f64 * ts);
        let jerk = p / (t1 * (t1 + t2) * (2.0 * t1 + t2 + t3));
        let durations = [t1, t2, t1, t3, t1, t2, t1];
        let jerks = [jerk, 0.0, -jerk, 0.0, -jerk, 0.0, jerk];
        let mut segments = [(0.0, 0.0); 7];
        let mut starts = [Kinematics::default(); 7];
        let mut time = 0.0;
        let mut k = Kinematics::default();
        for i in 0..7 {
            segments[i] = (time, jerks[i]);
            k.j = jerks[i];
            starts[i] = k;
            k = propagate(k, durations[i]);
            time += durations[i];
        }
        Ok(Self {
            distance: p,
            ts,
            samples,
            jerk,
            segments,
            starts,
        })
    }

    /// Segment durations t1, t2, t3 \[s\].
    pub fn durations(&self) -> [f64; 3] {
        self.samples.map(|n| n as f64 * self.ts)
    }

    /// Segment durations in samples.
    pub fn duration_samples(&self) -> [u64; 3] {
        self.samples
    }

    /// Jerk actually used (lowered from the limit to meet the distance exactly).
    pub fn jerk(&self) -> f64 {
        self.jerk
    }

    /// Whole move duration in samples: `4 t1 + 2 t2 + t3`.
    pub fn total_samples(&self) -> u64 {
        4 * self.samples[0] + 2 * self.samples[1] + self.samples[2]
    }

    /// Distance \[m\].
    pub fn distance(&self) -> f64 {
        self.distance
    }

    /// Kinematics at time `t` \[s\] after the start; exactly the end point after the move.
    pub fn at(&self, t: f64) -> Kinematics {
        if t <= 0.0 {
            return Kinematics::default();
        }
        if t >= self.total_samples() as f64 * self.ts {
            return Kinematics {
                p: self.distance,
                ..Kinematics::default()
            };
        }
        let i = self
            .segments
            .iter()
            .rposition(|&(start, _)| start <= t)
            .unwrap_or(0);
        propagate(self.starts[i], t - self.segments[i].0)
    }

    /// Kinematics at sample `k` (time `k*ts`).
    pub fn at_sample(&self, k: u64) -> Kinematics {
        self.at(k as f64 * self.ts)
    }
}

/// Constant-jerk propagation over `dt`.
fn propagate(k: Kinematics, dt: f64) -> Kinematics {
    Kinematics {
        p: k.p + k.v * dt + k.a * dt * dt / 2.0 + k.j * dt.powi(3) / 6.0,
        v: k.v + k.a * dt + k.j * dt * dt / 2.0,
        a: k.a + k.j * dt,
        j: k.j,
    }
}

/// Duration \[s\] of one back-and-forth cycle of the nominal reference at `TS` (39 340
/// samples): the default experiment of the controller FMU and of `ClmLoop.ssp`. A named
/// constant because an FMU's default experiment is a `const`; a test checks it against
/// [`BackAndForth::preset`]`(Preset::Nominal, TS)`.
pub const NOMINAL_CYCLE_DURATION: f64 = 3.934;

/// Back-and-forth cycles: move 0 -> p, dwell, move p -> 0, dwell; the dwell makes the
/// mover spend half of the time at constant velocity (dwell = t3 - 4 t1 - 2 t2).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BackAndForth {
    motion: PointToPoint,
    dwell: u64,
}

impl BackAndForth {
    /// The cycle of a planned move.
    pub fn new(motion: PointToPoint) -> Self {
        let [n1, n2, n3] = motion.duration_samples();
        let dwell = n3.saturating_sub(4 * n1 + 2 * n2);
        Self { motion, dwell }
    }

    /// The cycle of a preset with sample time `ts`.
    pub fn preset(preset: Preset, ts: f64) -> Self {
        Self::new(PointToPoint::plan(preset.limits(), ts).expect("presets are valid"))
    }

    /// The cycle of any limits.
    pub fn with_limits(limits: MotionLimits, ts: f64) -> Result<Self, ParameterError> {
        Ok(Self::new(PointToPoint::plan(limits, ts)?))
    }

    /// The move.
    pub fn motion(&self) -> &PointToPoint {
        &self.motion
    }

    /// Samples in one back-and-forth cycle.
    pub fn cycle_samples(&self) -> u64 {
        2 * (self.motion.total_samples() + self.dwell)
    }

    /// Kinematics at sample `k`, cycles repeating for ever.
    pub fn at_sample(&self, k: u64) -> Kinematics {
        let half = self.motion.total_samples() + self.dwell;
        let k = k % self.cycle_samples();
        if k < half {
            self.motion.at_sample(k)
        } else {
            let m = self.motion.at_sample(k - half);
            Kinematics {
                p: self.motion.distance() - m.p,
                v: -m.v,
                a: -m.a,
                j: -m.j,
            }
        }
    }

    /// Sampled positions of `cycles` cycles: `r[k]` for `k = 0 .. cycles*cycle_samples()`.
    pub fn positions(&self, cycles: u64) -> Vec<f64> {
        (0..cycles * self.cycle_samples())
            .map(|k| self.at_sample(k).p)
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::TS;

    #[test]
    fn the_named_nominal_cycle_duration_is_the_planned_one() {
        let samples = BackAndForth::preset(Preset::Nominal, TS).cycle_samples();
        assert_eq!(samples, 39_340);
        assert_eq!((NOMINAL_CYCLE_DURATION / TS).round() as u64, samples);
        assert!((NOMINAL_CYCLE_DURATION - samples as f64 * TS).abs() < 1e-12);
    }
}
