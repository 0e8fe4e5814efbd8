//! The paper's claims, checked on a study's results. "PGNN-I" and "PGNN-II" are the
//! configuration of each kind with the best nominal tracking, as the paper chose its
//! activation functions by tracking performance; likewise for NNARX.

use serde::Serialize;

use super::results::StudyResults;
use super::tables::PRESETS;

/// One claim and whether it holds.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Claim {
    /// The claim as the paper makes it.
    pub statement: String,
    /// Whether the reproduction confirms it.
    pub holds: bool,
    /// The numbers behind the verdict.
    pub detail: String,
}

/// The configuration of `kind` with the best nominal MAE.
pub fn best_of(r: &StudyResults, kind: &str) -> Option<String> {
    r.mae_um
        .iter()
        .filter(|(n, _)| n.starts_with(&format!("{kind}-")))
        .min_by(|a, b| a.1.nominal.total_cmp(&b.1.nominal))
        .map(|(n, _)| n.clone())
}

/// Checks the four claims of the issue on `r`.
pub fn check(r: &StudyResults) -> Vec<Claim> {
    let mut out = Vec::new();
    let (Some(p1), Some(p2), Some(nnarx)) = (best_of(r, "pgnn1"), best_of(r, "pgnn2"), best_of(r, "nnarx")) else {
        return out;
    };
    let mae = |n: &str, p: &str| r.mae_um[n].get(p);
    let mass = mae("mass", "nominal");
    out.push(Claim {
        statement: "Both PGNNs reach MAE < 10 um on the nominal reference".into(),
        holds: mae(&p1, "nominal") < 10.0 && mae(&p2, "nominal") < 10.0,
        detail: format!("{p1}: {:.3} um, {p2}: {:.3} um", mae(&p1, "nominal"), mae(&p2, "nominal")),
    });
    out.push(Claim {
        statement: "Both PGNNs track at least 20x better than mass-acceleration feedforward (nominal)".into(),
        holds: mass / mae(&p1, "nominal") >= 20.0 && mass / mae(&p2, "nominal") >= 20.0,
        detail: format!("mass {mass:.3} um: {:.1}x ({p1}), {:.1}x ({p2})", mass / mae(&p1, "nominal"), mass / mae(&p2, "nominal")),
    });
    let beats: Vec<String> = PRESETS
        .iter()
        .map(|p| format!("{p}: friction {:.3}, {p1} {:.3}, {p2} {:.3}", mae("friction", p), mae(&p1, p), mae(&p2, p)))
        .collect();
    out.push(Claim {
        statement: "Both PGNNs beat the friction compensator on the nominal, fast and slow references".into(),
        holds: PRESETS.iter().all(|p| mae(&p1, p) < mae("friction", p) && mae(&p2, p) < mae("friction", p)),
        detail: beats.join("; "),
    });
    out.push(Claim {
        statement: "NNARX is clearly worse than the PGNNs (every reference)".into(),
        holds: PRESETS.iter().all(|p| mae(&nnarx, p) > 2.0 * mae(&p1, p).max(mae(&p2, p))),
        detail: PRESETS.iter().map(|p| format!("{p}: {nnarx} {:.3} um", mae(&nnarx, p))).collect::<Vec<_>>().join("; "),
    });
    out
}
