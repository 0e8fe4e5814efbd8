//! Physics-compliance regularization, as the authors' PGNN-Toolbox writes its cost function
//! (docs "Off the training motion"): two further blocks of least-squares residuals that pull
//! the network's output towards the least-squares physics model `u_phy*` (the friction
//! compensator, eq. (13)):
//!
//! - on the training points, `sqrt(gamma_ZN / N) (u_phy*(phi(t)) - u_hat(phi(t)))`;
//! - on an extrapolation set, `sqrt(gamma_ZE / N_E) (u_phy*(phi_E(j)) - u_hat(phi_E(j)))`,
//!   the regressors of a grid of states over the operating envelope the user declares
//!   ([`Envelope::grid`]), never points read off data.
//!
//! With the data's `(1/N) sum (u - u_hat)^2` this is the cost
//! `V = (1/N) sum_t (u - u_hat)^2 + (gamma_ZN/N) sum_t (u_phy* - u_hat)^2
//!      + (gamma_ZE/N_E) sum_j (u_phy* - u_hat)^2`;
//! trainlm minimizes `N V`, so the blocks' residuals carry the weights `sqrt(gamma_ZN)` and
//! `sqrt(gamma_ZE N / N_E)`, in the normalized output units the data residuals have.
//! Their Jacobian rows are those of `u_hat` at the extra points, so Levenberg-Marquardt
//! applies unchanged and the block kernels compute them as they do the data's.
//!
//! A grid state `(p, v, a)` becomes a regressor by constant-acceleration kinematics
//! ([`window_at`]); the recursion's input `u(t-1)` has no data there, so it is the physics
//! model's force one sample earlier, `m a + fv (v - a Ts) + fc sign(v - a Ts)`: what the
//! recursion carries on a smooth motion.
//!
//! What it can and cannot do: outside the data the network then follows `u_phy*`, so on
//! a motion far outside the data it tracks like the friction compensator, not better; it
//! removes the network's wild extrapolations, it does not teach the network what it
//! never saw.

use std::ops::Range;

use nalgebra::{DMatrix, DVector};
use pgnn_models::ComplianceRecord;
use pgnn_network::{FeatureMap, MinMax, Network};
use pgnn_physics::envelope::{Envelope, GRID_POINTS_PER_AXIS, window_at};
use pgnn_physics::feedforward::{FrictionCompensator, InverseModel};
use pgnn_physics::identification::IoData;
use pgnn_physics::params::sign;
use serde::{Deserialize, Serialize};

use crate::augmented::ExtraResiduals;
use crate::dataset::{Dataset, Normalized};
use crate::kernel;
use crate::lm::NormalEquations;

/// The physics-compliance settings of a training.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Compliance {
    /// `gamma_ZN`: weight of compliance on the training points (>= 0).
    pub gamma_data: f64,
    /// `gamma_ZE`: weight of compliance on the envelope's grid (>= 0).
    pub gamma_envelope: f64,
    /// The operating envelope whose grid is the extrapolation set.
    pub envelope: Envelope,
}

/// Compliance settings that cannot be trained.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ComplianceError {
    /// A weight that is negative or not finite.
    #[error("{name} must be a finite number >= 0, got {value}")]
    Weight {
        /// `gamma_ZN` or `gamma_ZE`.
        name: &'static str,
        /// The value.
        value: f64,
    },
    /// The envelope is not usable.
    #[error("{0}")]
    Envelope(#[from] pgnn_physics::ParameterError),
}

impl Compliance {
    /// Checks the weights and the envelope.
    pub fn validate(&self) -> Result<(), ComplianceError> {
        for (name, value) in [
            ("gamma_ZN", self.gamma_data),
            ("gamma_ZE", self.gamma_envelope),
        ] {
            if !(value >= 0.0 && value.is_finite()) {
                return Err(ComplianceError::Weight { name, value });
            }
        }
        Ok(self.envelope.validate()?)
    }

    /// What the model file records.
    pub fn record(&self) -> ComplianceRecord {
        ComplianceRecord {
            gamma_data: self.gamma_data,
            gamma_envelope: self.gamma_envelope,
            envelope_velocity: self.envelope.velocity,
            envelope_acceleration: self.envelope.acceleration,
            envelope_position: self.envelope.position,
            grid_points_per_axis: GRID_POINTS_PER_AXIS,
        }
    }
}

/// The physics model's force at a smooth motion through grid state `(p, v, a)` one sample
/// before it: the `u(t-1)` of the extrapolation set's regressors.
fn smooth_previous_force(friction: &FrictionCompensator, v: f64, a: f64, ts: f64) -> f64 {
    let v1 = v - a * ts;
    friction.m * a + friction.fv * v1 + friction.fc * sign(v1)
}

/// The two blocks of compliance points, normalized as the training data: features and the
/// physics model's force as target, each block with its residual weight squared.
#[derive(Debug, Clone, PartialEq)]
pub struct ComplianceSet {
    /// `(points, weight)`: the residuals are `sqrt(weight) (u_hat - u_phy*)`.
    pub blocks: Vec<(Normalized, f64)>,
}

