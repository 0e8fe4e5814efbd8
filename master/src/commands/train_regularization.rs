//! `pgnn train`'s regularization options (docs/training.md, "Regularized and
//! orthogonal-projection PGNN-II"): `--regularization
//! physics [--lambda X | --lambda auto] [--lcurve FILE.csv]` and `--regularization
//! orthogonal [--beta X]`, for PGNN-II; and what the command prints about them.

use std::path::PathBuf;

use pgnn_network::{Kind, Network};
use pgnn_training::lcurve::curvature;
use pgnn_training::regularization::DEFAULT_BETA;
use pgnn_training::{LCurve, Lambda, Regularization};

/// The regularization options of `pgnn train`.
#[derive(Debug, clap::Args)]
pub struct RegularizationArgs {
    /// PGNN-II only: none (the paper's training), physics (weights towards the friction
    /// compensator's, network weights towards zero) or orthogonal (the network's
    /// output kept out of the physics regressor's span).
    #[arg(long, default_value = "none")]
    pub regularization: String,
    /// With `--regularization physics`: the weight lambda (a number >= 0) or `auto`, the
    /// corner of an L-curve over 20 values from 1e-5 to 10 (default auto).
    #[arg(long, allow_negative_numbers = true)]
    pub lambda: Option<String>,
    /// With `--regularization orthogonal`: the weight beta (a number >= 0, default 1).
    #[arg(long, allow_negative_numbers = true)]
    pub beta: Option<f64>,
    /// With `--lambda auto`: write the L-curve to this CSV file
    /// (`lambda,data_fit,penalty,chosen`).
    #[arg(long)]
    pub lcurve: Option<PathBuf>,
}

impl RegularizationArgs {
    /// The regularization asked for, checked against `kind`.
    pub fn regularization(&self, kind: Kind) -> Result<Regularization, String> {
        let r = match self.regularization.as_str() {
            "none" => Regularization::None,
            "physics" => Regularization::Physics {
                lambda: match self.lambda.as_deref() {
                    None | Some("auto") => Lambda::Auto,
                    Some(x) => Lambda::Fixed(x.parse().map_err(|_| {
                        format!("invalid --lambda `{x}`: expected a number >= 0 or `auto`")
                    })?),
                },
            },
            "orthogonal" => Regularization::Orthogonal {
                beta: self.beta.unwrap_or(DEFAULT_BETA),
            },
            other => {
                return Err(format!(
                    "unknown --regularization `{other}`; expected none, physics or orthogonal"
                ));
            }
        };
        let physics = matches!(r, Regularization::Physics { .. });
        if self.lambda.is_some() && !physics {
            return Err("--lambda needs --regularization physics".into());
        }
        if self.beta.is_some() && !matches!(r, Regularization::Orthogonal { .. }) {
            return Err("--beta needs --regularization orthogonal".into());
        }
        let auto = matches!(
            r,
            Regularization::Physics {
                lambda: Lambda::Auto
            }
        );
        if self.lcurve.is_some() && !auto {
            return Err("--lcurve needs --regularization physics with --lambda auto".into());
        }
        r.validate(kind).map_err(|e| e.to_string())?;
        Ok(r)
    }
}

/// What the summary says about the regularization: the method and weight, the L-curve.
pub fn describe(regularization: &Regularization, lcurve: Option<&LCurve>) -> String {
    let mut s = match *regularization {
        Regularization::None => return String::new(),
        Regularization::Physics {
            lambda: Lambda::Fixed(x),
        } => format!("regularization: physics, lambda {x:e}\n"),
        Regularization::Physics {
            lambda: Lambda::Auto,
        } => "regularization: physics, lambda from the L-curve\n".to_string(),
        Regularization::Orthogonal { beta } => {
            format!("regularization: orthogonal, beta {beta:e}\n")
        }
    };
    if let Some(c) = lcurve {
        let kappa = curvature(&c.points);
        s += "  L-curve      lambda  data fit [N^2]      penalty   curvature\n";
        for (i, p) in c.points.iter().enumerate() {
            s += &format!(
                "  {} {:>13.3e}  {:>14.6}  {:>11.4e}  {:>10}\n",
                if i == c.chosen { "->" } else { "  " },
                p.lambda,
                p.data_fit,
                p.penalty,
                if kappa[i].is_finite() {
                    format!("{:.3}", kappa[i])
                } else {
                    "-".into()
                }
            );
        }
        s += &format!(
            "  chosen lambda {:e} (maximum curvature); the restarts were trained with it\n",
            c.lambda()
        );
    }
    s
}

/// The physics layer of a PGNN-II in physical units, one weight per input.
pub fn physics_layer(net: &Network) -> Option<String> {
    let w = net.physical_weights()?;
    let names = net.kind.feature_map().names();
    let parts: Vec<String> = names
        .iter()
        .zip(&w)
        .map(|(n, x)| format!("{n} {x:.6}"))
        .collect();
    Some(format!(
        "physics layer (physical units): {}\n",
        parts.join(", ")
    ))
}
