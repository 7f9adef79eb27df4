//! The noise sweep's SVG figure (plotters): on the left the q-jumps per run against the noise
//! level, one line per δ (median, with the 90th percentile dashed; a log scale, on which a count
//! of 0 is drawn at 0.5), on the right the success rate with its 95% Wilson interval.

use std::path::Path;

use anyhow::{Result, anyhow};
use plotters::prelude::*;

use crate::app::sweep::noise::NoiseSweep;

/// A colour per δ, from the widest hysteresis (dark blue) to the narrowest (red).
fn shade(k: usize, n: usize) -> RGBColor {
    let s = if n <= 1 { 0.0 } else { k as f64 / (n - 1) as f64 };
    RGBColor((38.0 + 182.0 * s) as u8, (139.0 - 89.0 * s) as u8, (210.0 - 163.0 * s) as u8)
}

/// Writes the figure of `s` to `path`.
pub fn render(path: &Path, s: &NoiseSweep) -> Result<()> {
    let root = SVGBackend::new(path, (1000, 440)).into_drawing_area();
    let err = |e: DrawingAreaErrorKind<_>| anyhow!("drawing {}: {e:?}", path.display());
    root.fill(&WHITE).map_err(err)?;
    let title = format!("{}: {} noise held {} s, {} runs per point (hybrid law)", s.scenario, s.kind, s.hold, s.cells.first().map_or(0, |c| c.runs));
    let root = root.titled(&title, ("sans-serif", 20)).map_err(err)?;
    let (left, right) = root.split_horizontally(500);
    let x_max = s.levels.iter().copied().fold(0.0, f64::max).max(1e-6) * 1.05;
    let floor = |v: f64| v.max(0.5);
    let y_max = s.cells.iter().map(|c| floor(c.jumps_p90)).fold(1.0, f64::max) * 2.0;
    let mut chart = ChartBuilder::on(&left)
        .caption("q-jumps per run (median; p90 dashed)", ("sans-serif", 16))
        .margin(12)
        .x_label_area_size(34)
        .y_label_area_size(50)
        .build_cartesian_2d(0.0..x_max, (0.4..y_max).log_scale())
        .map_err(err)?;
    chart.configure_mesh().x_desc("noise level (budget of p~_L and p~_M)").y_desc("q-jumps (0 at 0.5)").label_style(("sans-serif", 11)).draw().map_err(err)?;
    let n = s.deltas.len();
    for (k, &delta) in s.deltas.iter().enumerate() {
        let color = shade(k, n);
        let cells: Vec<_> = s.cells.iter().filter(|c| c.delta == delta).collect();
        let median: Vec<(f64, f64)> = cells.iter().map(|c| (c.level, floor(c.jumps_median))).collect();
        let p90: Vec<(f64, f64)> = cells.iter().map(|c| (c.level, floor(c.jumps_p90))).collect();
        chart
            .draw_series(LineSeries::new(median.clone(), color.stroke_width(2)))
            .map_err(err)?
            .label(format!("delta = {delta}"))
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 14, y)], color.stroke_width(2)));
        chart.draw_series(median.iter().map(|p| Circle::new(*p, 4, color.filled()))).map_err(err)?;
        chart.draw_series(DashedLineSeries::new(p90, 5, 4, color.stroke_width(1))).map_err(err)?;
    }
    chart.configure_series_labels().position(SeriesLabelPosition::UpperLeft).background_style(WHITE.mix(0.8)).border_style(BLACK).label_font(("sans-serif", 11)).draw().map_err(err)?;

    let mut chart = ChartBuilder::on(&right)
        .caption("success rate (95% Wilson interval)", ("sans-serif", 16))
        .margin(12)
        .x_label_area_size(34)
        .y_label_area_size(40)
        .build_cartesian_2d(0.0..x_max, 0.0..1.05)
        .map_err(err)?;
    chart.configure_mesh().x_desc("noise level").y_desc("success").label_style(("sans-serif", 11)).draw().map_err(err)?;
    for (k, &delta) in s.deltas.iter().enumerate() {
        let color = shade(k, n);
        // A small horizontal offset per δ so that equal rates do not hide each other.
        let dx = x_max * 0.006 * (k as f64 - (n as f64 - 1.0) / 2.0);
        let cells: Vec<_> = s.cells.iter().filter(|c| c.delta == delta).collect();
        let rate: Vec<(f64, f64)> = cells.iter().map(|c| (c.level + dx, c.success_rate)).collect();
        chart
            .draw_series(LineSeries::new(rate.clone(), color.stroke_width(2)))
            .map_err(err)?
            .label(format!("delta = {delta}"))
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 14, y)], color.stroke_width(2)));
        for c in cells {
            let x = c.level + dx;
            chart.draw_series(std::iter::once(PathElement::new(vec![(x, c.wilson_95.0), (x, c.wilson_95.1)], color.stroke_width(1)))).map_err(err)?;
        }
        chart.draw_series(rate.iter().map(|p| Circle::new(*p, 4, color.filled()))).map_err(err)?;
    }
    chart.configure_series_labels().position(SeriesLabelPosition::LowerLeft).background_style(WHITE.mix(0.8)).border_style(BLACK).label_font(("sans-serif", 11)).draw().map_err(err)?;
    root.present().map_err(err)?;
    Ok(())
}
