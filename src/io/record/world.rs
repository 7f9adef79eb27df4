//! The static scene under `/world/`: the manifold, the target p*, the bad point p#, obstacles.
//! Logged once as static data, so it is visible at every instant of every timeline.
//!
//! Units: a `Curve`'s `width`, a `Marker`'s `radius` and a `Sphere`'s `radius` are in scene units;
//! the runs' paths and points are in UI points, so they stay visible whatever the scene's size.

use anyhow::Result;
use rerun::components::Radius;
use rerun::{Color, Ellipsoids3D, FillMode, LineStrips2D, LineStrips3D, Points2D, Points3D, RecordingStream, Transform3D, ViewCoordinates};

use crate::example::scene::{Rgba, Scene, SceneDim, SceneItem};

/// 2D draw orders (higher is drawn on top): fills under curves under paths under markers.
const ORDER_FILL: f32 = 5.0;
const ORDER_CURVE: f32 = 10.0;
pub(super) const ORDER_PATH: f32 = 20.0;
const ORDER_JUMP: f32 = 25.0;
const ORDER_MARKER: f32 = 30.0;
pub(super) const ORDER_POINT: f32 = 40.0;

/// Alpha of a polygon's fill at most, so that paths crossing an obstacle stay visible.
const FILL_ALPHA_MAX: u8 = 90;
/// Scanlines of a polygon's fill (2D views have no filled-polygon primitive).
const FILL_ROWS: usize = 80;
/// Markers darker than this (luminance, 0 to 255) get their label in a lighter shade.
const DARK: f32 = 110.0;
/// Alpha of a sphere's great circles at least.
const WIRE_ALPHA_MIN: u8 = 110;
/// Margin around the 2D framing, as a fraction of the scene's larger side.
const FRAME_MARGIN: f32 = 0.08;
/// Dashes along a dashed curve.
const DASHES: usize = 60;

pub(super) fn color(c: Rgba) -> Color {
    Color::from_unmultiplied_rgba(c[0], c[1], c[2], c[3])
}

/// Logs the scene's static items, and the conventions of the views they are drawn in. `paths` are
/// the runs' trajectories, which the 2D framing must include too.
pub(crate) fn log_world<'a>(rec: &RecordingStream, scene: &Scene, paths: impl Iterator<Item = &'a [f32; 3]>) -> Result<()> {
    match scene.dim {
        SceneDim::Three => rec.log_static("/", &ViewCoordinates::RIGHT_HAND_Z_UP())?,
        SceneDim::Two => {
            flip_y(rec, "/world")?;
            log_frame(rec, scene, paths)?;
        }
    }
    for item in &scene.items {
        log_item(rec, scene.dim, item)?;
    }
    Ok(())
}

/// 2D views fit their content exactly, which cuts markers and labels at the border in half and
/// frames each run differently. An invisible rectangle around the scene and every path, with a
/// margin, gives every run's view the same framing with room around it.
fn log_frame<'a>(rec: &RecordingStream, scene: &Scene, paths: impl Iterator<Item = &'a [f32; 3]>) -> Result<()> {
    let mut corners: Vec<[f32; 3]> = Vec::new();
    for item in &scene.items {
        match item {
            SceneItem::Curve { points, .. } | SceneItem::Polygon { points, .. } => corners.extend(points),
            SceneItem::Marker { position, .. } => corners.push(*position),
            SceneItem::Sphere { radius: r, .. } => corners.extend([[-r, -r, 0.0], [*r, *r, 0.0]]),
        }
    }
    corners.extend(paths);
    let finite = corners.iter().filter(|p| p[0].is_finite() && p[1].is_finite());
    let (lo, hi) = finite.fold(([f32::INFINITY; 2], [f32::NEG_INFINITY; 2]), |(lo, hi), p| ([lo[0].min(p[0]), lo[1].min(p[1])], [hi[0].max(p[0]), hi[1].max(p[1])]));
    if lo[0] > hi[0] || lo[1] > hi[1] {
        return Ok(());
    }
    let margin = FRAME_MARGIN * (hi[0] - lo[0]).max(hi[1] - lo[1]).max(1e-3);
    let (x0, y0, x1, y1) = (lo[0] - margin, lo[1] - margin, hi[0] + margin, hi[1] + margin);
    // A strip, not two points: the viewer frames a point cloud with a wide extra margin.
    let frame = LineStrips2D::new([[[x0, y0], [x1, y0], [x1, y1], [x0, y1], [x0, y0]]]).with_colors([Color::from_unmultiplied_rgba(0, 0, 0, 0)]).with_radii([Radius::new_ui_points(0.0)]);
    rec.log_static("/world/frame", &frame)?;
    Ok(())
}

