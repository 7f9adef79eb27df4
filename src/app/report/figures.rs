//! One SVG figure per example in the spirit of the paper's Figs. 1-5 (plotters, no system
//! libraries): the path of every controller side by side on the example's space, and θ, q and V
//! over time below.
//!
//! Spheres (S2, and the body z-axis of SO(3)) are drawn in the orthographic view along the y-axis:
//! the target p* = (0, 0, 1) at the top of the disk, the bad point p# = (0, 0, -1) at the bottom.
//! (An azimuthal projection centred at p* would be singular exactly at p#, where the trapped
//! runs sit.)

use std::path::Path;

use anyhow::{Result, anyhow};
use plotters::prelude::*;

use crate::example::scene::{Projection, Scene, SceneItem, controller_color, square_window};
use crate::simulation::trace::Trace;

pub(super) fn rgb(c: [u8; 4]) -> RGBColor {
    RGBColor(c[0], c[1], c[2])
}

/// Where a displayed point goes in the figure.
fn project(kind: Projection, p: &[f32; 3]) -> (f64, f64) {
    match kind {
        Projection::SphereSide => (p[0] as f64, p[2] as f64),
        Projection::Plane => (p[0] as f64, p[1] as f64),
    }
}

/// The figure's square window: the sphere projection's disk, or the scene's extent in the plane.
pub(super) fn window<'a>(kind: Projection, scene: &Scene, traces: impl IntoIterator<Item = &'a Trace>) -> (f64, f64, f64, f64) {
    if kind == Projection::SphereSide {
        return (-1.15, 1.15, -1.15, 1.15);
    }
    let paths = traces.into_iter().flat_map(|t| t.position.iter().copied());
    square_window(paths.chain(scene.points()), 1.1, 0.5)
}

/// Writes the figure of one example's runs to `path`.
pub fn render(path: &Path, title: &str, kind: Projection, scene: &Scene, traces: &[Trace]) -> Result<()> {
    let n = traces.len().max(1);
    let (w, h) = (380 * n as u32 + 40, 760);
    let root = SVGBackend::new(path, (w, h)).into_drawing_area();
    let err = |e: DrawingAreaErrorKind<_>| anyhow!("drawing {}: {e:?}", path.display());
    root.fill(&WHITE).map_err(err)?;
    let root = root.titled(title, ("sans-serif", 22)).map_err(err)?;
    let (top, bottom) = root.split_vertically(420);
    let (x0, x1, y0, y1) = window(kind, scene, traces);
    for (area, tr) in top.split_evenly((1, n)).iter().zip(traces) {
        let mut chart = ChartBuilder::on(area).caption(&tr.controller, ("sans-serif", 18)).margin(12).x_label_area_size(24).y_label_area_size(34).build_cartesian_2d(x0..x1, y0..y1).map_err(err)?;
        chart.configure_mesh().disable_mesh().label_style(("sans-serif", 11)).draw().map_err(err)?;
        draw_scene(&mut chart, kind, scene).map_err(err)?;
        let color = rgb(controller_color(&tr.controller));
        let path_points: Vec<(f64, f64)> = tr.position.iter().map(|p| project(kind, p)).filter(|p| p.0.is_finite() && p.1.is_finite()).collect();
        chart.draw_series(LineSeries::new(path_points.clone(), color.stroke_width(2))).map_err(err)?.label(tr.controller.clone());
        if let Some(end) = path_points.last() {
            chart.draw_series(std::iter::once(Circle::new(*end, 5, color.filled()))).map_err(err)?;
        }
    }
    // Fig. 5 of the paper shows |d| below the vehicle: a fourth panel when a vehicle is pulled.
    let pulled = traces.iter().any(|t| t.clearance.is_some() && t.perturbation.iter().any(|d| *d > 0.0));
    let panels = bottom.split_evenly((1, if pulled { 4 } else { 3 }));
    let t_end = traces.iter().filter_map(|t| t.t.last().copied()).fold(0.0, f64::max).max(1e-9);
    // θ: the schedule is the same for every run; draw the first run's.
    if let Some(first) = traces.first() {
        let series: Vec<(String, RGBColor, Vec<(f64, f64)>)> = first
            .theta
            .iter()
            .enumerate()
            .map(|(i, col)| {
                (format!("θ{}", i + 1), [RGBColor(211, 54, 130), RGBColor(42, 161, 152), RGBColor(203, 75, 22)][i % 3], first.t.iter().copied().zip(col.iter().map(|v| v + 0.04 * i as f64)).collect())
            })
            .collect();
        time_panel(&panels[0], "θ (every run; θ_i drawn 0.04 (i - 1) higher to stay apart)", t_end, (-1.3, 2.0), series, SeriesLabelPosition::UpperRight).map_err(err)?;
    }
    let by_run = |f: &dyn Fn(&Trace) -> &Vec<f64>| -> Vec<(String, RGBColor, Vec<(f64, f64)>)> {
        traces.iter().map(|t| (t.controller.clone(), rgb(controller_color(&t.controller)), t.t.iter().copied().zip(f(t).iter().copied()).collect())).collect()
    };
    q_panel(&panels[1], t_end, traces).map_err(err)?;
    let v_max = traces.iter().flat_map(|t| t.v.iter().copied()).filter(|v| v.is_finite()).fold(0.0, f64::max).max(1e-6) * 1.05;
    time_panel(&panels[2], "V", t_end, (0.0, v_max), by_run(&|t| &t.v), SeriesLabelPosition::MiddleRight).map_err(err)?;
    if pulled {
        let d_max = traces.iter().flat_map(|t| t.perturbation.iter().copied()).filter(|v| v.is_finite()).fold(0.0, f64::max).max(1e-6) * 1.1;
        time_panel(&panels[3], "|d| (the pull)", t_end, (0.0, d_max), by_run(&|t| &t.perturbation), SeriesLabelPosition::MiddleRight).map_err(err)?;
    }
    root.present().map_err(err)?;
    Ok(())
}

