//! Regularized training of PGNN-II, beyond the paper (Bolderman et al. 2022, Kon et al. 2022): what to
//! regularize with, and the L-curve a regularized training reports.
//!
//! Both methods add least-squares residuals to the data residuals, so trainlm applies
//! unchanged:
//! - [`Regularization::Physics`] (Bolderman et al. 2022, [`crate::physics_penalty`]):
//!   physics-layer weights towards the friction compensator's `theta*`, network weights
//!   towards zero, weight `lambda`, and the optimized initialization;
//! - [`Regularization::Orthogonal`] (Kon et al. 2022, [`crate::orthogonal`]): the
//!   network's output in the span of the physics regressor penalized with weight `beta`.
//!
//! Both split PGNN-II the same way ([`crate::decomposition`]): the physics part is
//! `theta' x` in physical units (the eight physics-guided inputs, no intercept), the
//! network part everything else, its output bias included.

use pgnn_models::RegularizationRecord;
use pgnn_network::Kind;
use serde::{Deserialize, Serialize};

/// The default `beta` of [`Regularization::Orthogonal`]: the in-span part of the network's
/// output costs as much as the same mean square of misfit. Any `beta > 0` has the same
/// minimizer in the limit (the physics layer absorbs the in-span part at no cost in data
/// fit), so the weight only sets how fast trainlm gets there; see docs/training.md for the
/// measured effect.
pub const DEFAULT_BETA: f64 = 1.0;

/// The `lambda`s of the L-curve: [`LCURVE_POINTS`] values log-spaced from
/// [`LCURVE_MIN`] to [`LCURVE_MAX`], the range of the authors' toolbox (Bolderman et al. 2022).
pub const LCURVE_MIN: f64 = 1e-5;
/// Largest `lambda` of the L-curve.
pub const LCURVE_MAX: f64 = 10.0;
/// Number of `lambda`s of the L-curve.
pub const LCURVE_POINTS: usize = 20;

/// The weight `lambda` of the physics regularization.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Lambda {
    /// This `lambda` (>= 0).
    Fixed(f64),
    /// The corner (maximum curvature) of the L-curve over [`LCURVE_POINTS`] log-spaced
    /// values from [`LCURVE_MIN`] to [`LCURVE_MAX`].
    Auto,
}

/// How PGNN-II's weights are regularized in training.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Regularization {
    /// None: the paper's training.
    None,
    /// Bolderman et al. 2022: physics-layer weights towards `theta*` (scaled by `Lambda_phy`), network
    /// weights towards zero, weight `lambda`; optimized initialization.
    Physics {
        /// The weight.
        lambda: Lambda,
    },
    /// Kon et al. 2022: the network's output in the span of the physics regressor, weight `beta`.
    Orthogonal {
        /// The weight (>= 0; normalization in [`crate::orthogonal`]).
        beta: f64,
    },
}

/// A regularization that cannot be trained.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RegularizationError {
    /// Only PGNN-II has a physics layer to regularize.
    #[error(
        "--regularization {method} needs the physics layer of PGNN-II (--kind pgnn2), not {kind}"
    )]
    Kind {
        /// `physics` or `orthogonal`.
        method: &'static str,
        /// The kind asked for.
        kind: &'static str,
    },
    /// A weight that is negative or not finite.
    #[error("{name} must be a finite number >= 0, got {value}")]
    Weight {
        /// `lambda` or `beta`.
        name: &'static str,
        /// The value.
        value: f64,
    },
}

impl Regularization {
    /// The method's name (`none`, `physics`, `orthogonal`).
    pub fn name(&self) -> &'static str {
        match self {
            Regularization::None => "none",
            Regularization::Physics { .. } => "physics",
            Regularization::Orthogonal { .. } => "orthogonal",
        }
    }

    /// Checks that `kind` can be trained with this regularization and the weight is usable.
    pub fn validate(&self, kind: Kind) -> Result<(), RegularizationError> {
        let weight = match *self {
            Regularization::None => return Ok(()),
            Regularization::Physics {
                lambda: Lambda::Fixed(x),
            } => Some(("lambda", x)),
            Regularization::Physics {
                lambda: Lambda::Auto,
            } => None,
            Regularization::Orthogonal { beta } => Some(("beta", beta)),
        };
        if !kind.has_physics_layer() {
            return Err(RegularizationError::Kind {
                method: self.name(),
                kind: kind.name(),
            });
        }
        match weight {
            Some((name, value)) if !(value >= 0.0 && value.is_finite()) => {
                Err(RegularizationError::Weight { name, value })
            }
            _ => Ok(()),
        }
    }

    /// What the model file records; `chosen` is the `lambda` the L-curve chose (for
    /// [`Lambda::Auto`]).
    pub fn record(&self, chosen: Option<f64>) -> Option<RegularizationRecord> {
        match *self {
            Regularization::None => None,
            Regularization::Physics {
                lambda: Lambda::Fixed(lambda),
            } => Some(RegularizationRecord::Physics {
                lambda,
                l_curve: false,
            }),
            Regularization::Physics {
                lambda: Lambda::Auto,
            } => Some(RegularizationRecord::Physics {
                lambda: chosen.unwrap_or(f64::NAN),
                l_curve: true,
            }),
            Regularization::Orthogonal { beta } => Some(RegularizationRecord::Orthogonal { beta }),
        }
    }
}

/// The L-curve of a training with [`Lambda::Auto`]: one training per `lambda`, each started
/// from the previous one's weights, and the corner chosen.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LCurve {
    /// The points, by increasing `lambda`.
    pub points: Vec<LCurvePoint>,
    /// Index of the chosen point (maximum curvature of `(ln data_fit, ln penalty)`).
    pub chosen: usize,
}

impl LCurve {
    /// The chosen `lambda`.
    pub fn lambda(&self) -> f64 {
        self.points[self.chosen].lambda
    }

    /// The curve as CSV: `lambda,data_fit,penalty,chosen` (chosen 1 on the corner).
    pub fn to_csv(&self) -> String {
        let mut s = String::from("lambda,data_fit,penalty,chosen\n");
        for (i, p) in self.points.iter().enumerate() {
            s += &format!(
                "{:e},{:e},{:e},{}\n",
                p.lambda,
                p.data_fit,
                p.penalty,
                u8::from(i == self.chosen)
            );
        }
        s
    }
}

/// One point of the L-curve.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LCurvePoint {
    /// The weight.
    pub lambda: f64,
    /// Training MSE of the data alone [N^2].
    pub data_fit: f64,
    /// The regularization term without its weight,
    /// `(1/n_phy) ||Lambda_phy (theta_phy - theta*)||^2 + (1/n_NN) ||theta_NN||^2` [N^2]
    /// ([`crate::physics_penalty`]).
    pub penalty: f64,
}
