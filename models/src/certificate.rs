//! The stability certificate of a feedforward's recursion (after Bolderman et
//! al. 2023, arXiv 2301.08568): every model runs as `u(t) = g(u(t-1), w(t))` on its own
//! previous output, and a Lipschitz constant `L < 1` of `g` in `u(t-1)` makes that a
//! contraction, hence input-to-state stable.
//!
//! What it says about the paper's form: eq. (7) puts `-u(t-1)` in every physics-based
//! feedforward (it inverts the ZOH zero, a pole at `z = -1`), so mass, friction and ideal
//! have `L = 1` exactly: marginally stable, bounded only because their forcing
//! telescopes. A PGNN-II keeps that weight near -1, so its `L` measures how far training
//! moved it from the margin, and above 1 the network adds gain through `u(t-1)` (what the
//! selection guard sees as an unbounded oscillation). `L >= 1` proves nothing either way.

use pgnn_network::Network;
use serde::{Deserialize, Serialize};

use crate::FeedforwardModel;

/// A model's bound on `|du(t)/du(t-1)|` and whether it certifies the recursion.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Certificate {
    /// The sufficient Lipschitz constant in `u(t-1)`, physical units (N/N).
    pub lipschitz_u_prev: f64,
    /// `lipschitz_u_prev < 1`: the recursion is a contraction.
    pub certified: bool,
}

impl Certificate {
    /// The certificate of a bound `l`.
    pub fn from_bound(l: f64) -> Self {
        Self {
            lipschitz_u_prev: l,
            certified: l < 1.0,
        }
    }

    /// A network's certificate: [`Network::u_prev_lipschitz_bound`] (one hidden layer,
    /// slopes in `[0, 1]`).
    pub fn of_network(network: &Network) -> Self {
        Self::from_bound(network.u_prev_lipschitz_bound())
    }

    /// One line for people: the bound and what it means.
    pub fn describe(&self) -> String {
        let l = self.lipschitz_u_prev;
        if self.certified {
            format!(
                "L = {l:.4} < 1 in u(t-1): the recursion is a contraction, so the feedforward \
                 stays bounded for any bounded reference (input-to-state stable)"
            )
        } else {
            format!(
                "L = {l:.4} >= 1 in u(t-1): not certified; the recursion u(t) = g(u(t-1), r) \
                 is not proven to be a contraction, so a bounded reference may not give a \
                 bounded feedforward (L = 1 is the paper's form, -u(t-1), marginally stable \
                 at best)"
            )
        }
    }

    /// Whether `stored` (read from a file) is this certificate: the same verdict and the
    /// same bound up to a relative 1e-12 (the file writes numbers that read back bit for
    /// bit, so only an edited or foreign file differs).
    pub fn matches(&self, stored: &Certificate) -> bool {
        let (a, b) = (self.lipschitz_u_prev, stored.lipschitz_u_prev);
        self.certified == stored.certified && (a - b).abs() <= 1e-12 * a.abs().max(1.0)
    }
}

impl FeedforwardModel {
    /// The certificate of this model's recursion: no feedforward has none (`L = 0`); mass,
    /// friction and ideal have the paper's `-u(t-1)` (`L = 1`, not certified); a learned
    /// model its network's bound, always recomputed from the weights (never the file's
    /// claim).
    pub fn certificate(&self) -> Certificate {
        match self {
            Self::None => Certificate::from_bound(0.0),
            Self::Mass(_) | Self::Friction(_) | Self::Ideal(_) => Certificate::from_bound(1.0),
            Self::Nnarx(m) | Self::Pgnn1(m) | Self::Pgnn2(m) => Certificate::of_network(&m.network),
        }
    }
}
