//! Parameter drift of PGNN-II: the physics layer starts at the
//! least-squares friction compensator and is trained together with the network, so its
//! mass and friction weights may drift from physical values. Our plant's true values are
//! known (Table I), which no real motor offers: this table puts each PGNN-II's `m, fv, fc`
//! beside them and beside least squares, with relative errors.
//!
//! Eq. (9) has `fv` on both `dr(t)` and `dr(t-1)` and `fc` on both signs; PGNN-II trains
//! the two weights separately, so the table shows their mean as the model's `fv` (`fc`)
//! and both weights beside it, and the weight on `u(t-1)` (-1 in eq. (9)), without which
//! the others are not comparable to physical values. Only the mean is a friction
//! estimate: `dr(t)` and `dr(t-1)` are nearly collinear (their difference is about `Ts`
//! times the acceleration), so training can put large opposite weights on them, whose
//! difference acts as a small extra mass.

use pgnn_models::FeedforwardModel;
use pgnn_network::PhysicsParameters;
use pgnn_physics::feedforward::FrictionCompensator;
use pgnn_physics::params::PlantParams;
use serde::Serialize;

use crate::models::{NamedModel, label};

/// Mass and friction in physical units.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MassFriction {
    /// Mass \[kg\].
    pub m: f64,
    /// Viscous friction [N/(m/s)].
    pub fv: f64,
    /// Coulomb friction \[N\].
    pub fc: f64,
}

impl MassFriction {
    /// `(self - reference) / reference` per parameter.
    fn relative_to(&self, reference: &MassFriction) -> MassFriction {
        let rel = |a: f64, b: f64| (a - b) / b;
        MassFriction {
            m: rel(self.m, reference.m),
            fv: rel(self.fv, reference.fv),
            fc: rel(self.fc, reference.fc),
        }
    }
}

/// One row: the truth, least squares, or a model.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DriftRow {
    /// `true`, `least_squares`, or the model's name (`pgnn2-n2-tanh`).
    pub name: String,
    /// `m`, and `fv`, `fc` (a model's: the mean of its two weights).
    pub estimate: MassFriction,
    /// Relative errors of [`Self::estimate`] against [`Drift::reference`].
    pub relative_error: MassFriction,
    /// A model's whole physics layer (`None` for the truth and least squares).
    pub physics: Option<PhysicsParameters>,
}

/// The drift table's rows.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Drift {
    /// What the relative errors are taken against: `true` (Table I) when the plant's
    /// parameters are known, else `least_squares`.
    pub reference: &'static str,
    /// The truth (if known), least squares, then each PGNN-II model in the order given.
    pub rows: Vec<DriftRow>,
}

/// The drift of every PGNN-II among `models` (other kinds are skipped); `truth` is the
/// plant's parameters when known (the study's own plant), `least_squares` the friction
/// compensator identified on the same training data.
pub fn drift(
    models: &[NamedModel],
    truth: Option<&PlantParams>,
    least_squares: &FrictionCompensator,
) -> Drift {
    let ls = MassFriction {
        m: least_squares.m,
        fv: least_squares.fv,
        fc: least_squares.fc,
    };
    let true_values = truth.map(|p| MassFriction {
        m: p.mass,
        fv: p.friction.fv,
        fc: p.friction.fc,
    });
    let reference = true_values.unwrap_or(ls);
    let row = |name: &str, estimate: MassFriction, physics| DriftRow {
        name: name.into(),
        estimate,
        relative_error: estimate.relative_to(&reference),
        physics,
    };
    let mut rows = Vec::new();
    if let Some(t) = true_values {
        rows.push(row("true", t, None));
    }
    rows.push(row("least_squares", ls, None));
    for named in models {
        let FeedforwardModel::Pgnn2(m) = &named.model else {
            continue;
        };
        let Some(p) = m.network.physics_parameters() else {
            continue;
        };
        let estimate = MassFriction {
            m: p.m,
            fv: p.fv_mean(),
            fc: p.fc_mean(),
        };
        rows.push(row(&named.name, estimate, Some(p)));
    }
    Drift {
        reference: if truth.is_some() {
            "true"
        } else {
            "least_squares"
        },
        rows,
    }
}

