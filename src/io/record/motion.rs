//! Where a run is, drawn in its view: the whole path (static), the point at the time cursor, the
//! nonholonomic vehicle's heading, and the rigid body's attitude.

use anyhow::Result;
use rerun::components::Radius;
use rerun::{Arrows2D, Arrows3D, Boxes3D, Color, FillMode, Points2D, Points3D, RecordingStream, TimeColumn, Transform3D};

use super::series::{entity, time_columns};
use super::world::{ORDER_PATH, ORDER_POINT, color, log_strips};
use crate::example::scene::{Rgba, SceneDim};
use crate::simulation::trace::Trace;

/// Length of the heading arrow, in scene units (the vehicles' scenes span a few units).
const HEADING_LENGTH: f32 = 0.4;

/// A position the viewer can draw (a NaN would spoil the view's bounds).
pub(super) fn finite(p: &[f32; 3]) -> bool {
    p.iter().all(|x| x.is_finite())
}

/// The whole trajectory as one static strip, so the run is visible at any time cursor; thinned
/// to about `points` points if given (keeping the last).
pub(super) fn log_path(rec: &RecordingStream, dim: SceneDim, trace: &Trace, tint: Rgba, points: Option<usize>) -> Result<()> {
    let every = points.map_or(1, |p| trace.position.len().div_ceil(p.max(1)).max(1));
    let n = trace.position.len();
    let finite: Vec<[f32; 3]> = trace.position.iter().enumerate().filter(|(k, _)| k % every == 0 || k + 1 == n).map(|(_, p)| *p).filter(finite).collect();
    let radius = Radius::new_ui_points(1.25);
    log_strips(rec, &entity(&trace.controller, "path"), dim, &[finite], radius, color(tint), ORDER_PATH)
}

/// The state at the time cursor: positions over time, radius and colour static.
pub(super) fn log_point(rec: &RecordingStream, dim: SceneDim, trace: &Trace, tint: Rgba) -> Result<()> {
    let path = entity(&trace.controller, "point");
    let keep: Vec<usize> = (0..trace.len()).filter(|&k| finite(&trace.position[k])).collect();
    let t: Vec<f64> = keep.iter().map(|&k| trace.t[k]).collect();
    let j: Vec<i64> = keep.iter().map(|&k| trace.j[k]).collect();
    let times = time_columns(&t, &j);
    let radius = [Radius::new_ui_points(6.0)];
    match dim {
        SceneDim::Two => {
            let style = Points2D::update_fields().with_radii(radius).with_colors([color(tint)]).with_draw_order(ORDER_POINT);
            rec.log_static(path.as_str(), &style)?;
            let positions = keep.iter().map(|&k| [trace.position[k][0], trace.position[k][1]]);
            let columns = Points2D::update_fields().with_positions(positions).columns_of_unit_batches()?;
            rec.send_columns(path.as_str(), times, columns)?;
        }
        SceneDim::Three => {
            rec.log_static(path.as_str(), &Points3D::update_fields().with_radii(radius).with_colors([color(tint)]))?;
            let positions = keep.iter().map(|&k| trace.position[k]);
            let columns = Points3D::update_fields().with_positions(positions).columns_of_unit_batches()?;
            rec.send_columns(path.as_str(), times, columns)?;
        }
    }
    Ok(())
}

/// The heading at the time cursor: an arrow of fixed length from the vehicle's position.
pub(super) fn log_heading(rec: &RecordingStream, dim: SceneDim, trace: &Trace, heading: &[[f32; 3]], tint: Rgba) -> Result<()> {
    let path = entity(&trace.controller, "heading");
    let keep: Vec<usize> = (0..trace.len()).filter(|&k| finite(&trace.position[k]) && finite(&heading[k])).collect();
    let t: Vec<f64> = keep.iter().map(|&k| trace.t[k]).collect();
    let j: Vec<i64> = keep.iter().map(|&k| trace.j[k]).collect();
    let times = time_columns(&t, &j);
    let arrow = |k: usize| {
        let h = heading[k];
        let n = (h[0] * h[0] + h[1] * h[1] + h[2] * h[2]).sqrt().max(f32::EPSILON);
        h.map(|x| x * HEADING_LENGTH / n)
    };
    let radius = [Radius::new_ui_points(1.5)];
    match dim {
        SceneDim::Two => {
            let style = Arrows2D::update_fields().with_radii(radius).with_colors([color(tint)]).with_draw_order(ORDER_POINT);
            rec.log_static(path.as_str(), &style)?;
            let columns = Arrows2D::update_fields()
                .with_vectors(keep.iter().map(|&k| [arrow(k)[0], arrow(k)[1]]))
                .with_origins(keep.iter().map(|&k| [trace.position[k][0], trace.position[k][1]]))
                .columns_of_unit_batches()?;
            rec.send_columns(path.as_str(), times, columns)?;
        }
        SceneDim::Three => {
            let style = Arrows3D::update_fields().with_radii(radius).with_colors([color(tint)]);
            rec.log_static(path.as_str(), &style)?;
            let columns = Arrows3D::update_fields().with_vectors(keep.iter().map(|&k| arrow(k))).with_origins(keep.iter().map(|&k| trace.position[k])).columns_of_unit_batches()?;
            rec.send_columns(path.as_str(), times, columns)?;
        }
    }
    Ok(())
}

