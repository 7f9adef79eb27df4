//! Each example's figure laid out as the paper draws it (Section 4, Figs. 1-5), so that a reader
//! can hold it next to the paper's: the hybrid law in red and its baseline in blue (the paper's
//! colours), the space on the left (a 3D view of S1 × time, the plane with the level sets of V_q,
//! a wireframe sphere, or three spheres for the columns of R), θ against time beside it with time
//! running upwards (below, for SO(3)). Other examples get the view of their projection.

use std::path::Path;

use anyhow::{Result, anyhow};
use plotters::prelude::*;

use super::figures::{Area, draw_scene, window};
use crate::example::scene::{PAPER_BLUE, PAPER_RED, Projection, cylinder_wireframe, paper_pair, sphere_wireframe};
use crate::simulation::scenario::Prepared;
use crate::simulation::trace::Trace;

/// The paper's red, for the hybrid law.
pub const RED: RGBColor = RGBColor(PAPER_RED[0], PAPER_RED[1], PAPER_RED[2]);
/// The paper's blue, for the baseline it is compared with.
pub const BLUE: RGBColor = RGBColor(PAPER_BLUE[0], PAPER_BLUE[1], PAPER_BLUE[2]);
/// The level sets of V_q and the wireframes.
pub const GREY: RGBColor = RGBColor(150, 150, 150);
/// θ_1, θ_2, θ_3 (Fig. 3's three colours).
pub const THETA: [RGBColor; 4] = [RGBColor(211, 54, 130), RGBColor(42, 161, 152), RGBColor(203, 75, 22), RGBColor(108, 113, 196)];

/// A colour as the SVG writes it (`#RRGGBB`), for tests that read the figures back.
pub fn hex(c: RGBColor) -> String {
    format!("#{:02X}{:02X}{:02X}", c.0, c.1, c.2)
}

pub use crate::example::scene::PaperLayout as Layout;

/// The paper's figure number (for the paper's five examples), layout and caption (in our words)
/// of an example's figure; the layout is the one its recordings' tab has (`Prepared::paper_layout`).
pub fn layout(p: &Prepared) -> (Option<u8>, Layout, &'static str) {
    let kind = p.paper_layout();
    let (number, caption) = match p.config.example.as_str() {
        "circle" => (
            Some(1),
            "Global stabilization of p* on S1 under an unknown switching control direction: both trajectories on the cylinder S1 × [0, T] (hybrid law red, non-hybrid law blue, the target's line dashed), and θ1 against time beside it.",
        ),
        "holonomic" => (
            Some(2),
            "Target seeking around an obstacle with unknown control gains: both paths in the plane over the level sets of V_q (dashed), arrows in the direction of travel; θ1 against time beside it (θ2 = 1 is constant).",
        ),
        "sphere" => (Some(3), "Global stabilization of p* = (0, 0, 1) on S2 under persistently switching unknown directions: both trajectories on the sphere, and θ1, θ2, θ3 against time beside it."),
        "so3" => (Some(4), "The rigid body on SO(3): one sphere per column of R with both trajectories of that column, the initial and target columns as arrows; θ1, θ2, θ3 against time below."),
        "nonholonomic" => {
            (Some(5), "The nonholonomic vehicle around the obstacle: both paths over the level sets of V_q, arrows along the heading; θ1 and the pull's magnitude |d| against time beside it.")
        }
        _ => (
            None,
            match kind {
                Layout::Columns => "The columns of R on three spheres; θ against time below.",
                Layout::Sphere => "Both trajectories on the sphere; θ against time beside it.",
                _ => "Both paths in the plane (over the level sets of V_q where the example has them); θ against time beside it.",
            },
        ),
    };
    (number, kind, caption)
}

/// The two runs the paper draws, with its colours (see `scene::paper_pair`).
fn pair(traces: &[Trace]) -> Vec<(&Trace, RGBColor)> {
    let names: Vec<&str> = traces.iter().map(|t| t.controller.as_str()).collect();
    paper_pair(&names).into_iter().filter_map(|(c, [r, g, b, _])| traces.iter().find(|t| t.controller == c).map(|t| (t, RGBColor(r, g, b)))).collect()
}

