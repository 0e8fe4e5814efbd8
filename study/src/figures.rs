//! The study's figures: the reference and the feedforward of the best model of each kind
//! on the nominal reference (paper Fig. 5), their tracking errors, and the NNARX
//! feedforward at constant velocity (paper Fig. 3).

use std::path::Path;

use pgnn_physics::closed_loop::Trace;
use pgnn_physics::trajectory::Preset;

use crate::claims;
use crate::models::{NamedModel, label};
use crate::results::StudyResults;
use pgnn_plant_loop::plot::{self, Series};

/// A figure written: file name (in the output folder) and caption.
pub type Figure = (String, String);

/// Writes the figures to `dir` from the nominal `traces` of `models`; returns the
/// figures with captions. A model whose nominal run diverged (an empty trace) is left
/// out. An error (e.g. no font) names what is missing.
pub fn write_figures(
    dir: &Path,
    models: &[NamedModel],
    traces: &[Trace],
    results: &StudyResults,
) -> Result<Vec<Figure>, String> {
    let full = traces.iter().map(Trace::len).max().unwrap_or(0);
    let idx = |name: &str| {
        models
            .iter()
            .position(|e| e.name == name)
            .filter(|&i| full > 0 && traces[i].len() == full)
    };
    let mut shown: Vec<(String, usize)> = ["mass", "friction"]
        .iter()
        .filter_map(|n| idx(n).map(|i| (label(n), i)))
        .collect();
    for kind in ["nnarx", "pgnn1", "pgnn2"] {
        if let Some(best) = claims::best_of(results, kind) {
            if let Some(i) = idx(&best) {
                shown.push((label(&best), i));
            }
        }
    }
    let Some(whole) = traces.iter().find(|t| t.len() == full && full > 0) else {
        return Err("every nominal run diverged: no figures".into());
    };
    let t = &whole.t;
    let r_mm: Vec<f64> = whole.r.iter().map(|x| x * 1e3).collect();
    let e_um: Vec<Vec<f64>> = shown
        .iter()
        .map(|(_, i)| traces[*i].e.iter().map(|x| x * 1e6).collect())
        .collect();
    let ff: Vec<Series<'_>> = shown
        .iter()
        .map(|(n, i)| (n.as_str(), &t[..], &traces[*i].u_ff[..]))
        .collect();
    let mut figs = Vec::new();
    plot::panels(
        &dir.join("feedforward_nominal.png"),
        "Nominal reference and feedforward of the best model of each kind (paper Fig. 5)",
        "time [s]",
        &[
            ("r [mm]", vec![("reference", &t[..], &r_mm[..])]),
            ("u_ff [N]", ff),
        ],
    )?;
    figs.push((
        "feedforward_nominal.png".into(),
        "Reference and feedforward signals on the nominal reference (paper Fig. 5).".into(),
    ));
    let errs: Vec<Series<'_>> = shown
        .iter()
        .zip(&e_um)
        .map(|((n, _), e)| (n.as_str(), &t[..], &e[..]))
        .collect();
    plot::panels(
        &dir.join("tracking_errors_nominal.png"),
        "Tracking error on the nominal reference",
        "time [s]",
        &[("e [um]", errs)],
    )?;
    figs.push((
        "tracking_errors_nominal.png".into(),
        "Tracking errors over time on the nominal reference.".into(),
    ));
    // Fig. 3: the NNARX feedforward during the forward move at constant velocity.
    if let (Some(n), Some(f)) = (
        idx("nnarx-n4-relu").or_else(|| claims::best_of(results, "nnarx").and_then(|b| idx(&b))),
        idx("friction"),
    ) {
        let end = t.iter().position(|&x| x > 1.05).unwrap_or(t.len());
        plot::panels(
            &dir.join("nnarx_constant_velocity.png"),
            "NNARX feedforward during the forward move (paper Fig. 3)",
            "time [s]",
            &[(
                "u_ff [N]",
                vec![
                    (models[n].name.as_str(), &t[..end], &traces[n].u_ff[..end]),
                    ("friction compensator", &t[..end], &traces[f].u_ff[..end]),
                ],
            )],
        )?;
        figs.push(("nnarx_constant_velocity.png".into(), "NNARX feedforward at constant velocity beside the friction compensator (paper Fig. 3): at constant velocity the force must have the sign of the velocity.".into()));
    }
    Ok(figs)
}

