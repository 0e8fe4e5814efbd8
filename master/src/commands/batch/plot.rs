//! `pgnn batch plot summary.csv --x A --y B --value C [--facet F]`: a heat map of one
//! column of a batch's `summary.csv` over two parameter columns, one panel per value of
//! a third (e.g. the feedforward kind), with the value written in each cell.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use plotters::coord::ranged1d::SegmentValue;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// Arguments of `pgnn batch plot`.
#[derive(Debug, Clone, clap::Args)]
pub struct PlotArgs {
    /// A batch's summary.csv (rows whose status is not ok are left out).
    #[arg(value_name = "SUMMARY.CSV")]
    pub summary: PathBuf,
    /// The column along the horizontal axis.
    #[arg(long)]
    pub x: String,
    /// The column along the vertical axis.
    #[arg(long)]
    pub y: String,
    /// The column whose values colour the cells.
    #[arg(long)]
    pub value: String,
    /// One panel per distinct value of this column.
    #[arg(long)]
    pub facet: Option<String>,
    /// Multiply the values by this before showing them (e.g. 1e6 for m to um).
    #[arg(long, default_value_t = 1.0)]
    pub value_scale: f64,
    /// The name of the value on the colour bar (default: the column).
    #[arg(long)]
    pub value_label: Option<String>,
    /// Colour by log10 of the value (values spanning decades).
    #[arg(long)]
    pub log_color: bool,
    /// The PNG to write (default: SUMMARY.CSV with .png).
    #[arg(long, value_name = "PNG", alias = "plot-out")]
    pub out: Option<PathBuf>,
}

/// The table the heat map is drawn from: one cell per (facet, x, y).
#[derive(Debug, Default)]
pub struct Grid {
    pub facets: Vec<String>,
    pub xs: Vec<String>,
    pub ys: Vec<String>,
    /// (facet, x, y) indices -> value; missing where a set failed or is absent.
    pub cells: HashMap<(usize, usize, usize), f64>,
}

/// The distinct values of a column, sorted as numbers when they all are, else as text.
fn distinct(values: impl Iterator<Item = String>) -> Vec<String> {
    let mut v: Vec<String> = Vec::new();
    for x in values {
        if !v.contains(&x) {
            v.push(x);
        }
    }
    if v.iter().all(|x| x.parse::<f64>().is_ok()) {
        v.sort_by(|a, b| {
            a.parse::<f64>()
                .unwrap_or(0.0)
                .total_cmp(&b.parse().unwrap_or(0.0))
        });
    }
    v
}

