//! Plant parameters: Table I of the paper plus the force ripple of its "realistic model".

use serde::{Deserialize, Serialize};

use crate::error::{ParameterError, finite, non_negative, positive};

/// Sampling time of the whole study, `Ts = 1e-4 s` (paper, Sec. II-A).
pub const TS: f64 = 1e-4;

/// Friction of eq. (2):
/// `F = fv*dy + fc*sign(dy) + (fs - fc)*sign(dy)*exp(-(dy/vs)^2) + c1*sin(omega*y)`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FrictionParams {
    /// Coulomb friction `fc` \[N\].
    pub fc: f64,
    /// Viscous friction `fv` [N/(m/s)].
    pub fv: f64,
    /// Static (Stribeck peak) friction `fs` \[N\]; the break-away force at rest.
    pub fs: f64,
    /// Stribeck velocity `vs` [m/s].
    pub vs: f64,
    /// Amplitude of the position-dependent sinusoid `c1` \[N\].
    pub c1: f64,
    /// Spatial frequency of the sinusoid `omega` [rad/m].
    pub omega: f64,
}

impl FrictionParams {
    /// Table I of the paper (identified on the experimental CLM).
    pub const TABLE_I: Self = Self {
        fc: 8.72,
        fv: 41.22,
        fs: 14.63,
        vs: 1.23e-3,
        c1: -1.44,
        omega: 2.21,
    };

    /// Rejects non-physical values, naming the parameter.
    pub fn validate(&self) -> Result<(), ParameterError> {
        non_negative("fc", self.fc)?;
        non_negative("fv", self.fv)?;
        non_negative("fs", self.fs)?;
        positive("vs", self.vs)?;
        finite("c1", self.c1)?;
        finite("omega", self.omega)?;
        if self.fs < self.fc {
            return Err(ParameterError::new(
                "fs",
                self.fs,
                "static friction must be >= the Coulomb friction fc",
            ));
        }
        Ok(())
    }
}

/// One term `amplitude * sin(2*pi*harmonic*y/period + phase)` of the force ripple.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RippleHarmonic {
    /// Order of the harmonic of the magnet pitch (1 = fundamental).
    pub harmonic: u32,
    /// Amplitude \[N\].
    pub amplitude: f64,
    /// Phase \[rad\].
    pub phase: f64,
}

/// Position-periodic force ripple with the magnet pitch as period.
///
/// The paper's data come from a Simulink model with commutation and a Fourier model
/// of the electromagnetics whose ripple parameters are not published (docs/paper.md §1), so
/// the ripple is a configurable Fourier series. An empty series reproduces eq. (1)
/// exactly.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Ripple {
    /// Magnet pitch `tau` \[m\]: the period of the ripple in position.
    pub period: f64,
    /// The Fourier terms.
    pub harmonics: Vec<RippleHarmonic>,
}

impl Ripple {
    /// Default magnet pitch \[m\], of the order of industrial coreless linear motors.
    pub const DEFAULT_PERIOD: f64 = 0.03;
    /// Default amplitude of the fundamental \[N\]; see the crate docs for why.
    pub const DEFAULT_AMPLITUDE: f64 = 0.05;

    /// No ripple: the plant is exactly eq. (1).
    pub fn none() -> Self {
        Self {
            period: Self::DEFAULT_PERIOD,
            harmonics: Vec::new(),
        }
    }

    /// A single fundamental of the given amplitude at the default pitch.
    pub fn fundamental(amplitude: f64) -> Self {
        let harmonics = if amplitude == 0.0 {
            Vec::new()
        } else {
            vec![RippleHarmonic {
                harmonic: 1,
                amplitude,
                phase: 0.0,
            }]
        };
        Self {
            period: Self::DEFAULT_PERIOD,
            harmonics,
        }
    }

    /// Ripple force at position `y` \[N\].
    pub fn force(&self, y: f64) -> f64 {
        let k0 = std::f64::consts::TAU / self.period;
        self.harmonics
            .iter()
            .map(|h| h.amplitude * (k0 * f64::from(h.harmonic) * y + h.phase).sin())
            .sum()
    }

    /// Sum of the amplitudes: a bound on |F_rip| \[N\].
    pub fn bound(&self) -> f64 {
        self.harmonics.iter().map(|h| h.amplitude.abs()).sum()
    }

    /// Rejects a non-positive period and non-finite terms.
    pub fn validate(&self) -> Result<(), ParameterError> {
        positive("ripple_period", self.period)?;
        for h in &self.harmonics {
            finite("ripple_amplitude", h.amplitude)?;
            finite("ripple_phase", h.phase)?;
            if h.harmonic == 0 {
                return Err(ParameterError::new("ripple_harmonic", 0.0, "must be >= 1"));
            }
        }
        Ok(())
    }
}

/// All constants of the coreless linear motor: `m*ddy = u - F_fric(dy, y) - F_rip(y)`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlantParams {
    /// Moving mass `m` \[kg\].
    pub mass: f64,
    /// Friction of eq. (2).
    pub friction: FrictionParams,
    /// Force ripple.
    pub ripple: Ripple,
}

impl PlantParams {
    /// Table I of the paper, no ripple: exactly eq. (1) with eq. (2).
    pub fn table_i() -> Self {
        Self {
            mass: 19.96,
            friction: FrictionParams::TABLE_I,
            ripple: Ripple::none(),
        }
    }

    /// Table I with a fundamental ripple of the given amplitude \[N\].
    pub fn with_ripple_amplitude(amplitude: f64) -> Self {
        Self {
            ripple: Ripple::fundamental(amplitude),
            ..Self::table_i()
        }
    }

    /// Rejects non-physical values, naming the parameter.
    pub fn validate(&self) -> Result<(), ParameterError> {
        positive("m", self.mass)?;
        self.friction.validate()?;
        self.ripple.validate()
    }

    /// Friction of eq. (2) at velocity `v` and position `y`, with
    /// `sign(0) = 0` (the value at rest is then just the position-dependent term).
    pub fn friction_force(&self, v: f64, y: f64) -> f64 {
        let f = &self.friction;
        let s = sign(v);
        f.fv * v
            + s * (f.fc + (f.fs - f.fc) * (-(v / f.vs).powi(2)).exp())
            + f.c1 * (f.omega * y).sin()
    }

    /// Forces that depend on position only, acting also at rest: the sinusoid of
    /// eq. (2) plus the ripple \[N\].
    pub fn position_force(&self, y: f64) -> f64 {
        self.friction.c1 * (self.friction.omega * y).sin() + self.ripple.force(y)
    }
}

impl Default for PlantParams {
    /// Table I plus the default ripple (fundamental, [`Ripple::DEFAULT_AMPLITUDE`]).
    fn default() -> Self {
        Self::with_ripple_amplitude(Ripple::DEFAULT_AMPLITUDE)
    }
}

/// `sign` with `sign(0) = 0`, as in the paper's friction models (`f64::signum`
/// returns 1 for +0).
#[inline]
pub fn sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}
