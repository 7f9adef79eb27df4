//! One run drawn and plotted, under `/<controller>/`: the whole trajectory (`path`, static), the state
//! at the time cursor (`point`), the q-jumps (`jumps`, static) and every event (`events`), the
//! series `V`, `q`, `mu`, `distance`, `perturbation`, `theta` and `u` (a component θ_i, u_i per index) and `clearance`,
//! with `theta_switch` markers, for rigid-body scenes the attitude (`body`, a transform over time,
//! with `body/box` and `body/axes`), for vehicles with a heading an arrow at the vehicle over time
//! (`heading`), entries into an obstacle (`collisions`, static), and why the run stopped
//! (`termination`, a text log at its last instant), and the whole state (`state`, a component per
//! coordinate, see `series`).
//! Every sample carries both timelines of the hybrid time domain: `t` (a duration) and `j` (a
//! sequence).
//!
//! This file puts a run together; the signals are `series`, the motion `motion`, the events and
//! the end `markers`.
//!
//! A run can also be logged piece by piece while it is computed ([`log_trace_since`]): the rows
//! gained since the last piece are appended, and the static parts (the whole path, the jump and
//! collision markers) are replaced by those of the trace so far.

use anyhow::Result;
use rerun::RecordingStream;

pub(super) use super::markers::log_termination;
use super::markers::{log_events, log_markers};
use super::motion::{log_body, log_heading, log_path, log_point};
pub(super) use super::series::entity;
use super::series::{log_series, time_columns};
use super::world::flip_y;
use crate::example::scene::{Rgba, Scene, SceneDim, controller_color};
use crate::simulation::trace::Trace;

/// How much of a run has been logged: its first `samples` samples and `events` events.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Logged {
    /// Samples logged.
    pub samples: usize,
    /// Events logged.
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
pub(super) fn log_trace_since(rec: &RecordingStream, scene: &Scene, trace: &Trace, from: Logged, path_points: Option<usize>) -> Result<Logged> {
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
        log_new(rec, scene, &trace.since(from.samples, from.events), tint)?;
    }
    Ok(now)
}

/// The temporal parts of a run: series, point, heading, events, attitude.
fn log_new(rec: &RecordingStream, scene: &Scene, trace: &Trace, tint: Rgba) -> Result<()> {
    let c = trace.controller.as_str();
    log_events(rec, trace, tint)?;
    if trace.is_empty() {
        return Ok(());
    }
    log_series(rec, trace, tint)?;
    log_point(rec, scene.dim, trace, tint)?;
    if let Some(heading) = &trace.heading {
        log_heading(rec, scene.dim, trace, heading, tint)?;
    }
    if scene.rigid_body
        && let Some(attitude) = &trace.attitude
    {
        log_body(rec, c, &time_columns(&trace.t, &trace.j), attitude, tint)?;
    }
    Ok(())
}