/// Reads the grid from summary.csv; rows whose status is not ok are left out.
pub fn read_grid(path: &Path, args: &PlotArgs) -> Result<Grid, Box<dyn std::error::Error>> {
    let mut reader =
        csv::Reader::from_path(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let header: Vec<String> = reader.headers()?.iter().map(String::from).collect();
    let column = |name: &str| {
        header.iter().position(|h| h == name).ok_or_else(|| {
            format!(
                "{}: no column `{name}` (columns: {})",
                path.display(),
                header.join(", ")
            )
        })
    };
    let (x, y, value) = (column(&args.x)?, column(&args.y)?, column(&args.value)?);
    let facet = args.facet.as_deref().map(column).transpose()?;
    let status = header.iter().position(|h| h == "status");
    let mut rows = Vec::new();
    for record in reader.records() {
        let record = record?;
        let field = |i: usize| record.get(i).unwrap_or("").to_owned();
        if status.is_some_and(|s| field(s) != "ok") {
            continue;
        }
        let v: f64 = field(value).parse().map_err(|e| {
            format!(
                "{}: `{}` in column {:?}: {e}",
                path.display(),
                field(value),
                args.value
            )
        })?;
        rows.push((facet.map_or_else(String::new, field), field(x), field(y), v));
    }
    if rows.is_empty() {
        return Err(format!("{}: no ok rows to plot", path.display()).into());
    }
    let mut grid = Grid {
        facets: distinct(rows.iter().map(|r| r.0.clone())),
        xs: distinct(rows.iter().map(|r| r.1.clone())),
        ys: distinct(rows.iter().map(|r| r.2.clone())),
        cells: HashMap::new(),
    };
    let index = |v: &[String], k: &str| v.iter().position(|x| x == k).unwrap_or(0);
    for (f, x, y, v) in rows {
        let key = (
            index(&grid.facets, &f),
            index(&grid.xs, &x),
            index(&grid.ys, &y),
        );
        grid.cells.insert(key, v * args.value_scale);
    }
    Ok(grid)
}

/// Viridis at five stops, linearly between them (t in 0..=1).
fn viridis(t: f64) -> RGBColor {
    const STOPS: [(u8, u8, u8); 5] = [
        (68, 1, 84),
        (59, 82, 139),
        (33, 145, 140),
        (94, 201, 98),
        (253, 231, 37),
    ];
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let s = t * (STOPS.len() - 1) as f64;
    let i = (s.floor() as usize).min(STOPS.len() - 2);
    let f = s - i as f64;
    let mix = |a: u8, b: u8| (f64::from(a) + f * (f64::from(b) - f64::from(a))).round() as u8;
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// Three significant digits.
fn short(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let digits = (2 - v.abs().log10().floor() as i32).clamp(0, 12) as usize;
    if v.abs() >= 1e-3 && v.abs() < 1e5 {
        format!("{v:.digits$}")
    } else {
        format!("{v:.2e}")
    }
}

fn err(e: impl std::fmt::Display) -> String {
    e.to_string()
}

/// Draws the heat map into `out`.
pub fn draw(grid: &Grid, args: &PlotArgs, out: &Path) -> Result<(), String> {
    pgnn_plant_loop::plot::init_font()?;
    let colour_of = |v: f64| if args.log_color { v.log10() } else { v };
    let (lo, hi) = grid
        .cells
        .values()
        .map(|&v| colour_of(v))
        .filter(|c| c.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), c| {
            (a.min(c), b.max(c))
        });
    let span = if hi > lo { hi - lo } else { 1.0 };
    let t = |v: f64| (colour_of(v) - lo) / span;
    let (nx, ny) = (grid.xs.len() as i32, grid.ys.len() as i32);
    let panel = 80 + 70 * nx.max(4) as u32;
    let width = panel * grid.facets.len() as u32 + 150;
    let height = 110 + 50 * ny.max(4) as u32;
    let root = BitMapBackend::new(out, (width, height)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let (maps, bar) = root.split_horizontally(width - 150);
    let value_name = args
        .value_label
        .clone()
        .unwrap_or_else(|| args.value.clone());
    for (f, area) in maps.split_evenly((1, grid.facets.len())).iter().enumerate() {
        let title = match &args.facet {
            Some(name) => format!("{name} = {}", grid.facets[f]),
            None => value_name.clone(),
        };
        let mut chart = ChartBuilder::on(area)
            .caption(title, ("sans-serif", 20))
            .margin(10)
            .x_label_area_size(45)
            .y_label_area_size(60)
            .build_cartesian_2d((0..nx - 1).into_segmented(), (0..ny - 1).into_segmented())
            .map_err(err)?;
        let label = |v: &[String], s: &SegmentValue<i32>| match s {
            SegmentValue::CenterOf(i) => v.get(*i as usize).cloned().unwrap_or_default(),
            _ => String::new(),
        };
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc(args.x.as_str())
            .y_desc(args.y.as_str())
            .x_label_formatter(&|s| label(&grid.xs, s))
            .y_label_formatter(&|s| label(&grid.ys, s))
            .label_style(("sans-serif", 14))
            .draw()
            .map_err(err)?;
        for i in 0..nx {
            for j in 0..ny {
                let corners = [
                    (SegmentValue::Exact(i), SegmentValue::Exact(j)),
                    (SegmentValue::Exact(i + 1), SegmentValue::Exact(j + 1)),
                ];
                let cell = grid.cells.get(&(f, i as usize, j as usize)).copied();
                let fill = cell.map_or(RGBColor(200, 200, 200), |v| viridis(t(v)));
                chart
                    .draw_series([Rectangle::new(corners, fill.filled())])
                    .map_err(err)?;
                let text = cell.map_or_else(|| "n/a".to_owned(), short);
                let ink = if cell.is_some_and(|v| t(v) > 0.6) {
                    BLACK
                } else {
                    WHITE
                };
                let style = ("sans-serif", 13)
                    .into_font()
                    .color(&ink)
                    .pos(Pos::new(HPos::Center, VPos::Center));
                chart
                    .draw_series([Text::new(
                        text,
                        (SegmentValue::CenterOf(i), SegmentValue::CenterOf(j)),
                        style,
                    )])
                    .map_err(err)?;
            }
        }
    }
    // The colour bar: the value range, with its name.
    let scale_name = if args.log_color {
        format!("log10 {value_name}")
    } else {
        value_name
    };
    let mut chart = ChartBuilder::on(&bar)
        .caption(scale_name, ("sans-serif", 14))
        .margin_top(40)
        .margin_bottom(55)
        .margin_right(60)
        .y_label_area_size(0)
        .right_y_label_area_size(55)
        .build_cartesian_2d(0.0..1.0, lo..(lo + span))
        .map_err(err)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_label_formatter(&|v| short(*v))
        .label_style(("sans-serif", 13))
        .draw()
        .map_err(err)?;
    let steps = 100;
    chart
        .draw_series((0..steps).map(|k| {
            let a = lo + span * f64::from(k) / f64::from(steps);
            let b = lo + span * f64::from(k + 1) / f64::from(steps);
            Rectangle::new([(0.0, a), (1.0, b)], viridis((a - lo) / span).filled())
        }))
        .map_err(err)?;
    root.present()
        .map_err(|e| format!("cannot write {}: {e}", out.display()))
}

/// The `plot` command.
pub fn run(args: &PlotArgs) -> crate::commands::Outcome {
    let summary = args.summary.as_path();
    let grid = read_grid(summary, args)?;
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| summary.with_extension("png"));
    draw(&grid, args, &out)?;
    println!(
        "{} x {} cells in {} panels -> {}",
        grid.xs.len(),
        grid.ys.len(),
        grid.facets.len(),
        out.display()
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_grid_holds_each_ok_row_in_its_cell() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("summary.csv");
        std::fs::write(
            &path,
            "name,ff,fb,ripple,status,reason,e:mae,wall_time_s\n\
             a,none,10,0.5,ok,,2e-6,0.1\n\
             b,none,2,0.5,ok,,4e-6,0.1\n\
             c,mass,2,0,ok,,1e-6,0.1\n\
             d,mass,10,0,crashed,killed,,0.1\n",
        )
        .unwrap();
        let args = PlotArgs {
            summary: path.clone(),
            x: "fb".into(),
            y: "ripple".into(),
            value: "e:mae".into(),
            facet: Some("ff".into()),
            value_scale: 1e6,
            value_label: None,
            log_color: false,
            out: None,
        };
        let grid = read_grid(&path, &args).unwrap();
        assert_eq!(grid.facets, ["none", "mass"]);
        // Numeric columns sorted as numbers (2 before 10).
        assert_eq!(grid.xs, ["2", "10"]);
        assert_eq!(grid.ys, ["0", "0.5"]);
        assert_eq!(grid.cells.get(&(0, 1, 1)), Some(&2.0));
        assert_eq!(grid.cells.get(&(0, 0, 1)), Some(&4.0));
        assert_eq!(grid.cells.get(&(1, 0, 0)), Some(&1.0));
        // The crashed set has no cell.
        assert_eq!(grid.cells.len(), 3);
        let png = dir.path().join("map.png");
        if pgnn_plant_loop::plot::init_font().is_ok() {
            draw(&grid, &args, &png).unwrap();
            let bytes = std::fs::read(&png).unwrap();
            assert!(bytes.starts_with(b"\x89PNG"), "not a PNG");
        }
        let mut bad = args.clone();
        bad.value = "e:rms".into();
        let e = read_grid(&path, &bad).unwrap_err().to_string();
        assert!(e.contains("no column `e:rms`"), "{e}");
    }

    #[test]
    fn colours_and_labels() {
        assert_eq!(viridis(0.0), RGBColor(68, 1, 84));
        assert_eq!(viridis(1.0), RGBColor(253, 231, 37));
        assert_eq!(viridis(0.5), RGBColor(33, 145, 140));
        assert_eq!(short(9.561914321157522), "9.56");
        assert_eq!(short(123.456), "123");
        assert_eq!(short(0.0123456), "0.0123");
        assert_eq!(short(1.5e-6), "1.50e-6");
    }
}