type Err = DrawingAreaErrorKind<<SVGBackend<'static> as DrawingBackend>::ErrorType>;

/// Writes `<path>`: the paper's figure of `p`'s runs.
pub fn render(path: &Path, title: &str, p: &Prepared, traces: &[Trace]) -> Result<()> {
    let (number, layout, _) = layout(p);
    let runs = pair(traces);
    if runs.is_empty() {
        return Err(anyhow!("{}: the paper's figure needs the hybrid law or its baseline among the controllers", p.name()));
    }
    let t_end = traces.iter().filter_map(|t| t.t.last().copied()).fold(0.0, f64::max).max(1e-9);
    let heading = match number {
        Some(n) => format!("As Fig. {n} of the paper: {}, seed {}", p.name(), p.config.seed),
        None => title.to_string(),
    };
    let (w, h) = if layout == Layout::Columns { (1200, 760) } else { (1000, 620) };
    let root = SVGBackend::new(path, (w, h)).into_drawing_area();
    let err = |e: Err| anyhow!("drawing {}: {e:?}", path.display());
    root.fill(&WHITE).map_err(|e| anyhow!("{e:?}"))?;
    let root = root.titled(&heading, ("sans-serif", 20)).map_err(|e| anyhow!("{e:?}"))?;
    match layout {
        Layout::Columns => {
            let (top, bottom) = root.split_vertically(440);
            let state0 = p.example.initial_state();
            let target = p.example.target_state();
            for (k, area) in top.split_evenly((1, 3)).iter().enumerate() {
                let column = |s: &[f64]| (s[3 * k], s[3 * k + 1], s[3 * k + 2]);
                let paths: Vec<(String, RGBColor, Vec<(f64, f64, f64)>)> = runs.iter().map(|(t, c)| (t.controller.clone(), *c, t.state.iter().map(|s| column(s)).collect())).collect();
                let arrows = [("initial", RGBColor(60, 60, 60), column(&state0)), ("target", RGBColor(230, 170, 0), column(&target))];
                sphere(area, &format!("column {} of R (p{}-p{})", k + 1, 3 * k + 1, 3 * k + 3), &paths, &arrows, true).map_err(err)?;
            }
            theta_against_time(&bottom, runs[0].0, t_end).map_err(err)?;
        }
        _ => {
            let (left, right) = root.split_horizontally(w as i32 * 62 / 100);
            match layout {
                Layout::Cylinder => cylinder(&left, &runs, p, t_end).map_err(err)?,
                Layout::Sphere => {
                    let paths: Vec<(String, RGBColor, Vec<(f64, f64, f64)>)> =
                        runs.iter().map(|(t, c)| (t.controller.clone(), *c, t.position.iter().map(|q| (q[0] as f64, q[1] as f64, q[2] as f64)).collect())).collect();
                    let target = p.example.display(&p.example.target_state());
                    let arrows = [("p*", RGBColor(230, 170, 0), (target[0] as f64, target[1] as f64, target[2] as f64))];
                    sphere(&left, &format!("{} (z up)", p.shape.manifold), &paths, &arrows, false).map_err(err)?;
                }
                _ => plane(&left, &runs, p).map_err(err)?,
            }
            let pulled = traces.iter().any(|t| t.perturbation.iter().any(|d| *d > 0.0));
            if number == Some(5) && pulled {
                let (a, b) = right.split_horizontally(w as i32 * 19 / 100);
                theta_upwards(&a, runs[0].0, t_end, 1).map_err(err)?;
                magnitude_upwards(&b, &runs, t_end).map_err(err)?;
            } else {
                let shown = if layout == Layout::Sphere { runs[0].0.theta.len() } else { 1 };
                theta_upwards(&right, runs[0].0, t_end, shown).map_err(err)?;
            }
        }
    }
    root.present().map_err(|e| anyhow!("{e:?}"))?;
    Ok(())
}

