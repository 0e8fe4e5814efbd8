//! PGNN-II split into its physics part and its network part, in the normalized coordinates
//! it is trained in (Bolderman et al. 2022, Kon et al. 2022: `u_hat = NN(x; theta_NN) + theta_phy' x_phy`).
//!
//! The network computes `un = W2 h + b2 + Wp xn` with `xn_i = (x_i - c_i)/g_i` and
//! `u = g_u un + c_u`. Written in physical units this is
//! `u = g_u (W2 h + b_NN) + theta' x` with `theta_i = g_u Wp_i / g_i` (the physics layer,
//! [`Network::physical_weights`]) and the network's own output bias
//! `b_NN = b2 - sum_i Wp_i c_i / g_i + c_u / g_u`. So the output bias `b2` is split: the
//! part the physics layer's normalization offset needs belongs to the physics, the rest,
//! `b_NN`, is the network's (it is zero at the friction-compensator start of
//! [`Network::normalized_linear`]). The physics part is `theta' x`, linear in the eight
//! physics-guided inputs with no intercept, exactly the friction compensator's form; the
//! regressor it spans is that of the raw inputs `x`, i.e. of `x_i / g_i = xn_i + c_i / g_i`.

use pgnn_network::{Layout, Network};

use crate::dataset::Normalized;

/// Where the physics and the network parameters of a PGNN-II layout are, and the
/// coefficients of the network's output bias `b_NN` (linear in `b2` and `Wp`).
#[derive(Debug, Clone, PartialEq)]
pub struct Decomposition {
    /// The layout.
    pub layout: Layout,
    /// `c_i / g_i` of each input: `b_NN = b2 - sum_i Wp_i offset_i + c_u / g_u`.
    pub input_offset: Vec<f64>,
    /// `c_u / g_u`.
    pub output_offset: f64,
}

impl Decomposition {
    /// The split of `net` (PGNN-II; its normalization is used, its `params` ignored).
    ///
    /// # Panics
    /// If `net` has no physics layer.
    pub fn new(net: &Network) -> Self {
        let layout = net.layout();
        assert!(layout.linear, "only PGNN-II has a physics layer");
        Self {
            layout,
            input_offset: (0..layout.inputs)
                .map(|i| net.input_norm.center(i) / net.input_norm.gain(i))
                .collect(),
            output_offset: net.output_norm.center(0) / net.output_norm.gain(0),
        }
    }

    /// Number of physics parameters `n_phy` (the physics layer's weights).
    pub fn n_phy(&self) -> usize {
        self.layout.inputs
    }

    /// Number of network parameters `n_NN`: `W1`, `b1`, `W2` and the bias `b_NN`.
    pub fn n_nn(&self) -> usize {
        self.layout.len() - self.layout.inputs
    }

    /// Indices of the hidden layer's and output weights `W1`, `b1`, `W2` (everything
    /// before the physics layer in [`Layout`] order).
    pub fn hidden_indices(&self) -> std::ops::Range<usize> {
        0..self.layout.wp(0)
    }

    /// The network's output bias `b_NN` at `p`.
    pub fn network_bias(&self, p: &[f64]) -> f64 {
        let l = self.layout;
        let shift: f64 = (0..l.inputs)
            .map(|i| p[l.wp(i)] * self.input_offset[i])
            .sum();
        p[l.b2()] - shift + self.output_offset
    }

    /// `d b_NN / dp` (constant: 1 on `b2`, `-c_i/g_i` on `Wp_i`, 0 elsewhere), into `grad`.
    pub fn network_bias_gradient(&self, grad: &mut [f64]) {
        let l = self.layout;
        grad.fill(0.0);
        for i in 0..l.inputs {
            grad[l.wp(i)] = -self.input_offset[i];
        }
        grad[l.b2()] = 1.0;
    }

    /// The hidden layer's contribution `sum_j W2_j h_j` at normalized input `xn` (the
    /// network's output less `b2 + Wp xn`); with `grad`, the network's gradient into it
    /// (`layout().len()` long), of which the entries of [`Self::hidden_indices`] are this
    /// contribution's.
    #[inline]
    pub fn hidden_output(
        &self,
        net: &Network,
        p: &[f64],
        xn: &[f64],
        grad: Option<&mut [f64]>,
    ) -> f64 {
        let l = self.layout;
        let out = match grad {
            None => net.output_with(p, xn),
            Some(g) => net.output_and_gradient(p, xn, g),
        };
        let linear: f64 = (0..l.inputs).map(|i| p[l.wp(i)] * xn[i]).sum();
        out - p[l.b2()] - linear
    }

    /// The physics regressor `x_i / g_i = xn_i + c_i / g_i` of sample `t` (its span is that
    /// of the raw inputs).
    pub fn regressor(&self, data: &Normalized, t: usize, row: &mut [f64]) {
        for (i, r) in row.iter_mut().enumerate() {
            *r = data.columns[i][t] + self.input_offset[i];
        }
    }
}
