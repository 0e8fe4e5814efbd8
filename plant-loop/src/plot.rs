//! Plotting for the study's figures (plotters, bitmap backend). Text uses a TrueType font loaded
//! at run time (DejaVu Sans from Debian's fonts-dejavu-core, which the set-up script
//! installs), so no system font library is needed at build time.

use std::path::Path;

use plotters::prelude::*;
use plotters::style::{FontStyle, register_font};

/// One curve: label, x values, y values.
pub type Series<'a> = (&'a str, &'a [f64], &'a [f64]);

const FONT_PATHS: &[&str] = &[
    "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
    "/usr/share/fonts/TTF/DejaVuSans.ttf",
    "/usr/share/fonts/dejavu/DejaVuSans.ttf",
];

/// Registers the font once; an error names the package to install.
pub fn init_font() -> Result<(), String> {
    static DONE: std::sync::OnceLock<Result<(), String>> = std::sync::OnceLock::new();
    DONE.get_or_init(|| {
        let bytes = FONT_PATHS
            .iter()
            .find_map(|p| std::fs::read(p).ok())
            .ok_or(
                "no DejaVu Sans font found (install Debian's fonts-dejavu-core) - figures skipped",
            )?;
        let bytes: &'static [u8] = Box::leak(bytes.into_boxed_slice());
        register_font("sans-serif", FontStyle::Normal, bytes)
            .map_err(|_| "the font could not be loaded".to_string())
    })
    .clone()
}

const COLORS: [RGBColor; 7] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(227, 170, 0),
    RGBColor(148, 103, 189),
    RGBColor(44, 160, 44),
    RGBColor(80, 80, 80),
    RGBColor(23, 190, 207),
];

/// Keeps at most `max` points, taking the extreme values of each bucket so that spikes
/// stay visible.
fn decimate(x: &[f64], y: &[f64], max: usize) -> Vec<(f64, f64)> {
    if x.len() <= max {
        return x.iter().copied().zip(y.iter().copied()).collect();
    }
    let bucket = x.len().div_ceil(max / 2);
    let mut out = Vec::with_capacity(max + 2);
    for start in (0..x.len()).step_by(bucket) {
        let end = (start + bucket).min(x.len());
        let (mut lo, mut hi) = (start, start);
        for i in start..end {
            if y[i] < y[lo] {
                lo = i;
            }
            if y[i] > y[hi] {
                hi = i;
            }
        }
        let (a, b) = if lo < hi { (lo, hi) } else { (hi, lo) };
        out.push((x[a], y[a]));
        out.push((x[b], y[b]));
    }
    out
}

/// Stacked panels sharing the x axis: each panel is (y label, curves).
pub fn panels(
    path: &Path,
    title: &str,
    x_label: &str,
    panels: &[(&str, Vec<Series<'_>>)],
) -> Result<(), String> {
    init_font()?;
    let height = 60 + 300 * panels.len() as u32;
    let root = BitMapBackend::new(path, (1100, height)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let root = root
        .titled(title, ("sans-serif", 24))
        .map_err(|e| e.to_string())?;
    let areas = root.split_evenly((panels.len(), 1));
    for (area, (y_label, series)) in areas.iter().zip(panels) {
        let (mut x0, mut x1, mut y0, mut y1) = (
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        );
        for (_, x, y) in series {
            for (&a, &b) in x.iter().zip(y.iter()) {
                x0 = x0.min(a);
                x1 = x1.max(a);
                y0 = y0.min(b);
                y1 = y1.max(b);
            }
        }
        if !(x1 > x0) {
            x1 = x0 + 1.0;
        }
        let pad = ((y1 - y0) * 0.05).max(1e-12);
        let mut chart = ChartBuilder::on(area)
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(80)
            .build_cartesian_2d(x0..x1, (y0 - pad)..(y1 + pad))
            .map_err(|e| e.to_string())?;
        chart
            .configure_mesh()
            .x_desc(x_label)
            .y_desc(*y_label)
            .label_style(("sans-serif", 15))
            .draw()
            .map_err(|e| e.to_string())?;
        for (i, (name, x, y)) in series.iter().enumerate() {
            let color = COLORS[i % COLORS.len()];
            chart
                .draw_series(LineSeries::new(decimate(x, y, 4000), color.stroke_width(2)))
                .map_err(|e| e.to_string())?
                .label(*name)
                .legend(move |(a, b)| {
                    PathElement::new(vec![(a, b), (a + 20, b)], color.stroke_width(3))
                });
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", 15))
            .draw()
            .map_err(|e| e.to_string())?;
    }
    root.present()
        .map_err(|e| format!("cannot write {}: {e}", path.display()))
}

/// A curve on logarithmic axes with one point marked: the L-curve of the regularized PGNN
/// (data fit against regularization, the chosen corner marked). The axes show the decimal
/// logarithms on a linear scale, so that a curve spanning less than a decade (the data fit
/// often does) still gets tick labels. Non-positive values cannot be drawn and are left out.
pub fn log_log_marked(
    path: &Path,
    title: &str,
    (x_label, y_label): (&str, &str),
    points: &[(f64, f64)],
    marked: usize,
    mark_label: &str,
) -> Result<(), String> {
    init_font()?;
    let log = |(x, y): (f64, f64)| {
        (x > 0.0 && y > 0.0 && x.is_finite() && y.is_finite()).then(|| (x.log10(), y.log10()))
    };
    let drawable: Vec<(f64, f64)> = points.iter().copied().filter_map(log).collect();
    if drawable.is_empty() {
        return Err(format!("{title}: no positive points to draw"));
    }
    let range = |v: &mut dyn Iterator<Item = f64>| {
        let (lo, hi) = v.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| {
            (lo.min(x), hi.max(x))
        });
        let pad = ((hi - lo) * 0.08).max(1e-3);
        (lo - pad)..(hi + pad)
    };
    let xr = range(&mut drawable.iter().map(|p| p.0));
    let yr = range(&mut drawable.iter().map(|p| p.1));
    let root = BitMapBackend::new(path, (900, 650)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 22))
        .margin(16)
        .x_label_area_size(45)
        .y_label_area_size(90)
        .build_cartesian_2d(xr, yr)
        .map_err(|e| e.to_string())?;
    chart
        .configure_mesh()
        .x_desc(format!("log10 {x_label}"))
        .y_desc(format!("log10 {y_label}"))
        .label_style(("sans-serif", 15))
        .draw()
        .map_err(|e| e.to_string())?;
    chart
        .draw_series(LineSeries::new(drawable.clone(), COLORS[0].stroke_width(2)))
        .map_err(|e| e.to_string())?;
    chart
        .draw_series(
            drawable
                .iter()
                .map(|p| Circle::new(*p, 4, COLORS[0].filled())),
        )
        .map_err(|e| e.to_string())?;
    if let Some(p) = points.get(marked).copied().and_then(log) {
        chart
            .draw_series(std::iter::once(Circle::new(
                p,
                9,
                COLORS[1].stroke_width(3),
            )))
            .map_err(|e| e.to_string())?
            .label(mark_label)
            .legend(|(a, b)| Circle::new((a + 10, b), 6, COLORS[1].stroke_width(3)));
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", 15))
            .draw()
            .map_err(|e| e.to_string())?;
    }
    root.present()
        .map_err(|e| format!("cannot write {}: {e}", path.display()))
}
