//! One run drawn and plotted, under `/<controller>/`: the whole trajectory (`path`, static), the state
//! at the time cursor (`point`), the q-jumps (`jumps`, static) and every event (`events`), the
//! series `V`, `q`, `mu`, `distance`, `perturbation`, `theta/<i>`, `u/<i>` (1-based) and `clearance`,
//! with `theta_switch` markers, for rigid-body scenes the attitude (`body`, a transform over time,
//! with `body/box` and `body/axes`), for vehicles with a heading an arrow at the vehicle over time
//! (`heading`), entries into an obstacle (`collisions`, static), and why the run stopped
//! (`termination`, a text log at its last instant). Every sample carries both timelines of the
//! hybrid time domain: `t` (a duration) and `j` (a sequence).
//!
//! A run can also be logged piece by piece while it is computed ([`log_trace_since`]): the rows
//! gained since the last piece are appended, and the static parts (the whole path, the jump and
//! collision markers) are replaced by those of the trace so far.

use anyhow::Result;
use rerun::components::{InterpolationMode, MarkerShape, Radius};
use rerun::{
    Arrows2D, Arrows3D, Boxes3D, Color, FillMode, Points2D, Points3D, RecordingStream, Scalars, SeriesLines,
    SeriesPoints, TextLog, TimeColumn, Transform3D,
};

use super::world::{ORDER_PATH, ORDER_POINT, color, flip_y, log_points, log_strips};
use crate::scene::{Rgba, Scene, SceneDim, controller_color};
use crate::trace::{EventKind, Trace};

/// Series leaf names, shared with the blueprint that plots them.
pub(super) const V: &str = "V";
pub(super) const Q: &str = "q";
pub(super) const DISTANCE: &str = "distance";
pub(super) const CLEARANCE: &str = "clearance";
pub(super) const THETA: &str = "theta";
pub(super) const THETA_SWITCH: &str = "theta_switch";

/// Colour of q-jump markers in the scene: cyan, distinct from every controller colour and from the
/// examples' amber target.
const JUMP_COLOR: Rgba = [0, 220, 220, 255];
/// Colour of collision markers: magenta, distinct from the controllers and the q-jumps.
const COLLISION_COLOR: Rgba = [255, 0, 255, 255];
/// Length of the heading arrow, in scene units (the vehicles' scenes span a few units).
const HEADING_LENGTH: f32 = 0.4;
/// Colours of the components theta_i and u_i, by index.
const INDEXED: [Rgba; 6] = [
    [211, 54, 130, 255],
    [42, 161, 152, 255],
    [181, 137, 0, 255],
    [108, 113, 196, 255],
    [203, 75, 22, 255],
    [88, 110, 117, 255],
];

pub(super) fn entity(controller: &str, leaf: &str) -> String {
    format!("/{controller}/{leaf}")
}

/// How much of a run has been logged: its first `samples` samples and `events` events.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Logged {
    pub samples: usize,
    pub events: usize,
}

/// Logs one whole run (its columns already checked to have one value per sample), with its
/// termination.
pub(super) fn log_trace(rec: &RecordingStream, scene: &Scene, trace: &Trace) -> Result<()> {
    log_trace_since(rec, scene, trace, Logged::default(), None)?;
    log_termination(rec, trace)
}

/// Logs what `trace` gained since `from` (its samples and events after those), and the static
/// parts of the trace so far; the whole path is thinned to `path_points` points if given (a
/// live view redraws it at every piece). Returns what is now logged.
pub(super) fn log_trace_since(
    rec: &RecordingStream,
    scene: &Scene,
    trace: &Trace,
    from: Logged,
    path_points: Option<usize>,
) -> Result<Logged> {
    let c = trace.controller.as_str();
    let tint = controller_color(c);
    if scene.dim == SceneDim::Two && from == Logged::default() {
        flip_y(rec, &format!("/{c}"))?;
    }
    log_path(rec, scene.dim, trace, tint, path_points)?;
    if trace.events.len() > from.events {
        log_markers(rec, scene.dim, trace)?;
    }
    let now = Logged { samples: trace.len(), events: trace.events.len() };
    if from == Logged::default() {
        log_new(rec, scene, trace, tint)?;
    } else if now != from {
        log_new(rec, scene, &tail(trace, from), tint)?;
    }
    Ok(now)
}

