//! The network: normalized inputs `xn`, hidden layer `h = f(W1 xn + b1)`, output
//! `un = W2 h + b2` (+ `Wp xn` for PGNN-II, eq. (16) with `T(x1) = x1`),
//! denormalized to a force.

use pgnn_physics::feedforward::{InverseModel, Window};
use serde::{Deserialize, Serialize};

use crate::activation::Activation;
use crate::features::{FeatureMap, Features, MAX_FEATURES};
use crate::layout::Layout;
use crate::normalization::MinMax;

/// The three learned feedforwards of the paper.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Kind {
    /// Black-box NNARX, eq. (10).
    Nnarx,
    /// Physics-guided inputs, eq. (15).
    Pgnn1,
    /// Physics-guided inputs plus the parallel physics layer, eq. (16).
    Pgnn2,
}

impl Kind {
    /// All kinds.
    pub const ALL: [Kind; 3] = [Kind::Nnarx, Kind::Pgnn1, Kind::Pgnn2];

    /// The inputs of this kind.
    pub const fn feature_map(self) -> FeatureMap {
        match self {
            Kind::Nnarx => FeatureMap::Nnarx,
            Kind::Pgnn1 | Kind::Pgnn2 => FeatureMap::PhysicsGuided,
        }
    }

    /// Whether the parallel linear physics layer exists.
    pub const fn has_physics_layer(self) -> bool {
        matches!(self, Kind::Pgnn2)
    }

    /// Lower-case name (`nnarx`, `pgnn1`, `pgnn2`).
    pub fn name(self) -> &'static str {
        match self {
            Kind::Nnarx => "nnarx",
            Kind::Pgnn1 => "pgnn1",
            Kind::Pgnn2 => "pgnn2",
        }
    }

    /// Parses a lower-case name.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|k| k.name() == name)
    }

    /// The layout of a network of this kind with `hidden` neurons.
    pub const fn layout(self, hidden: usize) -> Layout {
        Layout {
            inputs: self.feature_map().dim(),
            hidden,
            linear: self.has_physics_layer(),
        }
    }
}

/// A network that cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum NetworkError {
    /// The parameter vector does not match the layout.
    #[error("{kind} network with {hidden} hidden neurons needs {expected} parameters, got {got}")]
    ParameterCount {
        /// Kind name.
        kind: &'static str,
        /// Hidden neurons.
        hidden: usize,
        /// Expected length.
        expected: usize,
        /// Given length.
        got: usize,
    },
    /// The parameter count of the layout does not fit a `usize`.
    #[error("{kind} network with {hidden} hidden neurons: its parameter count overflows")]
    TooLarge {
        /// Kind name.
        kind: &'static str,
        /// Hidden neurons.
        hidden: usize,
    },
    /// A normalization does not match the inputs or is not finite.
    #[error("invalid {0} normalization (wrong number of channels or non-finite bounds)")]
    Normalization(&'static str),
    /// A weight is NaN or infinite.
    #[error("parameter {0} is not finite")]
    NonFinite(usize),
    /// No hidden neurons.
    #[error("a network needs at least one hidden neuron")]
    NoHidden,
    /// Bad sample time.
    #[error("invalid sample time ts = {0}")]
    SampleTime(f64),
}

/// A trained (or training) network.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Network {
    /// Which network.
    pub kind: Kind,
    /// Hidden activation.
    pub activation: Activation,
    /// Hidden neurons `n`.
    pub hidden: usize,
    /// Input normalization (fitted on the training data).
    pub input_norm: MinMax,
    /// Output normalization (one channel).
    pub output_norm: MinMax,
    /// Sample time the features are computed with \[s\].
    pub ts: f64,
    /// All weights, in [`Layout`] order, in normalized coordinates.
    pub params: Vec<f64>,
}

impl Network {
    /// A network whose weights `params` ([`Layout`] order) are set in physical units
    /// rather than trained: the identity normalization ([`MinMax::identity`]) on every
    /// input and the output.
    pub fn unnormalized(
        kind: Kind,
        activation: Activation,
        hidden: usize,
        ts: f64,
        params: Vec<f64>,
    ) -> Self {
        Self {
            kind,
            activation,
            hidden,
            input_norm: MinMax::identity(kind.feature_map().dim()),
            output_norm: MinMax::identity(1),
            ts,
            params,
        }
    }

    /// Checks sizes, normalizations and that every weight is finite.
    pub fn validate(&self) -> Result<(), NetworkError> {
        if self.hidden == 0 {
            return Err(NetworkError::NoHidden);
        }
        let layout = self.layout();
        let Some(expected) = layout.checked_len() else {
            return Err(NetworkError::TooLarge {
                kind: self.kind.name(),
                hidden: self.hidden,
            });
        };
        if self.params.len() != expected {
            return Err(NetworkError::ParameterCount {
                kind: self.kind.name(),
                hidden: self.hidden,
                expected,
                got: self.params.len(),
            });
        }
        if self.input_norm.dim() != layout.inputs || !self.input_norm.is_valid() {
            return Err(NetworkError::Normalization("input"));
        }
        if self.output_norm.dim() != 1 || !self.output_norm.is_valid() {
            return Err(NetworkError::Normalization("output"));
        }
        if let Some(i) = self.params.iter().position(|p| !p.is_finite()) {
            return Err(NetworkError::NonFinite(i));
        }
        if !(self.ts > 0.0 && self.ts.is_finite()) {
            return Err(NetworkError::SampleTime(self.ts));
        }
        Ok(())
    }

