//! Tables II (test MSE) and III (tracking MAE, best and second best marked), as Markdown.

use crate::models::label;
use crate::results::StudyResults;

/// The references in the paper's order.
pub const PRESETS: [&str; 3] = ["nominal", "fast", "slow"];

/// Table II: one-step test MSE [N^2] per model, in `order`.
pub fn table_ii(r: &StudyResults, order: &[String]) -> String {
    let mut s = String::from("| model | test MSE [N^2] |\n|---|---:|\n");
    for name in order {
        if let Some(mse) = r.mse_n2.get(name) {
            s += &format!("| {} | {} |\n", label(name), sci(*mse));
        }
    }
    s
}

/// Table III: MAE \[um\] per model and reference; per reference the best value is marked
/// **bold** and the second best _italic_ (the paper's green and orange), among the models
/// of the paper (the ideal feedforward, beyond the paper, is not ranked).
pub fn table_iii(r: &StudyResults, order: &[String]) -> String {
    let ranked: Vec<&String> = order
        .iter()
        .filter(|n| *n != "ideal" && r.mae_um.contains_key(*n))
        .collect();
    let rank = |preset: &str| {
        let mut v: Vec<(f64, &String)> = ranked
            .iter()
            .map(|n| (r.mae_um[*n].get(preset), *n))
            .collect();
        v.sort_by(|a, b| a.0.total_cmp(&b.0));
        (
            v.first().map(|x| x.1.clone()),
            v.get(1).map(|x| x.1.clone()),
        )
    };
    let marks: Vec<(Option<String>, Option<String>)> = PRESETS.iter().map(|p| rank(p)).collect();
    let mut s =
        String::from("| model | nominal [um] | fast [um] | slow [um] |\n|---|---:|---:|---:|\n");
    for name in order {
        let Some(m) = r.mae_um.get(name) else {
            continue;
        };
        let cells: Vec<String> = PRESETS
            .iter()
            .zip(&marks)
            .map(|(p, (best, second))| {
                let v = match m.get(p) {
                    x if x.is_finite() => format!("{x:.3}"),
                    _ => "diverged".to_owned(),
                };
                if best.as_ref() == Some(name) {
                    format!("**{v}**")
                } else if second.as_ref() == Some(name) {
                    format!("_{v}_")
                } else {
                    v
                }
            })
            .collect();
        s += &format!("| {} | {} |\n", label(name), cells.join(" | "));
    }
    s
}

/// A number in scientific notation with four significant digits.
pub fn sci(x: f64) -> String {
    format!("{x:.3e}")
}