/// Fig. 1: (p1, t, p2) in 3D, the cylinder's wireframe, the target's line dashed on it.
fn cylinder(area: &Area, runs: &[(&Trace, RGBColor)], p: &Prepared, t_end: f64) -> Result<(), Err> {
    let mut chart = ChartBuilder::on(area).caption("S1 × [0, T] (time upwards)", ("sans-serif", 16)).margin(10).build_cartesian_3d(-1.3..1.3, 0.0..t_end, -1.3..1.3)?;
    chart.with_projection(|mut pb| {
        pb.yaw = 0.6;
        pb.pitch = 0.25;
        pb.scale = 0.85;
        pb.into_matrix()
    });
    chart.configure_axes().label_style(("sans-serif", 11)).max_light_lines(0).draw()?;
    // The wireframe has z up to 1; the chart's second axis is time.
    let (rings, rulings) = cylinder_wireframe(1.0);
    let lift = |line: &Vec<[f32; 3]>| line.iter().map(|q| (q[0] as f64, q[2] as f64 * t_end, q[1] as f64)).collect::<Vec<_>>();
    for line in &rings {
        chart.draw_series(LineSeries::new(lift(line), GREY.stroke_width(1)))?;
    }
    for line in &rulings {
        chart.draw_series(LineSeries::new(lift(line), GREY.mix(0.5).stroke_width(1)))?;
    }
    let target = p.example.display(&p.example.target_state());
    let (tx, ty) = (target[0] as f64, target[1] as f64);
    chart
        .draw_series(DashedLineSeries::new(vec![(tx, 0.0, ty), (tx, t_end, ty)], 8, 6, BLACK.stroke_width(2)))?
        .label("target p*")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 14, y)], BLACK.stroke_width(2)));
    for (t, c) in runs {
        let pts: Vec<(f64, f64, f64)> = t.t.iter().zip(&t.position).map(|(s, q)| (q[0] as f64, *s, q[1] as f64)).filter(|p| p.0.is_finite() && p.2.is_finite()).collect();
        let c = *c;
        chart.draw_series(LineSeries::new(pts, c.stroke_width(2)))?.label(t.controller.clone()).legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 14, y)], c.stroke_width(2)));
    }
    chart.configure_series_labels().position(SeriesLabelPosition::UpperLeft).background_style(WHITE.mix(0.8)).border_style(BLACK).label_font(("sans-serif", 12)).draw()?;
    Ok(())
}