    /// The parameter layout.
    pub fn layout(&self) -> Layout {
        self.kind.layout(self.hidden)
    }

    /// Raw features at `t`.
    #[inline]
    pub fn features(&self, w: &Window, u_prev: f64) -> Features {
        self.kind.feature_map().features(w, u_prev, self.ts)
    }

    /// Normalized features.
    #[inline]
    pub fn normalize(&self, x: &Features) -> Features {
        let mut xn = [0.0; MAX_FEATURES];
        for i in 0..self.input_norm.dim() {
            xn[i] = self.input_norm.apply(i, x[i]);
        }
        xn
    }

    /// Normalized output at normalized input `xn` with weights `p`.
    #[inline]
    pub fn output_with(&self, p: &[f64], xn: &[f64]) -> f64 {
        let l = self.layout();
        let mut out = p[l.b2()];
        for j in 0..l.hidden {
            let mut z = p[l.b1(j)];
            for i in 0..l.inputs {
                z += p[l.w1(j, i)] * xn[i];
            }
            out += p[l.w2(j)] * self.activation.eval(z).0;
        }
        if l.linear {
            for i in 0..l.inputs {
                out += p[l.wp(i)] * xn[i];
            }
        }
        out
    }

    /// Normalized output and its gradient with respect to every weight (into `grad`,
    /// `layout().len()` long), with weights `p`.
    #[inline]
    pub fn output_and_gradient(&self, p: &[f64], xn: &[f64], grad: &mut [f64]) -> f64 {
        let l = self.layout();
        let mut out = p[l.b2()];
        for j in 0..l.hidden {
            let mut z = p[l.b1(j)];
            for i in 0..l.inputs {
                z += p[l.w1(j, i)] * xn[i];
            }
            let (h, dh) = self.activation.eval(z);
            let w2 = p[l.w2(j)];
            out += w2 * h;
            let a = w2 * dh;
            for i in 0..l.inputs {
                grad[l.w1(j, i)] = a * xn[i];
            }
            grad[l.b1(j)] = a;
            grad[l.w2(j)] = h;
        }
        if l.linear {
            for i in 0..l.inputs {
                out += p[l.wp(i)] * xn[i];
                grad[l.wp(i)] = xn[i];
            }
        }
        grad[l.b2()] = 1.0;
        out
    }

    /// The force for raw features `x` \[N\].
    #[inline]
    pub fn force_of(&self, x: &Features) -> f64 {
        let xn = self.normalize(x);
        self.output_norm
            .invert(0, self.output_with(&self.params, &xn))
    }

    /// `du(t)/du(t-1)` at raw features `x`: the gain of the recursion's feedback path
    /// (the physics says -1: the pole at z = -1).
    pub fn u_prev_gain(&self, x: &Features) -> f64 {
        let l = self.layout();
        let k = self.kind.feature_map().u_prev_index();
        let xn = self.normalize(x);
        let mut d = if l.linear { self.params[l.wp(k)] } else { 0.0 };
        for j in 0..l.hidden {
            let mut z = self.params[l.b1(j)];
            for i in 0..l.inputs {
                z += self.params[l.w1(j, i)] * xn[i];
            }
            d += self.params[l.w2(j)] * self.activation.eval(z).1 * self.params[l.w1(j, k)];
        }
        d * self.output_norm.gain(0) / self.input_norm.gain(k)
    }

    /// The physics layer's weights in physical units (PGNN-II): `u = sum_i w_i x_i + ...`.
    pub fn physical_weights(&self) -> Option<Vec<f64>> {
        let l = self.layout();
        l.linear.then(|| {
            (0..l.inputs)
                .map(|i| self.params[l.wp(i)] * self.output_norm.gain(0) / self.input_norm.gain(i))
                .collect()
        })
    }

    /// Normalized weights and output bias that make the physics layer equal `u = sum_i
    /// w_i x_i` in physical units (for initialization from the friction compensator).
    pub fn normalized_linear(&self, w: &[f64]) -> (Vec<f64>, f64) {
        let ru = self.output_norm.gain(0);
        let weights = (0..w.len())
            .map(|i| w[i] * self.input_norm.gain(i) / ru)
            .collect();
        let offset: f64 = (0..w.len()).map(|i| w[i] * self.input_norm.center(i)).sum();
        (weights, (offset - self.output_norm.center(0)) / ru)
    }
}

impl InverseModel for Network {
    #[inline]
    fn force(&self, w: &Window, u_prev: f64) -> f64 {
        self.force_of(&self.features(w, u_prev))
    }
}