/// The rigid body at the origin of its run's own view: a flat box and its body axes (x red, y green,
/// z blue), rotated by the attitude over time.
pub(super) fn log_body(rec: &RecordingStream, c: &str, times: &[TimeColumn; 2], attitude: &[[[f32; 3]; 3]], tint: Rgba) -> Result<()> {
    let body = entity(c, "body");
    let transform = Transform3D::update_fields().with_many_mat3x3(attitude.iter().map(columns)).columns_of_unit_batches()?;
    rec.send_columns(body.as_str(), times.clone(), transform)?;
    let shell = Boxes3D::from_half_sizes([(0.5, 0.35, 0.15)]).with_colors([color([tint[0], tint[1], tint[2], 110])]).with_fill_mode(FillMode::TransparentFillMajorWireframe);
    rec.log_static(format!("{body}/box"), &shell)?;
    let axes = Arrows3D::from_vectors([[0.8, 0.0, 0.0], [0.0, 0.6, 0.0], [0.0, 0.0, 0.4]]).with_colors([Color::from_rgb(230, 40, 40), Color::from_rgb(40, 200, 40), Color::from_rgb(40, 90, 240)]);
    rec.log_static(format!("{body}/axes"), &axes)?;
    Ok(())
}

/// Rerun builds a `Mat3x3` from an array of columns; the trace holds rows.
fn columns(rows: &[[f32; 3]; 3]) -> [[f32; 3]; 3] {
    [0, 1, 2].map(|col| [rows[0][col], rows[1][col], rows[2][col]])
}

#[cfg(test)]
mod tests {
    use super::super::fixtures::{arc_trace, circle_scene};
    use super::super::{RecordOptions, inspect, write_recording};
    use super::*;
    use crate::simulation::trace::{Event, EventKind};

    #[test]
    fn the_heading_is_an_arrow_over_time_and_collisions_are_marked() {
        let mut tr = arc_trace("hybrid", 40, 0.0, 1.0);
        tr.heading = Some((0..40).map(|k| [(k as f32).cos(), (k as f32).sin(), 0.0]).collect());
        tr.events.push(Event { t: 4.0, j: 1, position: [0.5, 0.5, 0.0], kind: EventKind::Collision });
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("vehicle.rrd");
        write_recording(&path, "vehicle", &circle_scene(), &[tr], &RecordOptions::default()).unwrap();
        let info = inspect(&path).unwrap();
        let heading = info.entity("/hybrid/heading").expect("heading arrows");
        assert_eq!(heading.rows_on_t, 40);
        assert!(heading.archetypes.iter().any(|a| a == "Arrows2D"), "{:?}", heading.archetypes);
        assert!(info.entity("/hybrid/collisions").is_some_and(|e| e.static_rows >= 1));
        // One more event row on t (the collision) than the fixture's two.
        assert_eq!(info.entity("/hybrid/events").unwrap().rows_on_t, 3);
    }

    #[test]
    fn attitude_rows_become_rerun_columns() {
        let rows = [[1.0, 2.0, 3.0], [4.0, 5.0, 6.0], [7.0, 8.0, 9.0]];
        let m = rerun::datatypes::Mat3x3::from(columns(&rows));
        for (i, row) in rows.iter().enumerate() {
            for (k, x) in row.iter().enumerate() {
                assert_eq!(m.get(i, k), *x, "entry ({i}, {k})");
            }
        }
    }
}
