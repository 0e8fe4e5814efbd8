//! How strongly the recursive feedforward feeds its own output back: the range of
//! `du(t)/du(t-1)` and the Lipschitz bound in `u(t-1)` (after Bolderman et al.
//! 2023, arXiv 2301.08568).
//!
//! In use the network runs on its own previous output, `u(t) = g(u(t-1), w(t))` with `w`
//! the reference terms. If `|dg/du(t-1)| <= L < 1` everywhere, the recursion is a
//! contraction and hence input-to-state stable. With one hidden layer and an activation
//! whose slope lies in `[0, 1]` (ReLU, tanh), in normalized coordinates
//! `dg/du(t-1) = theta_u + sum_i c_i sigma'(z_i)` with `c_i = W2_i W1_{i,u}` and `theta_u`
//! the physics layer's weight on `u(t-1)` (0 without one). Every slope may take any value
//! in `[0, 1]`, so the derivative lies in `[theta_u + sum min(c_i, 0), theta_u + sum
//! max(c_i, 0)]`; the normalization multiplies both ends by the output gain over the
//! `u(t-1)` channel's input gain (both positive), which gives the physical units.

use crate::network::Network;

/// The interval `du(t)/du(t-1)` lies in over all inputs, in physical units (N/N).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SlopeRange {
    /// The smallest value any input can give (not necessarily reached).
    pub lower: f64,
    /// The largest value any input can give (not necessarily reached).
    pub upper: f64,
}

impl Network {
    /// The normalized `theta_u`, the `c_i`, and the scale to physical units, with weights
    /// `p`.
    fn u_prev_terms(&self, p: &[f64]) -> (f64, impl Iterator<Item = f64>, f64) {
        let l = self.layout();
        let k = self.kind.feature_map().u_prev_index();
        let theta_u = if l.linear { p[l.wp(k)] } else { 0.0 };
        let c = (0..l.hidden).map(move |j| p[l.w2(j)] * p[l.w1(j, k)]);
        let scale = self.output_norm.gain(0) / self.input_norm.gain(k);
        (theta_u, c, scale)
    }

    /// The range of `du(t)/du(t-1)` over all activation slopes in `[0, 1]` (after Bolderman et al. 2023).
    pub fn u_prev_slope_range(&self) -> SlopeRange {
        self.u_prev_slope_range_with(&self.params)
    }

    /// [`Self::u_prev_slope_range`] with weights `p` (training's projection).
    pub fn u_prev_slope_range_with(&self, p: &[f64]) -> SlopeRange {
        let (theta_u, c, scale) = self.u_prev_terms(p);
        let (mut negative, mut positive) = (0.0, 0.0);
        for ci in c {
            negative += ci.min(0.0);
            positive += ci.max(0.0);
        }
        SlopeRange {
            lower: scale * (theta_u + negative),
            upper: scale * (theta_u + positive),
        }
    }

    /// A sufficient Lipschitz constant of the model in `u(t-1)`, in physical units:
    /// `max(|lower|, |upper|)` of [`Self::u_prev_slope_range`]. Below 1 the recursion is
    /// a contraction (after Bolderman et al. 2023); above, nothing is proven either way.
    pub fn u_prev_lipschitz_bound(&self) -> f64 {
        self.u_prev_lipschitz_bound_with(&self.params)
    }

    /// [`Self::u_prev_lipschitz_bound`] with weights `p`.
    pub fn u_prev_lipschitz_bound_with(&self, p: &[f64]) -> f64 {
        let r = self.u_prev_slope_range_with(p);
        r.lower.abs().max(r.upper.abs())
    }

    /// The cruder bound `|theta_u| + sum |c_i|` (physical units): never below
    /// [`Self::u_prev_lipschitz_bound`], equal to it when every term has the same sign.
    pub fn u_prev_triangle_bound(&self) -> f64 {
        let (theta_u, c, scale) = self.u_prev_terms(&self.params);
        scale * (theta_u.abs() + c.map(f64::abs).sum::<f64>())
    }

    /// Scales every weight through which `u(t-1)` enters (`theta_u` and the hidden
    /// layer's column `W1_{., u}`) of `p` by `factor`: the slope range scales by `factor`
    /// too, since each `c_i` and `theta_u` is linear in them and the slopes do not enter
    /// the bound.
    pub fn scale_u_prev_weights(&self, p: &mut [f64], factor: f64) {
        let l = self.layout();
        let k = self.kind.feature_map().u_prev_index();
        if l.linear {
            p[l.wp(k)] *= factor;
        }
        for j in 0..l.hidden {
            p[l.w1(j, k)] *= factor;
        }
    }
}