impl ComplianceSet {
    /// The blocks of `compliance` for a network with feature map `map` and the training
    /// data's normalization: the training points `train` of `data` and the envelope's grid;
    /// `friction` is `u_phy*`. A block of weight 0 is left out.
    pub fn new(
        compliance: &Compliance,
        map: FeatureMap,
        (input, output): (&MinMax, &MinMax),
        data: &IoData,
        train: Range<usize>,
        friction: &FrictionCompensator,
    ) -> Self {
        let n = train.len();
        let mut blocks = Vec::new();
        if compliance.gamma_data > 0.0 {
            let mut points = Dataset::from_io(data, map, train.clone());
            points.target = train
                .map(|t| friction.force(&data.window(t), data.u[t - 1]))
                .collect();
            blocks.push((points.normalized(input, output), compliance.gamma_data));
        }
        if compliance.gamma_envelope > 0.0 {
            let points = grid_points(&compliance.envelope, map, friction, data.ts);
            let weight = compliance.gamma_envelope * n as f64 / points.len().max(1) as f64;
            blocks.push((points.normalized(input, output), weight));
        }
        Self { blocks }
    }

    /// Number of residuals.
    pub fn len(&self) -> usize {
        self.blocks.iter().map(|(b, _)| b.len()).sum()
    }

    /// True without residuals.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// The envelope grid's regressors (raw) with the physics model's force as target.
pub fn grid_points(
    envelope: &Envelope,
    map: FeatureMap,
    friction: &FrictionCompensator,
    ts: f64,
) -> Dataset {
    let grid = envelope.grid(GRID_POINTS_PER_AXIS);
    let d = map.dim();
    let mut columns = vec![Vec::with_capacity(grid.len()); d];
    let mut target = Vec::with_capacity(grid.len());
    for k in &grid {
        let w = window_at(k, ts);
        let u_prev = smooth_previous_force(friction, k.v, k.a, ts);
        let x = map.features(&w, u_prev, ts);
        for (i, c) in columns.iter_mut().enumerate() {
            c.push(x[i]);
        }
        target.push(friction.force(&w, u_prev));
    }
    Dataset {
        map,
        columns,
        target,
    }
}

/// The compliance residuals of a network on a [`ComplianceSet`].
#[derive(Debug, Clone, Copy)]
pub struct ComplianceResiduals<'a> {
    /// The network (kind, normalization; `params` ignored).
    pub net: &'a Network,
    /// The points.
    pub set: &'a ComplianceSet,
}

impl ComplianceResiduals<'_> {
    fn row(b: &Normalized, t: usize) -> Vec<f64> {
        b.columns.iter().map(|c| c[t]).collect()
    }
}

impl ExtraResiduals for ComplianceResiduals<'_> {
    fn len(&self) -> usize {
        self.set.len()
    }

    fn residuals(&self, p: &[f64]) -> DVector<f64> {
        let mut e = Vec::with_capacity(self.len());
        for (b, w) in &self.set.blocks {
            let s = w.sqrt();
            e.extend(
                (0..b.len()).map(|t| s * (self.net.output_with(p, &Self::row(b, t)) - b.target[t])),
            );
        }
        DVector::from_vec(e)
    }

    fn residuals_and_jacobian(&self, p: &[f64]) -> (DVector<f64>, DMatrix<f64>) {
        let np = self.net.layout().len();
        let mut j = DMatrix::zeros(self.len(), np);
        let mut g = vec![0.0; np];
        let mut row = 0;
        for (b, w) in &self.set.blocks {
            let s = w.sqrt();
            for t in 0..b.len() {
                self.net.output_and_gradient(p, &Self::row(b, t), &mut g);
                for k in 0..np {
                    j[(row, k)] = s * g[k];
                }
                row += 1;
            }
        }
        (self.residuals(p), j)
    }

    fn sum_of_squares(&self, p: &[f64]) -> f64 {
        sum_of_squares(self.net, p, self.set)
    }

    /// The blocks' sums from the block kernels (as the data's), each times its weight.
    fn normal_equations(&self, p: &[f64]) -> NormalEquations {
        let np = self.net.layout().len();
        let mut ne = NormalEquations {
            jtj: DMatrix::zeros(np, np),
            jtr: DVector::zeros(np),
            sse: 0.0,
        };
        for (b, w) in &self.set.blocks {
            let part: NormalEquations =
                kernel::normal_equations(self.net, p, &b.columns, &b.target).into();
            ne.jtj += part.jtj * *w;
            ne.jtr += part.jtr * *w;
            ne.sse += part.sse * w;
        }
        ne
    }
}

/// The weighted sum of squares of the compliance residuals (for reports: the penalty
/// without the data term), from the block kernels.
pub fn sum_of_squares(net: &Network, p: &[f64], set: &ComplianceSet) -> f64 {
    set.blocks
        .iter()
        .map(|(b, w)| w * kernel::sum_of_squares(net, p, &b.columns, &b.target))
        .sum()
}