/// Figs. 2 and 5: the paths in the plane over the level sets of V_{q(0)} (dashed), the obstacle
/// and the target, arrows along each path (the heading where the trace has one, else the
/// direction of travel).
fn plane(area: &Area, runs: &[(&Trace, RGBColor)], p: &Prepared) -> Result<(), Err> {
    let scene = p.scene();
    let (x0, x1, y0, y1) = window(Projection::Plane, &scene, runs.iter().map(|(t, _)| *t));
    let q0 = p.config.q0;
    let mut chart = ChartBuilder::on(area)
        .caption(format!("the plane; dashed: level sets of V_{q0}"), ("sans-serif", 16))
        .margin(10)
        .x_label_area_size(26)
        .y_label_area_size(36)
        .build_cartesian_2d(x0..x1, y0..y1)?;
    chart.configure_mesh().disable_mesh().x_desc("z1").y_desc("z2").light_line_style(TRANSPARENT).label_style(("sans-serif", 11)).draw()?;
    // The level sets, from the example's own family (none if it has no planar states).
    for line in p.level_sets((x0, x1), (y0, y1), 140) {
        chart.draw_series(DashedLineSeries::new(line, 5, 4, GREY.stroke_width(1)))?;
    }
    draw_scene(&mut chart, Projection::Plane, &scene)?;
    let arrow = (x1 - x0) * 0.025;
    for (t, c) in runs {
        let c = *c;
        let pts: Vec<(f64, f64)> = t.position.iter().map(|q| (q[0] as f64, q[1] as f64)).filter(|q| q.0.is_finite() && q.1.is_finite()).collect();
        chart.draw_series(LineSeries::new(pts.clone(), c.stroke_width(2)))?.label(t.controller.clone()).legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 14, y)], c.stroke_width(2)));
        // Ten arrows, evenly over the samples.
        for k in (1..10).map(|k| k * pts.len() / 10).filter(|&k| k + 1 < pts.len()) {
            let dir = match t.heading.as_ref().and_then(|h| h.get(k)) {
                Some(h) => (h[0] as f64, h[1] as f64),
                None => (pts[k + 1].0 - pts[k - 1].0, pts[k + 1].1 - pts[k - 1].1),
            };
            let n = (dir.0 * dir.0 + dir.1 * dir.1).sqrt();
            if n > 0.0 && n.is_finite() {
                let (ux, uy) = (dir.0 / n * arrow, dir.1 / n * arrow);
                let tip = (pts[k].0 + ux, pts[k].1 + uy);
                let head = vec![tip, (pts[k].0 - 0.5 * uy, pts[k].1 + 0.5 * ux), (pts[k].0 + 0.5 * uy, pts[k].1 - 0.5 * ux)];
                chart.draw_series(std::iter::once(Polygon::new(head, c.filled())))?;
            }
        }
    }
    chart.configure_series_labels().position(SeriesLabelPosition::UpperLeft).background_style(WHITE.mix(0.85)).border_style(BLACK).label_font(("sans-serif", 12)).draw()?;
    Ok(())
}

/// Figs. 3 and 4: a wireframe unit sphere (z up) with paths on it and marked points, drawn as
/// arrows from its centre if `from_centre` (Fig. 4's columns).
fn sphere(area: &Area, caption: &str, paths: &[(String, RGBColor, Vec<(f64, f64, f64)>)], points: &[(&str, RGBColor, (f64, f64, f64))], from_centre: bool) -> Result<(), Err> {
    // Chart coordinates (x, z, y): plotters draws its second axis upwards.
    let mut chart = ChartBuilder::on(area).caption(caption, ("sans-serif", 16)).margin(10).build_cartesian_3d(-1.2..1.2, -1.2..1.2, -1.2..1.2)?;
    chart.with_projection(|mut pb| {
        pb.yaw = 0.5;
        pb.pitch = 0.3;
        pb.scale = 0.95;
        pb.into_matrix()
    });
    chart.configure_axes().label_style(("sans-serif", 10)).max_light_lines(0).draw()?;
    for line in sphere_wireframe() {
        chart.draw_series(LineSeries::new(line.iter().map(|q| (q[0] as f64, q[2] as f64, q[1] as f64)), GREY.mix(0.6).stroke_width(1)))?;
    }
    for (name, c, pts) in paths {
        let c = *c;
        let pts: Vec<(f64, f64, f64)> = pts.iter().map(|p| (p.0, p.2, p.1)).filter(|p| p.0.is_finite() && p.1.is_finite() && p.2.is_finite()).collect();
        chart.draw_series(LineSeries::new(pts, c.stroke_width(2)))?.label(name.clone()).legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 14, y)], c.stroke_width(2)));
    }
    for (name, c, to) in points {
        let c = *c;
        let tip = (to.0, to.2, to.1);
        let from = if from_centre { (0.0, 0.0, 0.0) } else { tip };
        chart.draw_series(LineSeries::new(vec![from, tip], c.stroke_width(3)))?.label(name.to_string()).legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 14, y)], c.stroke_width(3)));
        chart.draw_series(std::iter::once(Circle::new(tip, 6, c.filled())))?;
    }
    chart.configure_series_labels().position(SeriesLabelPosition::UpperLeft).background_style(WHITE.mix(0.8)).border_style(BLACK).label_font(("sans-serif", 11)).draw()?;
    Ok(())
}

