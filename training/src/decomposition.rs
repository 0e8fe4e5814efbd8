//! PGNN-II split into its physics part and its network part, in the normalized coordinates
//! it is trained in (SPEC 6a/6b: `u_hat = NN(x; theta_NN) + theta_phy' x_phy`).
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

    /// The hidden layer's contribution `sum_j W2_j h_j` at normalized input `xn`, and its
    /// gradient with respect to `W1`, `b1`, `W2` into `grad[hidden_indices()]` (the other
    /// entries untouched).
    #[inline]
    pub fn hidden_output(
        &self,
        net: &Network,
        p: &[f64],
        xn: &[f64],
        grad: Option<&mut [f64]>,
    ) -> f64 {
        let l = self.layout;
        let mut out = 0.0;
        match grad {
            None => {
                for j in 0..l.hidden {
                    let z = hidden_input(&l, p, xn, j);
                    out += p[l.w2(j)] * net.activation.eval(z).0;
                }
            }
            Some(g) => {
                for j in 0..l.hidden {
                    let z = hidden_input(&l, p, xn, j);
                    let (h, dh) = net.activation.eval(z);
                    let w2 = p[l.w2(j)];
                    out += w2 * h;
                    let a = w2 * dh;
                    for i in 0..l.inputs {
                        g[l.w1(j, i)] = a * xn[i];
                    }
                    g[l.b1(j)] = a;
                    g[l.w2(j)] = h;
                }
            }
        }
        out
    }

    /// The physics regressor `x_i / g_i = xn_i + c_i / g_i` of sample `t` (its span is that
    /// of the raw inputs).
    pub fn regressor(&self, data: &Normalized, t: usize, row: &mut [f64]) {
        for (i, r) in row.iter_mut().enumerate() {
            *r = data.columns[i][t] + self.input_offset[i];
        }
    }
}

#[inline]
fn hidden_input(l: &Layout, p: &[f64], xn: &[f64], j: usize) -> f64 {
    let mut z = p[l.b1(j)];
    for i in 0..l.inputs {
        z += p[l.w1(j, i)] * xn[i];
    }
    z
}
