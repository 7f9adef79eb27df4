//! A grid study's SVG figure per controller (plotters): over two varied keys a heat map of the
//! success rate (each cell labelled with its rate and its 95% Wilson interval), over one key the
//! rate against the key's values with the interval as a bar. Values are placed by their order,
//! not their size, so that any values (numbers, words, arrays) are drawn evenly.

use std::path::Path;

use anyhow::{Result, anyhow};
use plotters::prelude::*;

use crate::app::sweep::grid::{CellRuns, Grid, GridRow};

/// Whether the grid has a figure: one or two varied keys.
pub fn drawable(g: &Grid) -> bool {
    (1..=2).contains(&g.axes.len())
}

/// The colour of a success rate: red (0) through pale yellow (0.5) to green (1).
fn rate_colour(rate: f64) -> RGBColor {
    let r = rate.clamp(0.0, 1.0);
    let mix = |a: f64, b: f64, s: f64| (a + (b - a) * s) as u8;
    if r < 0.5 {
        RGBColor(mix(215.0, 250.0, 2.0 * r), mix(48.0, 240.0, 2.0 * r), mix(39.0, 170.0, 2.0 * r))
    } else {
        RGBColor(mix(250.0, 26.0, 2.0 * r - 1.0), mix(240.0, 152.0, 2.0 * r - 1.0), mix(170.0, 80.0, 2.0 * r - 1.0))
    }
}

/// Writes the figure of `controller`'s rows of `g` to `path`.
pub fn render(path: &Path, g: &Grid, controller: &str) -> Result<()> {
    let rows: Vec<&GridRow> = g.rows.iter().filter(|r| r.stats.controller == controller).collect();
    let err = |e: DrawingAreaErrorKind<_>| anyhow!("drawing {}: {e:?}", path.display());
    let per = match &g.runs {
        CellRuns::Seeds(s) => format!("{} seeds per cell", s.len()),
        CellRuns::MonteCarlo(n) => format!("{n} Monte Carlo starts per cell"),
    };
    let title = format!("{}: success of {controller}, % with its 95% Wilson interval ({per})", g.scenario);
    match g.axes.as_slice() {
        [x] => {
            let root = SVGBackend::new(path, (720, 440)).into_drawing_area();
            root.fill(&WHITE).map_err(err)?;
            let n = x.values.len();
            let mut chart = ChartBuilder::on(&root)
                .caption(&title, ("sans-serif", 18))
                .margin(14)
                .x_label_area_size(40)
                .y_label_area_size(50)
                .build_cartesian_2d(-0.5..(n as f64 - 0.5), 0.0..1.05)
                .map_err(err)?;
            let labels = x.values.clone();
            chart
                .configure_mesh()
                .x_labels(n)
                .x_label_formatter(&|v| labels.get(v.round() as usize).filter(|_| (v - v.round()).abs() < 1e-6).cloned().unwrap_or_default())
                .x_desc(x.key.as_str())
                .y_desc("success rate (95% Wilson interval)")
                .label_style(("sans-serif", 11))
                .draw()
                .map_err(err)?;
            let points: Vec<(f64, f64)> = rows.iter().map(|r| (x.values.iter().position(|v| *v == r.values[0]).unwrap_or(0) as f64, r.stats.success_rate)).collect();
            chart.draw_series(LineSeries::new(points.clone(), BLUE.stroke_width(2))).map_err(err)?;
            for (r, p) in rows.iter().zip(&points) {
                chart.draw_series(std::iter::once(PathElement::new(vec![(p.0, r.stats.wilson_95.0), (p.0, r.stats.wilson_95.1)], BLUE.stroke_width(1)))).map_err(err)?;
            }
            chart.draw_series(points.iter().map(|p| Circle::new(*p, 4, BLUE.filled()))).map_err(err)?;
            root.present().map_err(err)?;
        }
        [x, y] => {
            let (nx, ny) = (x.values.len(), y.values.len());
            let root = SVGBackend::new(path, ((160 + 90 * nx).clamp(480, 1600) as u32, (140 + 56 * ny).clamp(320, 1200) as u32)).into_drawing_area();
            root.fill(&WHITE).map_err(err)?;
            let mut chart = ChartBuilder::on(&root)
                .caption(&title, ("sans-serif", 16))
                .margin(14)
                .x_label_area_size(40)
                .y_label_area_size(70)
                .build_cartesian_2d(-0.5..(nx as f64 - 0.5), -0.5..(ny as f64 - 0.5))
                .map_err(err)?;
            let (xl, yl) = (x.values.clone(), y.values.clone());
            let at = |labels: &[String], v: f64| labels.get(v.round() as usize).filter(|_| (v - v.round()).abs() < 1e-6).cloned().unwrap_or_default();
            chart
                .configure_mesh()
                .disable_mesh()
                .x_labels(nx)
                .y_labels(ny)
                .x_label_formatter(&|v| at(&xl, *v))
                .y_label_formatter(&|v| at(&yl, *v))
                .x_desc(x.key.as_str())
                .y_desc(y.key.as_str())
                .label_style(("sans-serif", 11))
                .draw()
                .map_err(err)?;
            for r in &rows {
                let i = x.values.iter().position(|v| *v == r.values[0]).unwrap_or(0) as f64;
                let j = y.values.iter().position(|v| *v == r.values[1]).unwrap_or(0) as f64;
                chart.draw_series(std::iter::once(Rectangle::new([(i - 0.5, j - 0.5), (i + 0.5, j + 0.5)], rate_colour(r.stats.success_rate).filled()))).map_err(err)?;
                let text = format!("{:.0}%", 100.0 * r.stats.success_rate);
                let interval = format!("[{:.0}, {:.0}]", 100.0 * r.stats.wilson_95.0, 100.0 * r.stats.wilson_95.1);
                let style =
                    TextStyle::from(("sans-serif", 13).into_font()).pos(plotters::style::text_anchor::Pos::new(plotters::style::text_anchor::HPos::Center, plotters::style::text_anchor::VPos::Center));
                chart.draw_series(std::iter::once(Text::new(text, (i, j + 0.12), style.clone()))).map_err(err)?;
                chart.draw_series(std::iter::once(Text::new(interval, (i, j - 0.18), style.color(&BLACK.mix(0.7))))).map_err(err)?;
            }
            root.present().map_err(err)?;
        }
        _ => return Err(anyhow!("a grid figure has one or two varied keys, this grid has {}", g.axes.len())),
    }
    Ok(())
}