/// The samples and events of `trace` after `from`, as a trace of their own.
fn tail(trace: &Trace, from: Logged) -> Trace {
    let k = from.samples.min(trace.len());
    let cut = |v: &[f64]| v[k..].to_vec();
    Trace {
        controller: trace.controller.clone(),
        t: cut(&trace.t),
        j: trace.j[k..].to_vec(),
        state: Vec::new(), // not logged
        position: trace.position[k..].to_vec(),
        attitude: trace.attitude.as_ref().map(|a| a[k..].to_vec()),
        heading: trace.heading.as_ref().map(|h| h[k..].to_vec()),
        v: cut(&trace.v),
        q: cut(&trace.q),
        mu: cut(&trace.mu),
        theta: trace.theta.iter().map(|c| cut(c)).collect(),
        u: trace.u.iter().map(|c| cut(c)).collect(),
        distance: cut(&trace.distance),
        perturbation: cut(&trace.perturbation),
        clearance: trace.clearance.as_ref().map(|c| cut(c)),
        min_clearance: trace.min_clearance,
        collisions: trace.collisions,
        events: trace.events[from.events.min(trace.events.len())..].to_vec(),
        termination: trace.termination.clone(),
        steps: trace.steps,
    }
}

/// Why the run stopped, as one text-log row at its last sample (warning if interrupted, error if
/// it ended abnormally otherwise), so that a recording says it as the summary does.
pub(super) fn log_termination(rec: &RecordingStream, trace: &Trace) -> Result<()> {
    let (t, j) = (trace.t.last().copied().unwrap_or(0.0), trace.j.last().copied().unwrap_or(0));
    let why = &trace.termination;
    let level = match why {
        w if w.is_normal() => rerun::TextLogLevel::INFO,
        crate::hybrid::Termination::Interrupted { .. } => rerun::TextLogLevel::WARN,
        _ => rerun::TextLogLevel::ERROR,
    };
    let text = format!("{}: {why} after {} solver steps", trace.controller, trace.steps);
    let log = TextLog::update_fields().with_many_text([text]).with_many_level([level]);
    rec.send_columns(entity(&trace.controller, "termination"), time_columns(&[t], &[j]), log.columns_of_unit_batches()?)?;
    Ok(())
}

/// The temporal parts of a run: series, point, heading, events, attitude.
fn log_new(rec: &RecordingStream, scene: &Scene, trace: &Trace, tint: Rgba) -> Result<()> {
    let c = trace.controller.as_str();
    log_events(rec, trace, tint)?;
    if trace.is_empty() {
        return Ok(());
    }
    let times = time_columns(&trace.t, &trace.j);
    let series = |leaf: &str, label: &str, values: &[f64], tint: Rgba, mode: InterpolationMode| {
        let style = SeriesLines::new()
            .with_colors([color(tint)])
            .with_names([format!("{c} {label}")])
            .with_widths([2.0])
            .with_interpolation_mode(mode);
        send_series(rec, &entity(c, leaf), &times, values, &style)
    };
    use InterpolationMode::{Linear, StepAfter};
    series(V, "V", &trace.v, tint, Linear)?;
    series(Q, "q", &trace.q, tint, StepAfter)?;
    series("mu", "μ", &trace.mu, tint, Linear)?;
    series(DISTANCE, "distance", &trace.distance, tint, Linear)?;
    series("perturbation", "|d|", &trace.perturbation, tint, Linear)?;
    for (i, theta) in trace.theta.iter().enumerate() {
        let leaf = format!("{THETA}/{}", i + 1);
        series(
            &leaf,
            &format!("θ{}", i + 1),
            theta,
            INDEXED[i % INDEXED.len()],
            StepAfter,
        )?;
    }
    for (i, u) in trace.u.iter().enumerate() {
        series(
            &format!("u/{}", i + 1),
            &format!("u{}", i + 1),
            u,
            INDEXED[i % INDEXED.len()],
            Linear,
        )?;
    }
    if let Some(clearance) = &trace.clearance {
        series(CLEARANCE, "clearance", clearance, tint, Linear)?;
    }
    log_point(rec, scene.dim, trace, tint)?;
    if let Some(heading) = &trace.heading {
        log_heading(rec, scene.dim, trace, heading, tint)?;
    }
    if scene.rigid_body
        && let Some(attitude) = &trace.attitude
    {
        log_body(rec, c, &times, attitude, tint)?;
    }
    Ok(())
}

fn time_columns(t: &[f64], j: &[i64]) -> [TimeColumn; 2] {
    [
        TimeColumn::new_duration_secs("t", t.iter().copied()),
        TimeColumn::new_sequence("j", j.iter().copied()),
    ]
}

