//! Robustness over seeds: how each method reads a study's results for the claims, and
//! the counts and spreads over seed pairs, on results whose verdicts are known.

use pgnn_study::results::{PerReference, RuleChoice, SelectionResult, StudyResults};
use pgnn_study::seeds::{ClaimMethod, SeedPair, Spread, render, robustness};
use pgnn_study::training::SelectionRule;

fn per(nominal: f64, fast: f64, slow: f64) -> PerReference {
    PerReference {
        nominal,
        fast,
        slow,
    }
}

/// A study where, with closed-loop selection, every claim holds but the PGNNs' fast
/// reference (`fast` for both PGNNs, friction at 11.9); the validation rule's pgnn1 is
/// worse on nominal; the regularized PGNN-II, if `regularized`, wins on fast.
fn study(fast: f64, regularized: Option<f64>) -> StudyResults {
    let mut r = StudyResults::default();
    let mae = [
        ("none", per(478.0, 2666.0, 224.0)),
        ("mass", per(238.0, 1056.0, 51.0)),
        ("friction", per(9.5, 11.9, 4.3)),
        ("nnarx-n2-tanh", per(43.0, 481.0, 39.0)),
        ("pgnn1-n2-tanh", per(4.0, fast, 3.3)),
        ("pgnn2-n2-tanh", per(4.1, fast, 3.4)),
    ];
    for (name, m) in mae {
        r.mae_um.insert(name.into(), m);
        r.mse_n2.insert(name.into(), 1.0);
    }
    if let Some(f) = regularized {
        r.mae_um.insert("pgnn2r-n2-tanh".into(), per(4.2, f, 3.5));
        r.mse_n2.insert("pgnn2r-n2-tanh".into(), 1.1);
    }
    let choice = |m: PerReference| RuleChoice {
        restart: 0,
        nominal_selection_mae_um: Some(m.nominal),
        test_mse_n2: 2.0,
        mae_um: m,
    };
    r.selection.insert(
        "pgnn1-n2-tanh".into(),
        SelectionResult {
            rule: SelectionRule::ClosedLoop,
            by_validation: choice(per(12.0, 8.0, 3.0)),
            by_closed_loop: Some(choice(r.mae_um["pgnn1-n2-tanh"])),
        },
    );
    r
}

#[test]
fn each_method_reads_its_own_models() {
    let r = study(15.0, Some(8.0));
    // The validation rule's numbers replace the tables' ones.
    let v = ClaimMethod::Validation.view(&r).unwrap();
    assert_eq!(v.mae_um["pgnn1-n2-tanh"], per(12.0, 8.0, 3.0));
    assert_eq!(v.mse_n2["pgnn1-n2-tanh"], 2.0);
    assert_eq!(v.mae_um["pgnn2-n2-tanh"], r.mae_um["pgnn2-n2-tanh"]);
    // The regularized PGNN-II stands in for PGNN-II; the orthogonal one is missing.
    let reg = ClaimMethod::Regularized.view(&r).unwrap();
    assert_eq!(reg.mae_um["pgnn2-n2-tanh"], per(4.2, 8.0, 3.5));
    assert!(!reg.mae_um.contains_key("pgnn2r-n2-tanh"));
    assert_eq!(ClaimMethod::Orthogonal.view(&r), None);
    assert_eq!(ClaimMethod::ClosedLoop.view(&r).unwrap(), r);
}

