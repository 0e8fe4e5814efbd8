//! Position-dependent forces (the sinusoid of eq. (2) and the ripple),
//! evaluated cheaply near a base point.
//!
//! Inside one sample the mover travels a few micrometres, so every sinusoid
//! `a*sin(k*y + phi)` changes its phase by `k*dy` of order 1e-3 rad. Evaluating
//! `sin` and `cos` once at the start of the sample and the small increment by its
//! Taylor series (angle addition) gives the same value to rounding, at a fraction of
//! the cost of four or more `sin` calls per sub-step. This is what lets the closed
//! loop run at tens of millions of samples per second.

use serde::{Deserialize, Serialize};

use crate::params::PlantParams;

/// Increments `|k*dy|` above this fall back to a direct `sin` evaluation. Below it the
/// Taylor series to `x^7` (sin) and `x^8` (cos) is exact to rounding:
/// `0.05^9/9! < 6e-18`.
const TAYLOR_LIMIT: f64 = 0.05;

/// The base point moves only when some term's phase has drifted by this much from
/// it, so that a sample costs no `sin_cos` at all most of the time; the Taylor series
/// still covers the drift plus the travel of one sample.
const REBASE_PHASE: f64 = 0.02;

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
struct Term {
    amplitude: f64,
    wavenumber: f64,
    phase: f64,
}

/// The sinusoidal terms of a plant, with their `sin`/`cos` at a base position.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PositionForce {
    terms: Vec<Term>,
    base_y: f64,
    base: Vec<(f64, f64)>,
    bound: f64,
    /// Largest wavenumber of the terms [rad/m].
    max_wavenumber: f64,
}

impl PositionForce {
    /// Collects the sinusoid of eq. (2) and every ripple harmonic.
    pub fn new(params: &PlantParams) -> Self {
        let mut terms = Vec::new();
        let f = &params.friction;
        if f.c1 != 0.0 {
            terms.push(Term {
                amplitude: f.c1,
                wavenumber: f.omega,
                phase: 0.0,
            });
        }
        let k0 = std::f64::consts::TAU / params.ripple.period;
        for h in &params.ripple.harmonics {
            if h.amplitude != 0.0 {
                terms.push(Term {
                    amplitude: h.amplitude,
                    wavenumber: k0 * f64::from(h.harmonic),
                    phase: h.phase,
                });
            }
        }
        let bound = terms.iter().map(|t| t.amplitude.abs()).sum();
        let max_wavenumber = terms.iter().map(|t| t.wavenumber.abs()).fold(0.0, f64::max);
        let mut this = Self {
            base: vec![(0.0, 1.0); terms.len()],
            terms,
            base_y: f64::NAN,
            bound,
            max_wavenumber,
        };
        this.rebase(0.0);
        this
    }

    /// Upper bound of the total position-dependent force \[N\].
    pub fn bound(&self) -> f64 {
        self.bound
    }

    /// Moves the base point to `y` (one `sin_cos` per term) when the phase drift from
    /// the current base exceeds `REBASE_PHASE`; otherwise keeps it.
    #[inline]
    pub fn rebase(&mut self, y: f64) {
        if ((y - self.base_y).abs() * self.max_wavenumber) < REBASE_PHASE {
            return;
        }
        self.base_y = y;
        for (term, base) in self.terms.iter().zip(self.base.iter_mut()) {
            *base = (term.wavenumber * y + term.phase).sin_cos();
        }
    }

    /// Force at `y`, near the base point \[N\].
    #[inline]
    pub fn force(&self, y: f64) -> f64 {
        let dy = y - self.base_y;
        let mut total = 0.0;
        for (term, &(s0, c0)) in self.terms.iter().zip(self.base.iter()) {
            let x = term.wavenumber * dy;
            let (sx, cx) = if x.abs() < TAYLOR_LIMIT {
                small_sin_cos(x)
            } else {
                x.sin_cos()
            };
            total += term.amplitude * (s0 * cx + c0 * sx);
        }
        total
    }

    /// Force at `y` by direct evaluation, the naive reference.
    pub fn force_direct(&self, y: f64) -> f64 {
        self.terms
            .iter()
            .map(|t| t.amplitude * (t.wavenumber * y + t.phase).sin())
            .sum()
    }
}

/// `sin(x)` and `cos(x)` for `|x| < 0.05` by their Taylor series (Horner form).
#[inline]
fn small_sin_cos(x: f64) -> (f64, f64) {
    let x2 = x * x;
    let s = x * (1.0 - x2 / 6.0 * (1.0 - x2 / 20.0 * (1.0 - x2 / 42.0)));
    let c = 1.0 - x2 / 2.0 * (1.0 - x2 / 12.0 * (1.0 - x2 / 30.0 * (1.0 - x2 / 56.0)));
    (s, c)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn taylor_matches_libm_to_rounding() {
        for i in -1000..=1000 {
            let x = f64::from(i) * TAYLOR_LIMIT / 1000.0;
            let (s, c) = small_sin_cos(x);
            assert!(
                (s - x.sin()).abs() <= 2.0 * f64::EPSILON * x.abs().max(1e-300),
                "sin {x}"
            );
            assert!((c - x.cos()).abs() <= 2.0 * f64::EPSILON, "cos {x}");
        }
    }

    #[test]
    fn near_evaluation_equals_direct() {
        let params = PlantParams::with_ripple_amplitude(0.7);
        let mut pf = PositionForce::new(&params);
        for &y0 in &[0.0, 0.0123, -0.3, 0.05] {
            pf.rebase(y0);
            for &dy in &[0.0, 1e-7, -3e-6, 2e-5, 1e-3, 0.2] {
                let y = y0 + dy;
                let direct = params.position_force(y);
                assert!((pf.force(y) - direct).abs() < 1e-14, "y0={y0} dy={dy}");
                assert!((pf.force_direct(y) - direct).abs() < 1e-14);
            }
        }
    }
}
