//! Input feature maps: what each network sees at time `t`.

use pgnn_physics::feedforward::Window;
use pgnn_physics::params::sign;
use serde::{Deserialize, Serialize};

/// Largest feature dimension (PGNN's eight physics-guided inputs).
pub const MAX_FEATURES: usize = 8;

/// A feature vector of up to [`MAX_FEATURES`] values (no allocation per sample).
pub type Features = [f64; MAX_FEATURES];

/// Which inputs a network sees.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum FeatureMap {
    /// eq. (10): `r(t+1), r(t), r(t-1), r(t-2), u(t-1)`.
    Nnarx,
    /// eq. (15), the physics-guided input transformation:
    /// `ddr(t), u(t-1), r(t), r(t-1), dr(t), dr(t-1), sign(dr(t)), sign(dr(t-1))`.
    PhysicsGuided,
}

impl FeatureMap {
    /// Number of inputs.
    pub const fn dim(self) -> usize {
        match self {
            FeatureMap::Nnarx => 5,
            FeatureMap::PhysicsGuided => 8,
        }
    }

    /// Names of the inputs, for reports and model files.
    pub fn names(self) -> &'static [&'static str] {
        match self {
            FeatureMap::Nnarx => &["r(t+1)", "r(t)", "r(t-1)", "r(t-2)", "u(t-1)"],
            FeatureMap::PhysicsGuided => &[
                "ddr(t)",
                "u(t-1)",
                "r(t)",
                "r(t-1)",
                "dr(t)",
                "dr(t-1)",
                "sign(dr(t))",
                "sign(dr(t-1))",
            ],
        }
    }

    /// The features at `t` from the position window and the previous force.
    #[inline]
    pub fn features(self, w: &Window, u_prev: f64, ts: f64) -> Features {
        let mut x = [0.0; MAX_FEATURES];
        match self {
            FeatureMap::Nnarx => {
                x[..5].copy_from_slice(&[w.next, w.now, w.prev, w.prev2, u_prev]);
            }
            FeatureMap::PhysicsGuided => {
                let (dr, dr1) = (w.dx(ts), w.dx_prev(ts));
                x = [
                    w.ddx(ts),
                    u_prev,
                    w.now,
                    w.prev,
                    dr,
                    dr1,
                    sign(dr),
                    sign(dr1),
                ];
            }
        }
        x
    }

    /// Physical weights of the friction compensator `u = -u(t-1) + m ddr + fv (dr + dr1)
    /// + fc (sign dr + sign dr1)` on these inputs: the PGNN-II physics-layer start
    /// (docs/paper.md §4: `[0, m, fv, fv, fc, fc]` on the matching inputs, -1 on `u(t-1)`).
    pub fn friction_compensator_weights(self, m: f64, fv: f64, fc: f64) -> Option<Features> {
        match self {
            FeatureMap::PhysicsGuided => Some([m, -1.0, 0.0, 0.0, fv, fv, fc, fc]),
            FeatureMap::Nnarx => None,
        }
    }

    /// Index of `u(t-1)` among the inputs: the recursion's feedback path.
    pub const fn u_prev_index(self) -> usize {
        match self {
            FeatureMap::Nnarx => 4,
            FeatureMap::PhysicsGuided => 1,
        }
    }
}
