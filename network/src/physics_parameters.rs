//! The physics layer of PGNN-II (eq. (16), `T(x1) = x1`) read back in physical units:
//! `u_phys = m ddr(t) + theta_u u(t-1) + w_r r(t) + w_r1 r(t-1) + fv dr(t) + fv1 dr(t-1)`
//! `+ fc sign(dr(t)) + fc1 sign(dr(t-1)) + bias`. Started at the friction compensator
//! (eq. (9): `[m, -1, 0, 0, fv, fv, fc, fc]`, bias 0), then trained with the network:
//! how far these move from the plant's true values is the parameter drift the later
//! work of the same group is about.

use serde::{Deserialize, Serialize};

use crate::features::FeatureMap;
use crate::network::Network;

/// The physics layer's weights in physical units, by the input they multiply.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PhysicsParameters {
    /// On `ddr(t)`: the mass \[kg\].
    pub m: f64,
    /// On `u(t-1)` (the friction compensator's -1).
    pub u_prev: f64,
    /// On `r(t)` [N/m].
    pub r: f64,
    /// On `r(t-1)` [N/m].
    pub r_prev: f64,
    /// On `dr(t)`: viscous friction [N/(m/s)].
    pub fv: f64,
    /// On `dr(t-1)`: viscous friction [N/(m/s)].
    pub fv_prev: f64,
    /// On `sign(dr(t))`: Coulomb friction \[N\].
    pub fc: f64,
    /// On `sign(dr(t-1))`: Coulomb friction \[N\].
    pub fc_prev: f64,
    /// The constant of the linear part \[N\]: the output bias with the normalization's
    /// offsets folded in, so that `u = sum_i w_i x_i + bias + (hidden neurons' part)`
    /// where the hidden part is `output gain * sum_j W2_j h_j` (no offset of its own).
    pub bias: f64,
}

impl PhysicsParameters {
    /// The viscous friction as one number: the mean of the weights on `dr(t)` and
    /// `dr(t-1)`, each of which is `fv` in eq. (9) (`F(t) + F(t-1)`).
    pub fn fv_mean(&self) -> f64 {
        (self.fv + self.fv_prev) / 2.0
    }

    /// The Coulomb friction as one number: the mean of the weights on `sign(dr(t))` and
    /// `sign(dr(t-1))`.
    pub fn fc_mean(&self) -> f64 {
        (self.fc + self.fc_prev) / 2.0
    }
}

impl Network {
    /// The physics layer in physical units (`None` for kinds without one).
    pub fn physics_parameters(&self) -> Option<PhysicsParameters> {
        if self.kind.feature_map() != FeatureMap::PhysicsGuided {
            return None;
        }
        let w = self.physical_weights()?;
        let l = self.layout();
        let offsets: f64 = (0..l.inputs)
            .map(|i| w[i] * self.input_norm.center(i))
            .sum();
        let bias =
            self.output_norm.gain(0) * self.params[l.b2()] + self.output_norm.center(0) - offsets;
        Some(PhysicsParameters {
            m: w[0],
            u_prev: w[1],
            r: w[2],
            r_prev: w[3],
            fv: w[4],
            fv_prev: w[5],
            fc: w[6],
            fc_prev: w[7],
            bias,
        })
    }
}