/// 2D views draw +y downwards (image convention); a reflection at the top of each subtree puts +y
/// up as in the paper's figures. Labels and radii are screen-space and unaffected.
pub(crate) fn flip_y(rec: &RecordingStream, entity: &str) -> Result<()> {
    rec.log_static(entity, &Transform3D::from_scale([1.0, -1.0, 1.0]))?;
    Ok(())
}

fn log_item(rec: &RecordingStream, dim: SceneDim, item: &SceneItem) -> Result<()> {
    match item {
        SceneItem::Curve { name, points, color: c, width, dashed } => {
            let strips = if *dashed { dashes(points, DASHES) } else { vec![points.clone()] };
            let radius = Radius::new_scene_units(width / 2.0);
            log_strips(rec, &path(name), dim, &strips, radius, color(*c), ORDER_CURVE)
        }
        SceneItem::Marker { name, position, color: c, radius, label } => {
            let radius = if *radius > 0.0 { Radius::new_scene_units(*radius) } else { Radius::new_ui_points(5.0) };
            let at = path(name);
            if luminance(*c) >= DARK {
                return log_points(rec, &at, dim, &[*position], radius, color(*c), Some(label));
            }
            // A label takes its point's colour, illegible on the dark label box for a dark marker:
            // the label goes on an invisible point of a lighter shade.
            log_points(rec, &at, dim, &[*position], radius, color(*c), None)?;
            let light = color(c.map(|x| x + ((255 - x) as f32 * 0.6) as u8));
            let dot = Radius::new_ui_points(0.0);
            log_points(rec, &format!("{at}/label"), dim, &[*position], dot, light, Some(label))
        }
        SceneItem::Sphere { name, radius, color: c } => match dim {
            SceneDim::Three => {
                // A fill as translucent as the scene asks, and great circles strong enough to read
                // the sphere's shape without hiding the paths on its far side.
                let fill = Ellipsoids3D::from_radii([*radius]).with_colors([color(*c)]).with_fill_mode(FillMode::Solid);
                rec.log_static(path(name), &fill)?;
                let lines = Ellipsoids3D::from_radii([*radius]).with_colors([color([c[0], c[1], c[2], c[3].max(WIRE_ALPHA_MIN)])]).with_fill_mode(FillMode::MajorWireframe);
                Ok(rec.log_static(format!("{}/wireframe", path(name)), &lines)?)
            }
            SceneDim::Two => {
                let circle = circle(*radius, 128);
                let radius = Radius::new_ui_points(1.0);
                log_strips(rec, &path(name), dim, &[circle], radius, color(*c), ORDER_CURVE)
            }
        },
        SceneItem::Polygon { name, points, color: c } => {
            let mut outline = points.clone();
            outline.extend(points.first().copied());
            let edge = Radius::new_ui_points(1.0);
            let opaque = color([c[0], c[1], c[2], 255]);
            log_strips(rec, &path(name), dim, &[outline], edge, opaque, ORDER_CURVE)?;
            let (rows, half_height) = scanlines(points, FILL_ROWS);
            let fill = color([c[0], c[1], c[2], c[3].min(FILL_ALPHA_MAX)]);
            let fill_radius = Radius::new_scene_units(half_height);
            log_strips(rec, &format!("{}/fill", path(name)), dim, &rows, fill_radius, fill, ORDER_FILL)
        }
    }
}

fn luminance(c: Rgba) -> f32 {
    0.299 * c[0] as f32 + 0.587 * c[1] as f32 + 0.114 * c[2] as f32
}

fn path(name: &str) -> String {
    format!("/world/{name}")
}

/// Logs static line strips in a 2D or 3D view (2D uses x and y only).
pub(super) fn log_strips(rec: &RecordingStream, entity: &str, dim: SceneDim, strips: &[Vec<[f32; 3]>], radius: Radius, color: Color, order: f32) -> Result<()> {
    match dim {
        SceneDim::Two => {
            let strips = strips.iter().map(|s| s.iter().map(|p| [p[0], p[1]]).collect::<Vec<_>>());
            let arch = LineStrips2D::new(strips).with_radii([radius]).with_colors([color]).with_draw_order(order);
            rec.log_static(entity, &arch)?;
        }
        SceneDim::Three => {
            let arch = LineStrips3D::new(strips.iter().cloned()).with_radii([radius]).with_colors([color]);
            rec.log_static(entity, &arch)?;
        }
    }
    Ok(())
}

/// Logs static points (with a label shown next to them, if any).
pub(super) fn log_points(rec: &RecordingStream, entity: &str, dim: SceneDim, positions: &[[f32; 3]], radius: Radius, color: Color, label: Option<&str>) -> Result<()> {
    let labels: Vec<&str> = label.into_iter().collect();
    match dim {
        SceneDim::Two => {
            let positions = positions.iter().map(|p| [p[0], p[1]]);
            let order = if label.is_some() { ORDER_MARKER } else { ORDER_JUMP };
            let arch = Points2D::new(positions).with_radii([radius]).with_colors([color]).with_labels(labels).with_draw_order(order);
            rec.log_static(entity, &arch)?;
        }
        SceneDim::Three => {
            let arch = Points3D::new(positions.iter().copied()).with_radii([radius]).with_colors([color]).with_labels(labels);
            rec.log_static(entity, &arch)?;
        }
    }
    Ok(())
}