pub(super) type Area<'a> = DrawingArea<SVGBackend<'a>, plotters::coord::Shift>;

/// q over time, each run offset by 0.04 so that runs in the same mode stay apart (the caption
/// says so), with a cyan marker at every q-jump (the recording's jump markers).
fn q_panel(area: &Area, t_end: f64, traces: &[Trace]) -> Result<(), DrawingAreaErrorKind<<SVGBackend<'static> as DrawingBackend>::ErrorType>> {
    let mut chart = ChartBuilder::on(area)
        .caption("q (run k drawn 0.04 k higher to stay apart; cyan: q-jumps)", ("sans-serif", 16))
        .margin(10)
        .x_label_area_size(24)
        .y_label_area_size(34)
        .build_cartesian_2d(0.0..t_end, 0.5..3.0)?;
    chart.configure_mesh().x_desc("t (s)").label_style(("sans-serif", 11)).draw()?;
    let cyan = RGBColor(0, 190, 220);
    for (k, t) in traces.iter().enumerate() {
        let color = rgb(controller_color(&t.controller));
        let dy = 0.04 * k as f64;
        let pts: Vec<(f64, f64)> = t.t.iter().copied().zip(t.q.iter().map(|q| q + dy)).collect();
        chart.draw_series(LineSeries::new(pts, color.stroke_width(2)))?.label(t.controller.clone()).legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 14, y)], color.stroke_width(2)));
        let jumps = t.events.iter().filter_map(|e| if let crate::simulation::trace::EventKind::QJump { to, .. } = e.kind { Some((e.t, to as f64 + dy)) } else { None });
        chart.draw_series(jumps.map(|p| Circle::new(p, 4, cyan.filled())))?;
    }
    chart.configure_series_labels().position(SeriesLabelPosition::UpperRight).background_style(WHITE.mix(0.8)).border_style(BLACK).label_font(("sans-serif", 11)).draw()?;
    Ok(())
}