/// θ_1..θ_shown against time, time upwards (the schedule is the same for every run), θ_i drawn
/// 0.06 (i - 1) to the right so that equal values stay apart (the caption says so).
fn theta_upwards(area: &Area, run: &Trace, t_end: f64, shown: usize) -> Result<(), Err> {
    let caption = if shown > 1 { "θ against time (θ_i drawn 0.06 (i - 1) to the right)" } else { "θ1 against time" };
    let mut chart = ChartBuilder::on(area).caption(caption, ("sans-serif", 14)).margin(10).x_label_area_size(26).y_label_area_size(36).build_cartesian_2d(-1.4..1.6, 0.0..t_end)?;
    chart.configure_mesh().x_desc("θ").y_desc("t (s)").light_line_style(TRANSPARENT).label_style(("sans-serif", 11)).draw()?;
    for (i, col) in run.theta.iter().enumerate().take(shown) {
        let c = THETA[i % THETA.len()];
        let dx = 0.06 * i as f64;
        chart
            .draw_series(LineSeries::new(col.iter().zip(&run.t).map(|(v, t)| (v + dx, *t)), c.stroke_width(2)))?
            .label(format!("θ{}", i + 1))
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 14, y)], c.stroke_width(2)));
    }
    chart.configure_series_labels().position(SeriesLabelPosition::UpperRight).background_style(WHITE.mix(0.8)).border_style(BLACK).label_font(("sans-serif", 11)).draw()?;
    Ok(())
}

/// Fig. 5's |d|: the pull's magnitude against time, time upwards, per run.
fn magnitude_upwards(area: &Area, runs: &[(&Trace, RGBColor)], t_end: f64) -> Result<(), Err> {
    let d_max = runs.iter().flat_map(|(t, _)| t.perturbation.iter().copied()).filter(|d| d.is_finite()).fold(0.0, f64::max).max(1e-6) * 1.1;
    let mut chart = ChartBuilder::on(area).caption("|d| against time", ("sans-serif", 14)).margin(10).x_label_area_size(26).y_label_area_size(36).build_cartesian_2d(0.0..d_max, 0.0..t_end)?;
    chart.configure_mesh().x_desc("|d|").y_desc("t (s)").x_labels(3).light_line_style(TRANSPARENT).label_style(("sans-serif", 11)).draw()?;
    for (t, c) in runs {
        chart.draw_series(LineSeries::new(t.perturbation.iter().zip(&t.t).map(|(d, s)| (*d, *s)), c.stroke_width(2)))?;
    }
    Ok(())
}

/// Fig. 4's θ1, θ2, θ3 against time (time to the right, below the spheres).
fn theta_against_time(area: &Area, run: &Trace, t_end: f64) -> Result<(), Err> {
    let mut chart = ChartBuilder::on(area)
        .caption("θ against time (θ_i drawn 0.06 (i - 1) higher)", ("sans-serif", 14))
        .margin(10)
        .x_label_area_size(26)
        .y_label_area_size(36)
        .build_cartesian_2d(0.0..t_end, -1.4..1.8)?;
    chart.configure_mesh().x_desc("t (s)").y_desc("θ").light_line_style(TRANSPARENT).label_style(("sans-serif", 11)).draw()?;
    for (i, col) in run.theta.iter().enumerate() {
        let c = THETA[i % THETA.len()];
        let dy = 0.06 * i as f64;
        chart
            .draw_series(LineSeries::new(run.t.iter().zip(col).map(|(t, v)| (*t, v + dy)), c.stroke_width(2)))?
            .label(format!("θ{}", i + 1))
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 14, y)], c.stroke_width(2)));
    }
    chart.configure_series_labels().position(SeriesLabelPosition::UpperRight).background_style(WHITE.mix(0.8)).border_style(BLACK).label_font(("sans-serif", 11)).draw()?;
    Ok(())
}
