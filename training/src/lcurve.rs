//! The L-curve's `lambda`s and its corner (Bolderman et al. 2022).

use crate::regularization::{LCURVE_MAX, LCURVE_MIN, LCURVE_POINTS, LCurvePoint};

/// The L-curve's `lambda`s: [`LCURVE_POINTS`] values log-spaced from [`LCURVE_MIN`] to
/// [`LCURVE_MAX`], increasing (the ends exactly).
pub fn lambdas() -> Vec<f64> {
    let (a, b) = (LCURVE_MIN.ln(), LCURVE_MAX.ln());
    let last = LCURVE_POINTS - 1;
    (0..LCURVE_POINTS)
        .map(|k| match k {
            0 => LCURVE_MIN,
            k if k == last => LCURVE_MAX,
            k => (a + (b - a) * k as f64 / last as f64).exp(),
        })
        .collect()
}

/// The signed curvature of the curve `(ln data_fit, ln penalty)` at each point, by
/// increasing `lambda` (central differences in the index, i.e. in `ln lambda` for
/// log-spaced `lambda`s); `NaN` at the two ends, where it is not defined. Positive where
/// the curve bends as an L does at its corner (data fit rising, penalty falling, turning
/// from steep to flat).
pub fn curvature(points: &[LCurvePoint]) -> Vec<f64> {
    let x: Vec<f64> = points.iter().map(|p| p.data_fit.ln()).collect();
    let y: Vec<f64> = points.iter().map(|p| p.penalty.ln()).collect();
    (0..points.len())
        .map(|k| {
            if k == 0 || k + 1 >= points.len() {
                return f64::NAN;
            }
            let (dx, dy) = ((x[k + 1] - x[k - 1]) / 2.0, (y[k + 1] - y[k - 1]) / 2.0);
            let (ddx, ddy) = (
                x[k + 1] - 2.0 * x[k] + x[k - 1],
                y[k + 1] - 2.0 * y[k] + y[k - 1],
            );
            (dx * ddy - dy * ddx) / (dx * dx + dy * dy).powf(1.5)
        })
        .collect()
}

/// The corner: the interior point of largest curvature ([`curvature`]); among equal ones
/// the smaller `lambda`. Without any finite curvature (fewer than three points, or a curve
/// that does not move), the point of smallest `ln data_fit + ln penalty`.
pub fn corner(points: &[LCurvePoint]) -> usize {
    let kappa = curvature(points);
    let best = kappa
        .iter()
        .enumerate()
        .filter(|(_, k)| k.is_finite())
        .max_by(|a, b| a.1.total_cmp(b.1).then(b.0.cmp(&a.0)));
    match best {
        Some((k, _)) => k,
        None => (0..points.len())
            .min_by(|&a, &b| {
                let v = |p: &LCurvePoint| p.data_fit.ln() + p.penalty.ln();
                v(&points[a]).total_cmp(&v(&points[b]))
            })
            .unwrap_or(0),
    }
}
