//! Tables II and III and the claims, on results whose verdicts are known.

use pgnn_study::claims::{best_of, best_of_any_size, check, check_any_size};
use pgnn_study::models::{label, paper_configs, table_order};
use pgnn_study::results::{PerReference, StudyResults};
use pgnn_study::tables::{table_ii, table_iii};

fn per(nominal: f64, fast: f64, slow: f64) -> PerReference {
    PerReference {
        nominal,
        fast,
        slow,
    }
}

/// Results where the claims hold in the paper's reading (n = 2) and the stricter reading
/// picks pgnn2-n4-relu, which loses to the friction compensator on the fast reference.
fn results() -> StudyResults {
    let mut r = StudyResults::default();
    let mae = [
        ("none", per(478.0, 2666.0, 224.0)),
        ("mass", per(238.0, 1056.0, 51.0)),
        ("friction", per(9.5, 11.9, 4.3)),
        ("ideal", per(1.0, 1.0, 1.0)),
        ("nnarx-n2-relu", per(477.0, 2666.0, 224.0)),
        ("nnarx-n2-tanh", per(43.0, 481.0, 39.0)),
        ("nnarx-n4-relu", per(1488.0, 13427.0, 222.0)),
        ("nnarx-n4-tanh", per(1530.0, 12439.0, 464.0)),
        ("pgnn1-n2-relu", per(4.1, 8.8, 3.3)),
        ("pgnn1-n2-tanh", per(4.8, 17.7, 3.7)),
        ("pgnn1-n4-relu", per(4.9, 18.5, 3.7)),
        ("pgnn1-n4-tanh", per(5.3, 22.0, 3.8)),
        ("pgnn2-n2-relu", per(4.0, 11.1, 3.4)),
        ("pgnn2-n2-tanh", per(4.05, 7.2, 3.8)),
        ("pgnn2-n4-relu", per(3.9, 13.1, 3.5)),
        ("pgnn2-n4-tanh", per(6.4, 19.0, 3.2)),
    ];
    for (name, m) in mae {
        r.mae_um.insert(name.into(), m);
        if name != "ideal" {
            r.mse_n2.insert(name.into(), 1.0 + m.nominal);
        }
    }
    r
}

#[test]
fn the_papers_kinds_are_the_best_n2_configurations_on_the_nominal_reference() {
    let r = results();
    assert_eq!(best_of(&r, "pgnn1").as_deref(), Some("pgnn1-n2-relu"));
    assert_eq!(best_of(&r, "pgnn2").as_deref(), Some("pgnn2-n2-relu"));
    assert_eq!(best_of(&r, "nnarx").as_deref(), Some("nnarx-n2-tanh"));
    assert_eq!(
        best_of_any_size(&r, "pgnn2").as_deref(),
        Some("pgnn2-n4-relu")
    );
    assert_eq!(best_of(&StudyResults::default(), "pgnn1"), None);
}

#[test]
fn all_four_claims_hold_in_the_papers_reading_and_one_fails_in_the_stricter() {
    let r = results();
    let claims = check(&r);
    assert_eq!(claims.len(), 4);
    assert!(claims.iter().all(|c| c.holds), "{claims:#?}");
    assert_eq!(
        claims[0].detail,
        "pgnn1-n2-relu: 4.100 um, pgnn2-n2-relu: 4.000 um"
    );
    assert_eq!(
        claims[1].detail,
        "mass 238.000 um: 58.0x (pgnn1-n2-relu), 59.5x (pgnn2-n2-relu)"
    );
    let strict = check_any_size(&r);
    let holds: Vec<bool> = strict.iter().map(|c| c.holds).collect();
    // pgnn2-n4-relu: 13.1 um on the fast reference against the friction compensator's 11.9.
    assert_eq!(holds, [true, true, false, true]);
    assert!(check(&StudyResults::default()).is_empty());
}

#[test]
fn table_iii_marks_the_best_and_second_best_without_ranking_the_ideal_feedforward() {
    let r = results();
    let order = table_order(&paper_configs());
    let t = table_iii(&r, &order);
    assert!(
        t.starts_with("| model | nominal [um] | fast [um] | slow [um] |\n|---|---:|---:|---:|\n")
    );
    assert!(
        t.contains("| ideal (true friction, beyond the paper) | 1.000 | 1.000 | 1.000 |\n"),
        "{t}"
    );
    assert!(
        t.contains("| PGNN-II n4 relu | **3.900** | 13.100 | 3.500 |\n"),
        "{t}"
    );
    assert!(
        t.contains("| PGNN-II n2 relu | _4.000_ | 11.100 | 3.400 |\n"),
        "{t}"
    );
    assert!(
        t.contains("| PGNN-II n2 tanh | 4.050 | **7.200** | 3.800 |\n"),
        "{t}"
    );
    assert!(
        t.contains("| PGNN-I n2 relu | 4.100 | _8.800_ | _3.300_ |\n"),
        "{t}"
    );
    assert!(
        t.contains("| PGNN-II n4 tanh | 6.400 | 19.000 | **3.200** |\n"),
        "{t}"
    );
    assert_eq!(t.lines().count(), 2 + 16);
}