/// A scalar series with its static style; non-finite values become NaN, which breaks the line
/// instead of wrecking the plot's range.
fn send_series(
    rec: &RecordingStream,
    path: &str,
    times: &[TimeColumn; 2],
    values: &[f64],
    style: &dyn rerun::AsComponents,
) -> Result<()> {
    rec.log_static(path, style)?;
    let values = values
        .iter()
        .map(|v| if v.is_finite() { *v } else { f64::NAN });
    rec.send_columns(
        path,
        times.clone(),
        Scalars::new(values).columns_of_unit_batches()?,
    )?;
    Ok(())
}

/// A position the viewer can draw (a NaN would spoil the view's bounds).
fn finite(p: &[f32; 3]) -> bool {
    p.iter().all(|x| x.is_finite())
}

/// The whole trajectory as one static strip, so the run is visible at any time cursor; thinned
/// to about `points` points if given (keeping the last).
fn log_path(rec: &RecordingStream, dim: SceneDim, trace: &Trace, tint: Rgba, points: Option<usize>) -> Result<()> {
    let every = points.map_or(1, |p| trace.position.len().div_ceil(p.max(1)).max(1));
    let n = trace.position.len();
    let finite: Vec<[f32; 3]> =
        trace.position.iter().enumerate().filter(|(k, _)| k % every == 0 || k + 1 == n).map(|(_, p)| *p).filter(finite).collect();
    let radius = Radius::new_ui_points(1.25);
    log_strips(
        rec,
        &entity(&trace.controller, "path"),
        dim,
        &[finite],
        radius,
        color(tint),
        ORDER_PATH,
    )
}

/// The state at the time cursor: positions over time, radius and colour static.
fn log_point(rec: &RecordingStream, dim: SceneDim, trace: &Trace, tint: Rgba) -> Result<()> {
    let path = entity(&trace.controller, "point");
    let keep: Vec<usize> = (0..trace.len())
        .filter(|&k| finite(&trace.position[k]))
        .collect();
    let t: Vec<f64> = keep.iter().map(|&k| trace.t[k]).collect();
    let j: Vec<i64> = keep.iter().map(|&k| trace.j[k]).collect();
    let times = time_columns(&t, &j);
    let radius = [Radius::new_ui_points(6.0)];
    match dim {
        SceneDim::Two => {
            let style = Points2D::update_fields()
                .with_radii(radius)
                .with_colors([color(tint)])
                .with_draw_order(ORDER_POINT);
            rec.log_static(path.as_str(), &style)?;
            let positions = keep
                .iter()
                .map(|&k| [trace.position[k][0], trace.position[k][1]]);
            let columns = Points2D::update_fields()
                .with_positions(positions)
                .columns_of_unit_batches()?;
            rec.send_columns(path.as_str(), times, columns)?;
        }
        SceneDim::Three => {
            rec.log_static(
                path.as_str(),
                &Points3D::update_fields()
                    .with_radii(radius)
                    .with_colors([color(tint)]),
            )?;
            let positions = keep.iter().map(|&k| trace.position[k]);
            let columns = Points3D::update_fields()
                .with_positions(positions)
                .columns_of_unit_batches()?;
            rec.send_columns(path.as_str(), times, columns)?;
        }
    }
    Ok(())
}

/// The heading at the time cursor: an arrow of fixed length from the vehicle's position.
fn log_heading(
    rec: &RecordingStream,
    dim: SceneDim,
    trace: &Trace,
    heading: &[[f32; 3]],
    tint: Rgba,
) -> Result<()> {
    let path = entity(&trace.controller, "heading");
    let keep: Vec<usize> = (0..trace.len())
        .filter(|&k| finite(&trace.position[k]) && finite(&heading[k]))
        .collect();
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
            let style = Arrows2D::update_fields()
                .with_radii(radius)
                .with_colors([color(tint)])
                .with_draw_order(ORDER_POINT);
            rec.log_static(path.as_str(), &style)?;
            let columns = Arrows2D::update_fields()
                .with_vectors(keep.iter().map(|&k| [arrow(k)[0], arrow(k)[1]]))
                .with_origins(keep.iter().map(|&k| [trace.position[k][0], trace.position[k][1]]))
                .columns_of_unit_batches()?;
            rec.send_columns(path.as_str(), times, columns)?;
        }
        SceneDim::Three => {
            let style = Arrows3D::update_fields()
                .with_radii(radius)
                .with_colors([color(tint)]);
            rec.log_static(path.as_str(), &style)?;
            let columns = Arrows3D::update_fields()
                .with_vectors(keep.iter().map(|&k| arrow(k)))
                .with_origins(keep.iter().map(|&k| trace.position[k]))
                .columns_of_unit_batches()?;
            rec.send_columns(path.as_str(), times, columns)?;
        }
    }
    Ok(())
}