impl Drift {
    /// The table as Markdown: per row `m`, `fv`, `fc` with the relative error against the
    /// reference in parentheses, and for a model its two friction weights and its weight
    /// on `u(t-1)`.
    pub fn markdown(&self) -> String {
        let against = match self.reference {
            "true" => "the true values (Table I)",
            _ => "least squares (the plant's true values are not known)",
        };
        let mut s = format!(
            "Relative errors against {against}; a PGNN-II's fv and fc are the means of its weights \
             on dr(t), dr(t-1) and on sign(dr(t)), sign(dr(t-1)), shown beside.\n\n\
             | model | m [kg] | fv [N/(m/s)] | fc [N] | fv on dr(t) / dr(t-1) | fc on sign dr(t) / sign dr(t-1) | weight on u(t-1) |\n\
             |---|---:|---:|---:|---:|---:|---:|\n"
        );
        for r in &self.rows {
            let is_reference = r.name == self.reference;
            let cell = |x: f64, rel: f64, digits: usize| {
                if is_reference {
                    format!("{x:.digits$}")
                } else {
                    format!("{x:.digits$} ({:+.2} %)", 100.0 * rel)
                }
            };
            let (e, rel) = (&r.estimate, &r.relative_error);
            let (pair_v, pair_c, u_prev) = match &r.physics {
                Some(p) => (
                    format!("{:.3} / {:.3}", p.fv, p.fv_prev),
                    format!("{:.4} / {:.4}", p.fc, p.fc_prev),
                    format!("{:.5}", p.u_prev),
                ),
                None => ("-".into(), "-".into(), "-1".into()),
            };
            let name = match r.name.as_str() {
                "true" => "true (Table I)".to_owned(),
                "least_squares" => "least squares (friction compensator)".to_owned(),
                other => label(other),
            };
            s += &format!(
                "| {name} | {} | {} | {} | {pair_v} | {pair_c} | {u_prev} |\n",
                cell(e.m, rel.m, 4),
                cell(e.fv, rel.fv, 3),
                cell(e.fc, rel.fc, 4),
            );
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use pgnn_models::{LearnedModel, TrainingRecord};
    use pgnn_network::{Activation, Kind, Network};
    use pgnn_physics::params::TS;

    /// A PGNN-II whose physics layer is `w` in physical units.
    fn pgnn2(w: [f64; 8]) -> FeedforwardModel {
        let l = Kind::Pgnn2.layout(1);
        let mut params = vec![0.0; l.len()];
        for (i, wi) in w.iter().enumerate() {
            params[l.wp(i)] = *wi;
        }
        let network = Network::unnormalized(Kind::Pgnn2, Activation::Relu, 1, TS, params);
        FeedforwardModel::learned(LearnedModel::new(network, TrainingRecord::set_by_hand()))
    }

    fn named(name: &str, model: FeedforwardModel) -> NamedModel {
        NamedModel {
            name: name.into(),
            model,
        }
    }

    fn ls() -> FrictionCompensator {
        FrictionCompensator {
            m: 20.0,
            fv: 40.0,
            fc: 8.0,
            ts: TS,
        }
    }

    #[test]
    fn rows_hold_the_truth_least_squares_and_each_pgnn2_with_relative_errors() {
        let models = [
            named(
                "pgnn2-n2-tanh",
                pgnn2([21.0, -0.9, 0.0, 0.0, 30.0, 50.0, 7.0, 11.0]),
            ),
            // Not a PGNN-II: skipped.
            named("friction", FeedforwardModel::Friction(ls())),
        ];
        let truth = PlantParams::table_i();
        let d = drift(&models, Some(&truth), &ls());
        assert_eq!(d.reference, "true");
        let names: Vec<&str> = d.rows.iter().map(|r| r.name.as_str()).collect();
        assert_eq!(names, ["true", "least_squares", "pgnn2-n2-tanh"]);
        assert_eq!(
            d.rows[0].estimate,
            MassFriction {
                m: 19.96,
                fv: 41.22,
                fc: 8.72
            }
        );
        assert_eq!(d.rows[0].relative_error.m, 0.0);
        assert!((d.rows[1].relative_error.fc - (8.0 - 8.72) / 8.72).abs() < 1e-15);
        let p = &d.rows[2];
        // fv and fc: the means of the two weights.
        assert!((p.estimate.m - 21.0).abs() < 1e-12);
        assert!((p.estimate.fv - 40.0).abs() < 1e-12);
        assert!((p.estimate.fc - 9.0).abs() < 1e-12);
        assert!((p.relative_error.m - (21.0 - 19.96) / 19.96).abs() < 1e-12);
        assert!((p.relative_error.fv - (40.0 - 41.22) / 41.22).abs() < 1e-12);
        let phys = p.physics.unwrap();
        assert!((phys.u_prev + 0.9).abs() < 1e-12 && (phys.fv_prev - 50.0).abs() < 1e-12);

        let md = d.markdown();
        assert!(md.contains("against the true values (Table I)"), "{md}");
        assert!(
            md.contains("| true (Table I) | 19.9600 | 41.220 | 8.7200 | - | - | -1 |"),
            "{md}"
        );
        assert!(
            md.contains("| least squares (friction compensator) | 20.0000 (+0.20 %) | 40.000 (-2.96 %) | 8.0000 (-8.26 %) |"),
            "{md}"
        );
        assert!(
            md.contains("| PGNN-II n2 tanh | 21.0000 (+5.21 %) | 40.000 (-2.96 %) | 9.0000 (+3.21 %) | 30.000 / 50.000 | 7.0000 / 11.0000 | -0.90000 |"),
            "{md}"
        );
    }

    #[test]
    fn without_the_truth_errors_are_against_least_squares() {
        let models = [named(
            "pgnn2-n4-relu",
            pgnn2([22.0, -1.0, 0.0, 0.0, 44.0, 44.0, 6.0, 6.0]),
        )];
        let d = drift(&models, None, &ls());
        assert_eq!(d.reference, "least_squares");
        assert_eq!(d.rows.len(), 2);
        assert_eq!(d.rows[0].relative_error.fv, 0.0);
        let r = &d.rows[1].relative_error;
        assert!((r.m - 0.1).abs() < 1e-12 && (r.fv - 0.1).abs() < 1e-12);
        assert!((r.fc + 0.25).abs() < 1e-12);
        let md = d.markdown();
        assert!(md.contains("against least squares"), "{md}");
        assert!(
            md.contains("| least squares (friction compensator) | 20.0000 | 40.000 | 8.0000 |"),
            "{md}"
        );
        assert!(
            md.contains("| 22.0000 (+10.00 %) | 44.000 (+10.00 %) | 6.0000 (-25.00 %) |"),
            "{md}"
        );
    }
}
