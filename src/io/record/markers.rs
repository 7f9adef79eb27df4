//! What happens at the jumps of a run and at its end: every event as a text log over time, the
//! q-jumps and collisions as markers in the scene, θ's switches on the θ plot, and why the run
//! stopped.

use anyhow::Result;
use rerun::components::{MarkerShape, Radius};
use rerun::{RecordingStream, SeriesPoints, TextLog};

use super::series::{THETA_SWITCH, entity, send_series, time_columns};
use super::world::{color, log_points};
use crate::example::scene::{Rgba, SceneDim};
use crate::simulation::trace::{EventKind, Trace};

/// Colour of q-jump markers in the scene: cyan, distinct from every controller colour and from the
/// examples' amber target.
const JUMP_COLOR: Rgba = [0, 220, 220, 255];
/// Colour of collision markers: magenta, distinct from the controllers and the q-jumps.
const COLLISION_COLOR: Rgba = [255, 0, 255, 255];

/// Why the run stopped, as one text-log row at its last sample (warning if interrupted, error if
/// it ended abnormally otherwise), so that a recording says it as the summary does.
pub(super) fn log_termination(rec: &RecordingStream, trace: &Trace) -> Result<()> {
    let (t, j) = (trace.t.last().copied().unwrap_or(0.0), trace.j.last().copied().unwrap_or(0));
    let why = &trace.termination;
    let level = match why {
        w if w.is_normal() => rerun::TextLogLevel::INFO,
        crate::math::hybrid::Termination::Interrupted { .. } => rerun::TextLogLevel::WARN,
        _ => rerun::TextLogLevel::ERROR,
    };
    let text = format!("{}: {why} after {} solver steps", trace.controller, trace.steps);
    let log = TextLog::update_fields().with_many_text([text]).with_many_level([level]);
    rec.send_columns(entity(&trace.controller, "termination"), time_columns(&[t], &[j]), log.columns_of_unit_batches()?)?;
    Ok(())
}

/// Events as a text log over time, and theta switches also as markers on the theta plot (at 0,
/// mid-way between -1 and +1).
pub(super) fn log_events(rec: &RecordingStream, trace: &Trace, tint: Rgba) -> Result<()> {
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
    let level = |e: &crate::simulation::trace::Event| match e.kind {
        EventKind::Collision => rerun::TextLogLevel::WARN,
        _ => rerun::TextLogLevel::INFO,
    };
    let log = TextLog::update_fields().with_many_text(text).with_many_level(trace.events.iter().map(level)).with_many_color(trace.events.iter().map(|_| color(tint)));
    rec.send_columns(entity(c, "events"), time_columns(&t, &j), log.columns_of_unit_batches()?)?;

    let switches: Vec<usize> = (0..trace.events.len()).filter(|&k| matches!(trace.events[k].kind, EventKind::ThetaSwitch { .. })).collect();
    if !switches.is_empty() {
        let t: Vec<f64> = switches.iter().map(|&k| t[k]).collect();
        let j: Vec<i64> = switches.iter().map(|&k| j[k]).collect();
        let style = SeriesPoints::new().with_colors([color(tint)]).with_names([format!("{c} θ switch")]).with_markers([MarkerShape::Diamond]).with_marker_sizes([5.0]);
        send_series(rec, &entity(c, THETA_SWITCH), &time_columns(&t, &j), &[&vec![0.0; t.len()]], &style)?;
    }
    Ok(())
}

/// q-jumps and collisions as static points in the scene (all of the trace so far).
pub(super) fn log_markers(rec: &RecordingStream, dim: SceneDim, trace: &Trace) -> Result<()> {
    let c = trace.controller.as_str();
    let jumps: Vec<[f32; 3]> = trace.events.iter().filter(|e| matches!(e.kind, EventKind::QJump { .. })).map(|e| e.position).collect();
    if !jumps.is_empty() {
        log_points(rec, &entity(c, "jumps"), dim, &jumps, Radius::new_ui_points(4.0), color(JUMP_COLOR), None)?;
    }

    let collisions: Vec<[f32; 3]> = trace.events.iter().filter(|e| matches!(e.kind, EventKind::Collision)).map(|e| e.position).collect();
    if !collisions.is_empty() {
        log_points(rec, &entity(c, "collisions"), dim, &collisions, Radius::new_ui_points(7.0), color(COLLISION_COLOR), None)?;
    }
    Ok(())
}

fn signs(theta: &[i8]) -> String {
    let parts: Vec<String> = theta.iter().map(|s| format!("{s:+}")).collect();
    format!("({})", parts.join(", "))
}