#[test]
fn claims_are_counted_per_method_over_the_seed_pairs() {
    let seeds = SeedPair::sequence(
        SeedPair {
            identification: 0,
            training: 1,
        },
        3,
    );
    assert_eq!(
        seeds[2],
        SeedPair {
            identification: 2,
            training: 3
        }
    );
    assert_eq!(seeds[2].folder(), "seeds-2-3");
    // Seed 0: PGNNs beat friction on fast; seeds 1, 2 do not. The regularized PGNN-II
    // beats it on seeds 0 and 1.
    let runs = [
        study(10.0, Some(9.0)),
        study(14.0, Some(9.0)),
        study(14.0, Some(13.0)),
    ];
    let r = robustness(&seeds, &runs);
    let count = |method: ClaimMethod, needle: &str| {
        r.claims
            .iter()
            .find(|c| c.method == method && c.statement.contains(needle))
            .map(|c| (c.holds, c.of))
            .unwrap()
    };
    assert_eq!(count(ClaimMethod::ClosedLoop, "beat the friction"), (1, 3));
    assert_eq!(count(ClaimMethod::ClosedLoop, "reach MAE < 10 um"), (3, 3));
    // PGNN-I (validation rule: 12 um nominal) fails the nominal claims on every seed.
    assert_eq!(count(ClaimMethod::Validation, "reach MAE < 10 um"), (0, 3));
    // The regularized method swaps PGNN-II only, so PGNN-I still limits "beat friction".
    assert_eq!(count(ClaimMethod::Regularized, "beat the friction"), (1, 3));
    assert_eq!(r.all_claims["closed-loop selection"], (1, 3));
    assert!(!r.all_claims.contains_key("closed-loop, orthogonal PGNN-II"));
    assert_eq!(
        r.mae_um["pgnn1-n2-tanh"]["fast"],
        Spread {
            min: 10.0,
            median: 14.0,
            max: 14.0
        }
    );
    let text = render(&r, &["friction".into(), "pgnn1-n2-tanh".into()]);
    assert!(
        text.contains(
            "3 pairs of (identification dither seed, training seed): (0, 1), (1, 2), (2, 3)."
        ),
        "{text}"
    );
    assert!(
        text.contains("| all four | **0 of 3** | **1 of 3** | **1 of 3** |"),
        "{text}"
    );
    assert!(text.contains("| PGNN-I n2 tanh | 4.000 / 4.000 / 4.000 | 10.000 / 14.000 / 14.000 | 3.300 / 3.300 / 3.300 |"), "{text}");
}

#[test]
fn a_diverged_run_sorts_last_in_the_spread() {
    let s = Spread::of(vec![3.0, f64::INFINITY, 1.0, 2.0]);
    assert_eq!((s.min, s.median, s.max), (1.0, 2.0, f64::INFINITY));
}

#[test]
fn the_certified_method_stands_in_for_both_pgnns_and_counts_its_own_claims() {
    let mut r = study(15.0, Some(8.0));
    assert_eq!(
        ClaimMethod::Certified.view(&r),
        None,
        "no certified networks yet"
    );
    r.mae_um
        .insert("pgnn1c-n2-tanh".into(), per(4.5, 10.0, 3.2));
    assert_eq!(
        ClaimMethod::Certified.view(&r),
        None,
        "a certified PGNN-I alone is not the method"
    );
    r.mae_um
        .insert("pgnn2c-n2-tanh".into(), per(4.6, 11.0, 3.1));
    r.mse_n2.insert("pgnn2c-n2-tanh".into(), 1.2);
    let c = ClaimMethod::Certified.view(&r).unwrap();
    assert_eq!(c.mae_um["pgnn1-n2-tanh"], per(4.5, 10.0, 3.2));
    assert_eq!(c.mae_um["pgnn2-n2-tanh"], per(4.6, 11.0, 3.1));
    assert_eq!(c.mse_n2["pgnn2-n2-tanh"], 1.2);
    for gone in ["pgnn1c-n2-tanh", "pgnn2c-n2-tanh", "pgnn2r-n2-tanh"] {
        assert!(!c.mae_um.contains_key(gone), "{gone}");
    }
    assert!(!c.selection.contains_key("pgnn1-n2-tanh"));
    assert_eq!(c.mae_um["nnarx-n2-tanh"], r.mae_um["nnarx-n2-tanh"]);
    // Both certified PGNNs beat the friction compensator (11.9 um) on fast, the plain ones
    // (15 um) do not.
    let seeds = SeedPair::sequence(
        SeedPair {
            identification: 0,
            training: 1,
        },
        1,
    );
    let counts = robustness(&seeds, &[r]);
    assert_eq!(
        counts.all_claims["closed-loop, certified PGNN-I and PGNN-II"],
        (1, 1)
    );
    assert_eq!(counts.all_claims["closed-loop selection"], (0, 1));
}