/// A signal against time; `legend` says where its legend goes (where the data leave room).
fn time_panel(
    area: &Area,
    name: &str,
    t_end: f64,
    (lo, hi): (f64, f64),
    series: Vec<(String, RGBColor, Vec<(f64, f64)>)>,
    legend: SeriesLabelPosition,
) -> Result<(), DrawingAreaErrorKind<<SVGBackend<'static> as DrawingBackend>::ErrorType>> {
    let mut chart = ChartBuilder::on(area).caption(name, ("sans-serif", 16)).margin(10).x_label_area_size(24).y_label_area_size(34).build_cartesian_2d(0.0..t_end, lo..hi)?;
    chart.configure_mesh().x_desc("t (s)").label_style(("sans-serif", 11)).draw()?;
    for (label, color, pts) in series {
        chart.draw_series(LineSeries::new(pts, color.stroke_width(2)))?.label(label).legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 14, y)], color.stroke_width(2)));
    }
    chart.configure_series_labels().position(legend).background_style(WHITE.mix(0.8)).border_style(BLACK).label_font(("sans-serif", 11)).draw()?;
    Ok(())
}

pub(super) fn draw_scene<DB: DrawingBackend>(
    chart: &mut ChartContext<DB, Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>>,
    kind: Projection,
    scene: &Scene,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let grey = RGBColor(150, 150, 150);
    if kind == Projection::SphereSide {
        let circle = |r: f64| {
            (0..=200).map(move |k| {
                let a = 2.0 * std::f64::consts::PI * k as f64 / 200.0;
                (r * a.cos(), r * a.sin())
            })
        };
        chart.draw_series(LineSeries::new(circle(1.0), grey.stroke_width(1)))?;
        chart.draw_series(LineSeries::new(vec![(-1.0, 0.0), (1.0, 0.0)], grey.mix(0.5).stroke_width(1)))?;
        chart.draw_series(std::iter::once(Circle::new((0.0, 1.0), 6, RGBColor(230, 170, 0).filled())))?;
        chart.draw_series(std::iter::once(Text::new("p*", (0.06, 1.08), ("sans-serif", 13))))?;
        chart.draw_series(std::iter::once(Circle::new((0.0, -1.0), 6, RGBColor(60, 60, 60).filled())))?;
        chart.draw_series(std::iter::once(Text::new("p#", (0.06, -0.98), ("sans-serif", 13))))?;
        chart.draw_series(std::iter::once(Text::new("view along y (x right, z up)", (-1.1, -1.1), ("sans-serif", 11))))?;
        return Ok(());
    }
    for item in &scene.items {
        match item {
            SceneItem::Polygon { points, .. } => {
                let pts: Vec<(f64, f64)> = points.iter().map(|p| (p[0] as f64, p[1] as f64)).collect();
                chart.draw_series(std::iter::once(Polygon::new(pts, RGBColor(120, 120, 120).mix(0.6).filled())))?;
            }
            SceneItem::Curve { points, dashed, .. } => {
                let pts: Vec<(f64, f64)> = points.iter().map(|p| (p[0] as f64, p[1] as f64)).collect();
                let style = if *dashed { grey.mix(0.6).stroke_width(1) } else { grey.stroke_width(1) };
                chart.draw_series(LineSeries::new(pts, style))?;
            }
            SceneItem::Marker { position, label, color, .. } => {
                let at = (position[0] as f64, position[1] as f64);
                chart.draw_series(std::iter::once(Circle::new(at, 5, rgb(*color).filled())))?;
                chart.draw_series(std::iter::once(Text::new(label.clone(), at, ("sans-serif", 12))))?;
            }
            SceneItem::Sphere { .. } => {}
        }
    }
    Ok(())
}