/// A closed circle of radius `r` in the plane z = 0.
fn circle(r: f32, n: usize) -> Vec<[f32; 3]> {
    (0..=n)
        .map(|k| {
            let a = std::f32::consts::TAU * k as f32 / n as f32;
            [r * a.cos(), r * a.sin(), 0.0]
        })
        .collect()
}

/// Cuts a polyline into `n` dashes of equal arc length with gaps of the same length (Rerun has no
/// dashed lines).
fn dashes(points: &[[f32; 3]], n: usize) -> Vec<Vec<[f32; 3]>> {
    let dist = |a: &[f32; 3], b: &[f32; 3]| (0..3).map(|k| (a[k] - b[k]).powi(2)).sum::<f32>().sqrt();
    let total: f32 = points.windows(2).map(|w| dist(&w[0], &w[1])).sum();
    if points.len() < 2 || total <= 0.0 {
        return vec![points.to_vec()];
    }
    let step = total / (2 * n) as f32;
    let lerp = |a: &[f32; 3], b: &[f32; 3], s: f32| [0, 1, 2].map(|k| a[k] + s * (b[k] - a[k]));
    let (mut out, mut current) = (Vec::new(), vec![points[0]]);
    let (mut on, mut left) = (true, step);
    for w in points.windows(2) {
        let (mut a, b) = (w[0], w[1]);
        let mut len = dist(&a, &b);
        while len >= left {
            let cut = lerp(&a, &b, left / len);
            if on {
                current.push(cut);
                out.push(std::mem::take(&mut current));
            } else {
                current = vec![cut];
            }
            on = !on;
            len -= left;
            a = cut;
            left = step;
        }
        left -= len;
        if on {
            current.push(b);
        }
    }
    // The last dash, unless it is only rounding left over at the end.
    if on && left < step * 0.999 {
        out.push(current);
    }
    out
}

/// Horizontal segments filling a polygon (even-odd rule), `rows` of them, each as thick as the
/// spacing between rows; returns them and their half thickness.
fn scanlines(points: &[[f32; 3]], rows: usize) -> (Vec<Vec<[f32; 3]>>, f32) {
    let (lo, hi) = points.iter().fold((f32::INFINITY, f32::NEG_INFINITY), |(lo, hi), p| (lo.min(p[1]), hi.max(p[1])));
    if points.len() < 3 || hi <= lo {
        return (Vec::new(), 0.0);
    }
    let h = (hi - lo) / rows as f32;
    let z = points[0][2];
    let mut out = Vec::new();
    for k in 0..rows {
        let y = lo + (k as f32 + 0.5) * h;
        let mut xs: Vec<f32> = (0..points.len())
            .filter_map(|i| {
                let (a, b) = (points[i], points[(i + 1) % points.len()]);
                ((a[1] <= y) != (b[1] <= y)).then(|| a[0] + (y - a[1]) * (b[0] - a[0]) / (b[1] - a[1]))
            })
            .collect();
        xs.sort_by(f32::total_cmp);
        out.extend(xs.chunks_exact(2).map(|x| vec![[x[0], y, z], [x[1], y, z]]));
    }
    (out, h / 2.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scanlines_of_a_square_span_its_width() {
        let square = [[0.0, 0.0, 0.0], [2.0, 0.0, 0.0], [2.0, 1.0, 0.0], [0.0, 1.0, 0.0]];
        let (rows, half) = scanlines(&square, 10);
        assert_eq!(rows.len(), 10);
        assert!((half - 0.05).abs() < 1e-6);
        for r in &rows {
            assert_eq!((r[0][0], r[1][0]), (0.0, 2.0));
        }
    }

    #[test]
    fn scanlines_of_a_notched_shape_split_rows() {
        // A "U": rows through the notch have two segments.
        let u = [[0.0, 0.0, 0.0], [3.0, 0.0, 0.0], [3.0, 2.0, 0.0], [2.0, 2.0, 0.0], [2.0, 1.0, 0.0], [1.0, 1.0, 0.0], [1.0, 2.0, 0.0], [0.0, 2.0, 0.0]];
        let (rows, _) = scanlines(&u, 4);
        assert_eq!(rows.len(), 2 + 2 * 2);
    }

    #[test]
    fn dashes_cover_half_the_length() {
        let line = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [4.0, 0.0, 0.0]];
        let d = dashes(&line, 4);
        assert_eq!(d.len(), 4);
        let covered: f32 = d.iter().map(|s| s.last().unwrap()[0] - s[0][0]).sum();
        assert!((covered - 2.0).abs() < 1e-5, "{covered}");
    }
}