#[test]
fn table_ii_lists_the_identified_models_in_table_order() {
    let r = results();
    let order = table_order(&paper_configs());
    let t = table_ii(&r, &order);
    let rows: Vec<&str> = t.lines().skip(2).collect();
    assert_eq!(rows.len(), 15, "every model but the ideal one");
    assert_eq!(rows[0], "| no feedforward | 4.790e2 |");
    assert_eq!(rows[2], "| friction compensator | 1.050e1 |");
    assert_eq!(rows[14], "| PGNN-II n4 tanh | 7.400e0 |");
}

#[test]
fn names_and_labels_of_the_models() {
    let order = table_order(&paper_configs());
    assert_eq!(order.len(), 16);
    assert_eq!(
        &order[..5],
        ["none", "mass", "friction", "ideal", "nnarx-n2-relu"]
    );
    assert_eq!(order[15], "pgnn2-n4-tanh");
    assert_eq!(label("pgnn1-n4-tanh"), "PGNN-I n4 tanh");
    assert_eq!(label("mass"), "mass-acceleration");
    assert_eq!(label("other"), "other");
}

#[test]
fn a_diverged_run_is_diverged_in_table_iii_null_in_json_and_loses_every_claim() {
    let mut r = results();
    r.mae_um
        .get_mut("nnarx-n4-relu")
        .expect("in the results")
        .fast = f64::INFINITY;
    let order = table_order(&paper_configs());
    let t3 = table_iii(&r, &order);
    assert!(
        t3.contains("| NNARX n4 relu | 1488.000 | diverged | 222.000 |"),
        "{t3}"
    );
    let json = serde_json::to_value(&r).unwrap();
    assert!(json["mae_um"]["nnarx-n4-relu"]["fast"].is_null());
    assert_eq!(json["mae_um"]["nnarx-n4-relu"]["slow"], 222.0);
    // A diverged NNARX does not change the verdicts: it is worse than everything.
    assert_eq!(check(&r), check(&results()));
}

/// [`results`] with x rows: envelope baselines and envelope PGNNs.
fn results_with_x(friction_x_fast: f64) -> StudyResults {
    let mut r = results();
    let x = [
        ("mass-x", per(238.5, 1056.5, 51.1)),
        ("friction-x", per(9.7, friction_x_fast, 4.1)),
        ("pgnn1x-n2-relu", per(4.2, 3.8, 3.3)),
        ("pgnn1x-n2-tanh", per(4.5, 5.6, 3.5)),
        ("pgnn2x-n2-relu", per(4.1, 4.7, 3.3)),
        ("pgnn2x-n2-tanh", per(4.8, 6.7, 4.1)),
    ];
    for (name, m) in x {
        r.mae_um.insert(name.into(), m);
        r.mse_n2.insert(name.into(), 1.0 + m.nominal);
    }
    r
}

#[test]
fn the_x_rows_claims_take_the_envelope_pgnns_and_the_better_of_both_baselines() {
    use pgnn_study::extrapolation::{claims, with_better_baselines};
    use pgnn_study::seeds::ClaimMethod;
    // "PGNN-I" and "PGNN-II" are the x rows' best n = 2 on the nominal reference.
    let r = results_with_x(8.0);
    let b = with_better_baselines(&r).unwrap();
    // Per reference the better of friction (9.5, 11.9, 4.3) and friction-x (9.7, 8.0, 4.1).
    assert_eq!(b.mae_um["friction"], per(9.5, 8.0, 4.1));
    assert_eq!(b.mae_um["mass"], per(238.0, 1056.0, 51.0));
    let c = claims(&r);
    assert_eq!(c.len(), 4);
    assert!(c.iter().all(|c| c.holds), "{c:#?}");
    assert!(c[0].detail.contains("pgnn1x-n2-relu") && c[0].detail.contains("pgnn2x-n2-relu"));
    assert!(
        c[2].detail.contains("fast: friction 8.000"),
        "{}",
        c[2].detail
    );
    // A friction-x that tracks the fast reference better than pgnn2x-n2-relu's 4.7 um
    // (though worse than pgnn1x's 3.8) breaks the claim, although both beat the paper's
    // friction compensator.
    let c = claims(&results_with_x(4.5));
    assert!(!c[2].holds, "{}", c[2].detail);
    assert!(c[0].holds && c[1].holds && c[3].holds);
    // The seeds' reading gives the same verdicts.
    let v = ClaimMethod::Extrapolation
        .view(&results_with_x(4.5))
        .unwrap();
    let seeds: Vec<bool> = check(&v).iter().map(|c| c.holds).collect();
    assert_eq!(seeds, [true, true, false, true]);
    // Without x rows there is nothing to read.
    assert!(claims(&results()).is_empty());
    assert!(ClaimMethod::Extrapolation.view(&results()).is_none());
    // Their names, labels and table order.
    let order = table_order(&pgnn_study::models::extrapolation_configs());
    assert_eq!(&order[4..6], ["mass-x", "friction-x"]);
    assert_eq!(order[6], "pgnn1x-n2-relu");
    assert_eq!(label("pgnn2x-n4-tanh"), "envelope PGNN-II n4 tanh");
    assert_eq!(label("friction-x"), "friction compensator (envelope data)");
    assert_eq!(table_order(&paper_configs()).len(), 16);
}
