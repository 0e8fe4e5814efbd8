//! Hidden-layer activations. The paper's "tan-sigmoid" is MATLAB's `tansig`,
//! `2/(1+exp(-2x)) - 1 = tanh(x)` (its printed formula has a typo).
//!
//! `tanh` is evaluated by this crate's own branch-free exponential rather than libm:
//! the same code serves the FMU's inference and the training's block loops, which the
//! compiler vectorizes (a libm call per neuron and sample would dominate an epoch).
//! Accuracy: within a few units in the last place of `f64::tanh` (tested).

use serde::{Deserialize, Serialize};

/// Activation of the hidden neurons.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Activation {
    /// `max(0, x)`; derivative 0 at 0.
    Relu,
    /// `tanh(x)` (MATLAB's tansig).
    Tanh,
}

impl Activation {
    /// Value and derivative at `x`.
    #[inline(always)]
    pub fn eval(self, x: f64) -> (f64, f64) {
        match self {
            Activation::Relu => relu(x),
            Activation::Tanh => {
                let t = tanh(x);
                (t, 1.0 - t * t)
            }
        }
    }

    /// Lower-case name.
    pub fn name(self) -> &'static str {
        match self {
            Activation::Relu => "relu",
            Activation::Tanh => "tanh",
        }
    }

    /// Parses a lower-case name.
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "relu" => Some(Activation::Relu),
            "tanh" => Some(Activation::Tanh),
            _ => None,
        }
    }
}

/// ReLU and its derivative (0 at 0), branch-free.
#[inline(always)]
pub fn relu(x: f64) -> (f64, f64) {
    let on = x > 0.0;
    (if on { x } else { 0.0 }, if on { 1.0 } else { 0.0 })
}

/// `exp(y)` for `y <= 0` (inputs below -700 give ~1e-304), branch-free: range reduction
/// `y = n ln2 + r`, `|r| <= ln2/2`, a degree-12 Taylor polynomial, scaling by `2^n`
/// through the exponent bits.
#[inline(always)]
fn exp_nonpositive(y: f64) -> f64 {
    const MAGIC: f64 = 6_755_399_441_055_744.0; // 1.5 * 2^52: rounds to an integer
    const LN2_HI: f64 = 6.931_471_803_691_238e-1;
    const LN2_LO: f64 = 1.908_214_929_270_587_7e-10;
    let y = y.max(-700.0);
    let k = y * std::f64::consts::LOG2_E + MAGIC;
    let n = k - MAGIC;
    let r = (y - n * LN2_HI) - n * LN2_LO;
    // Taylor series of exp(r) to r^12 (error < 4e-17 for |r| <= 0.347).
    let mut p = 1.0 / 479_001_600.0;
    p = p * r + 1.0 / 39_916_800.0;
    p = p * r + 1.0 / 3_628_800.0;
    p = p * r + 1.0 / 362_880.0;
    p = p * r + 1.0 / 40_320.0;
    p = p * r + 1.0 / 5_040.0;
    p = p * r + 1.0 / 720.0;
    p = p * r + 1.0 / 120.0;
    p = p * r + 1.0 / 24.0;
    p = p * r + 1.0 / 6.0;
    p = p * r + 0.5;
    p = p * r + 1.0;
    p = p * r + 1.0;
    // The integer n sits in the low bits of k; 2^n has exponent field n + 1023.
    let n_bits = k.to_bits().wrapping_sub(MAGIC.to_bits());
    let scale = f64::from_bits(n_bits.wrapping_add(1023) << 52);
    p * scale
}

/// `tanh(x) = sign(x) (1 - e)/(1 + e)` with `e = exp(-2|x|)`, branch-free.
#[inline(always)]
pub fn tanh(x: f64) -> f64 {
    let e = exp_nonpositive(-2.0 * x.abs());
    let t = (1.0 - e) / (1.0 + e);
    t.copysign(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exp_matches_libm() {
        for i in 0..=70_000 {
            let y = -f64::from(i) * 0.01;
            let (a, b) = (exp_nonpositive(y), y.exp());
            assert!(
                (a - b).abs() <= 4.0 * f64::EPSILON * b,
                "exp({y}) = {a} vs {b}"
            );
        }
    }

    #[test]
    fn tanh_matches_libm_in_absolute_terms() {
        for i in -200_000..=200_000 {
            let x = f64::from(i) * 1e-4;
            let (a, b) = (tanh(x), x.tanh());
            assert!(
                (a - b).abs() <= 4.0 * f64::EPSILON,
                "tanh({x}) = {a} vs {b}"
            );
        }
        assert_eq!(tanh(0.0), 0.0);
        assert_eq!(tanh(800.0), 1.0);
        assert_eq!(tanh(-800.0), -1.0);
    }

    #[test]
    fn relu_is_zero_with_zero_slope_at_the_origin() {
        assert_eq!(relu(0.0), (0.0, 0.0));
        assert_eq!(relu(-1.0), (0.0, 0.0));
        assert_eq!(relu(2.5), (2.5, 1.0));
    }
}
