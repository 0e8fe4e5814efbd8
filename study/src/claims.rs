//! The paper's claims, checked on a study's results. "PGNN-I" and "PGNN-II" are taken as
//! the paper takes them: n = 2 hidden neurons ("n = 2 yields better tracking
//! performance") with the activation chosen by tracking performance on the nominal
//! reference ("activation functions are chosen based on their resulting tracking
//! performance"); likewise NNARX. A stricter reading, the best nominal configuration of
//! each kind over both sizes, is checked beside it and reported, not asserted.

use serde::Serialize;

use crate::results::StudyResults;
use crate::tables::PRESETS;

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

/// The configuration named `prefix...` with the best nominal MAE.
fn best_with_prefix(r: &StudyResults, prefix: &str) -> Option<String> {
    r.mae_um
        .iter()
        .filter(|(n, _)| n.starts_with(prefix))
        .min_by(|a, b| a.1.nominal.total_cmp(&b.1.nominal))
        .map(|(n, _)| n.clone())
}

/// The paper's "PGNN-I" etc.: n = 2, activation with the best nominal MAE.
pub fn best_of(r: &StudyResults, kind: &str) -> Option<String> {
    best_with_prefix(r, &format!("{kind}-n2-"))
}

/// The best nominal configuration of `kind` over both sizes.
pub fn best_of_any_size(r: &StudyResults, kind: &str) -> Option<String> {
    best_with_prefix(r, &format!("{kind}-"))
}

/// Checks the four claims of the issue on `r`, with the paper's reading of "PGNN-I",
/// "PGNN-II" and "NNARX".
pub fn check(r: &StudyResults) -> Vec<Claim> {
    check_kinds(r, "pgnn1", "pgnn2")
}

/// The same claims with the configurations named `<pgnn1>-n2-*` and `<pgnn2>-n2-*` as
/// "PGNN-I" and "PGNN-II" (`pgnn1x`, `pgnn2x` for the x rows).
pub fn check_kinds(r: &StudyResults, pgnn1: &str, pgnn2: &str) -> Vec<Claim> {
    match (best_of(r, pgnn1), best_of(r, pgnn2), best_of(r, "nnarx")) {
        (Some(p1), Some(p2), Some(nnarx)) => check_with(r, &p1, &p2, &nnarx),
        _ => Vec::new(),
    }
}

/// The same claims with the best configuration of each kind over both sizes.
pub fn check_any_size(r: &StudyResults) -> Vec<Claim> {
    match (
        best_of_any_size(r, "pgnn1"),
        best_of_any_size(r, "pgnn2"),
        best_of_any_size(r, "nnarx"),
    ) {
        (Some(p1), Some(p2), Some(nnarx)) => check_with(r, &p1, &p2, &nnarx),
        _ => Vec::new(),
    }
}

fn check_with(r: &StudyResults, p1: &str, p2: &str, nnarx: &str) -> Vec<Claim> {
    let (p1, p2, nnarx) = (p1.to_owned(), p2.to_owned(), nnarx.to_owned());
    let mut out = Vec::new();
    let mae = |n: &str, p: &str| r.mae_um[n].get(p);
    let mass = mae("mass", "nominal");
    out.push(Claim {
        statement: "Both PGNNs reach MAE < 10 um on the nominal reference".into(),
        holds: mae(&p1, "nominal") < 10.0 && mae(&p2, "nominal") < 10.0,
        detail: format!(
            "{p1}: {:.3} um, {p2}: {:.3} um",
            mae(&p1, "nominal"),
            mae(&p2, "nominal")
        ),
    });
    out.push(Claim {
        statement:
            "Both PGNNs track at least 20x better than mass-acceleration feedforward (nominal)"
                .into(),
        holds: mass / mae(&p1, "nominal") >= 20.0 && mass / mae(&p2, "nominal") >= 20.0,
        detail: format!(
            "mass {mass:.3} um: {:.1}x ({p1}), {:.1}x ({p2})",
            mass / mae(&p1, "nominal"),
            mass / mae(&p2, "nominal")
        ),
    });
    let beats: Vec<String> = PRESETS
        .iter()
        .map(|p| {
            format!(
                "{p}: friction {:.3}, {p1} {:.3}, {p2} {:.3}",
                mae("friction", p),
                mae(&p1, p),
                mae(&p2, p)
            )
        })
        .collect();
    out.push(Claim {
        statement:
            "Both PGNNs beat the friction compensator on the nominal, fast and slow references"
                .into(),
        holds: PRESETS
            .iter()
            .all(|p| mae(&p1, p) < mae("friction", p) && mae(&p2, p) < mae("friction", p)),
        detail: beats.join("; "),
    });
    out.push(Claim {
        statement: "NNARX is clearly worse than the PGNNs (every reference)".into(),
        holds: PRESETS
            .iter()
            .all(|p| mae(&nnarx, p) > 2.0 * mae(&p1, p).max(mae(&p2, p))),
        detail: PRESETS
            .iter()
            .map(|p| format!("{p}: {nnarx} {:.3} um", mae(&nnarx, p)))
            .collect::<Vec<_>>()
            .join("; "),
    });
    out
}