/// Events as a text log over time, and theta switches also as markers on the theta plot (at 0,
/// mid-way between -1 and +1).
fn log_events(rec: &RecordingStream, trace: &Trace, tint: Rgba) -> Result<()> {
    let c = trace.controller.as_str();
    if trace.events.is_empty() {
        return Ok(());
    }
    let t: Vec<f64> = trace.events.iter().map(|e| e.t).collect();
    let j: Vec<i64> = trace.events.iter().map(|e| e.j).collect();
    let text = trace.events.iter().map(|e| match &e.kind {
        EventKind::QJump { from, to } => format!("q jump {from} → {to}"),
        EventKind::ThetaSwitch { from, to } => format!("θ switch {} → {}", signs(from), signs(to)),
        EventKind::Collision => "collision: the vehicle entered the obstacle".to_string(),
    });
    let level = |e: &crate::trace::Event| match e.kind {
        EventKind::Collision => rerun::TextLogLevel::WARN,
        _ => rerun::TextLogLevel::INFO,
    };
    let log = TextLog::update_fields()
        .with_many_text(text)
        .with_many_level(trace.events.iter().map(level))
        .with_many_color(trace.events.iter().map(|_| color(tint)));
    rec.send_columns(
        entity(c, "events"),
        time_columns(&t, &j),
        log.columns_of_unit_batches()?,
    )?;

    let switches: Vec<usize> = (0..trace.events.len())
        .filter(|&k| matches!(trace.events[k].kind, EventKind::ThetaSwitch { .. }))
        .collect();
    if !switches.is_empty() {
        let t: Vec<f64> = switches.iter().map(|&k| t[k]).collect();
        let j: Vec<i64> = switches.iter().map(|&k| j[k]).collect();
        let style = SeriesPoints::new()
            .with_colors([color(tint)])
            .with_names([format!("{c} θ switch")])
            .with_markers([MarkerShape::Diamond])
            .with_marker_sizes([5.0]);
        send_series(
            rec,
            &entity(c, THETA_SWITCH),
            &time_columns(&t, &j),
            &vec![0.0; t.len()],
            &style,
        )?;
    }
    Ok(())
}

/// q-jumps and collisions as static points in the scene (all of the trace so far).
fn log_markers(rec: &RecordingStream, dim: SceneDim, trace: &Trace) -> Result<()> {
    let c = trace.controller.as_str();
    let jumps: Vec<[f32; 3]> = trace
        .events
        .iter()
        .filter(|e| matches!(e.kind, EventKind::QJump { .. }))
        .map(|e| e.position)
        .collect();
    if !jumps.is_empty() {
        log_points(
            rec,
            &entity(c, "jumps"),
            dim,
            &jumps,
            Radius::new_ui_points(4.0),
            color(JUMP_COLOR),
            None,
        )?;
    }

    let collisions: Vec<[f32; 3]> = trace
        .events
        .iter()
        .filter(|e| matches!(e.kind, EventKind::Collision))
        .map(|e| e.position)
        .collect();
    if !collisions.is_empty() {
        log_points(
            rec,
            &entity(c, "collisions"),
            dim,
            &collisions,
            Radius::new_ui_points(7.0),
            color(COLLISION_COLOR),
            None,
        )?;
    }
    Ok(())
}

fn signs(theta: &[i8]) -> String {
    let parts: Vec<String> = theta.iter().map(|s| format!("{s:+}")).collect();
    format!("({})", parts.join(", "))
}

/// The rigid body at the origin of its run's own view: a flat box and its body axes (x red, y green,
/// z blue), rotated by the attitude over time.
fn log_body(
    rec: &RecordingStream,
    c: &str,
    times: &[TimeColumn; 2],
    attitude: &[[[f32; 3]; 3]],
    tint: Rgba,
) -> Result<()> {
    let body = entity(c, "body");
    let transform = Transform3D::update_fields()
        .with_many_mat3x3(attitude.iter().map(columns))
        .columns_of_unit_batches()?;
    rec.send_columns(body.as_str(), times.clone(), transform)?;
    let shell = Boxes3D::from_half_sizes([(0.5, 0.35, 0.15)])
        .with_colors([color([tint[0], tint[1], tint[2], 110])])
        .with_fill_mode(FillMode::TransparentFillMajorWireframe);
    rec.log_static(format!("{body}/box"), &shell)?;
    let axes = Arrows3D::from_vectors([[0.8, 0.0, 0.0], [0.0, 0.6, 0.0], [0.0, 0.0, 0.4]])
        .with_colors([
            Color::from_rgb(230, 40, 40),
            Color::from_rgb(40, 200, 40),
            Color::from_rgb(40, 90, 240),
        ]);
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
    use crate::trace::Event;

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