/// `tracking_errors.png`: the tracking error on each of the three references (one panel
/// each) of the friction compensators and the best n = 2 PGNN of each kind, the x rows'
/// included: the models the claims compare, at their own scale (mass-acceleration's and
/// NNARX's errors, hundreds of times larger, are left out). `errors[i]` are model `i`'s
/// errors \[m\] on `Preset::ALL`, sampled at `ts`; a diverged run (empty) is left out.
pub fn write_tracking_errors(
    dir: &Path,
    models: &[NamedModel],
    errors: &[[Vec<f64>; 3]],
    results: &StudyResults,
    ts: f64,
) -> Result<Figure, String> {
    let idx = |name: &str| models.iter().position(|m| m.name == name);
    let mut shown: Vec<usize> = ["friction", "friction-x"]
        .iter()
        .filter_map(|n| idx(n))
        .collect();
    for kind in ["pgnn1", "pgnn2", "pgnn1x", "pgnn2x"] {
        if let Some(i) = claims::best_of(results, kind).and_then(|b| idx(&b)) {
            shown.push(i);
        }
    }
    let labels: Vec<String> = shown.iter().map(|&i| label(&models[i].name)).collect();
    let mut data: Vec<Vec<(Vec<f64>, Vec<f64>)>> = Vec::new();
    for k in 0..Preset::ALL.len() {
        data.push(
            shown
                .iter()
                .map(|&i| {
                    let e = &errors[i][k];
                    let t = (0..e.len()).map(|n| n as f64 * ts).collect();
                    (t, e.iter().map(|x| x * 1e6).collect())
                })
                .collect(),
        );
    }
    let y_labels: Vec<String> = Preset::ALL
        .iter()
        .map(|p| format!("e [um], {}", p.name()))
        .collect();
    let panels: Vec<(&str, Vec<Series<'_>>)> = y_labels
        .iter()
        .zip(&data)
        .map(|(y, per_model)| {
            let series = labels
                .iter()
                .zip(per_model)
                .filter(|(_, (t, _))| !t.is_empty())
                .map(|(n, (t, e))| (n.as_str(), &t[..], &e[..]))
                .collect();
            (y.as_str(), series)
        })
        .collect();
    let file = "tracking_errors.png";
    plot::panels(
        &dir.join(file),
        "Tracking error of the friction compensators and the PGNNs on the three references",
        "time [s]",
        &panels,
    )?;
    Ok((
        file.into(),
        "Tracking errors on the nominal, fast and slow references of the friction compensator(s) and the best n = 2 PGNN of each kind (the claims' models), at their own scale.".into(),
    ))
}

/// The L-curve of each regularized configuration (data fit against regularization over
/// the lambdas, the chosen corner marked), `lcurve_<configuration>.png`.
pub fn write_lcurves(
    dir: &Path,
    lcurves: &[(String, pgnn_training::regularization::LCurve)],
) -> Result<Vec<Figure>, String> {
    let mut out = Vec::new();
    for (name, curve) in lcurves {
        let file = format!("lcurve_{name}.png");
        let points: Vec<(f64, f64)> = curve
            .points
            .iter()
            .map(|p| (p.data_fit, p.penalty))
            .collect();
        plot::log_log_marked(
            &dir.join(&file),
            &format!("L-curve of {}", label(name)),
            (
                "training MSE of the data [N^2]",
                "regularization term [N^2]",
            ),
            &points,
            curve.chosen,
            &format!("corner: lambda = {:.3e}", curve.lambda()),
        )?;
        out.push((
            file,
            format!(
                "L-curve of {} over {} log-spaced lambdas (warm starts); the corner (maximum curvature), lambda = {:.3e}, is chosen.",
                label(name),
                curve.points.len(),
                curve.lambda()
            ),
        ));
    }
    Ok(out)
}
