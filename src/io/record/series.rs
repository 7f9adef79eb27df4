//! The signals of a run over hybrid time (t, j), each a plotted series under
//! `/<controller>/<leaf>`, as `simulation::signals` declares them (the export reads the same
//! declaration): the scalars (q, V, μ, ...) one entity each, and the state p, θ and u one entity
//! each with a component per index (`state` is the hybrid arc itself, HyEQ's `(t, j, x)`, in f64,
//! so that `synseek export` gives it back exactly; no view shows it, the spatial views draw the
//! point).

use std::borrow::Cow;

use anyhow::{Result, bail};
use rerun::components::InterpolationMode;
use rerun::{RecordingStream, Scalars, SeriesLines, TimeColumn};

use super::world::color;
use crate::example::scene::Rgba;
use crate::simulation::signals::of_trace;
use crate::simulation::trace::Trace;

/// Series leaf names, shared with the blueprint that plots them: the signals' own, and the θ
/// switch markers'.
pub(super) use crate::simulation::signals::{CLEARANCE, DISTANCE, Q, THETA, V};
pub(super) const THETA_SWITCH: &str = "theta_switch";

/// Colours of the components theta_i and u_i, by index.
pub(super) const INDEXED: [Rgba; 6] = [[211, 54, 130, 255], [42, 161, 152, 255], [181, 137, 0, 255], [108, 113, 196, 255], [203, 75, 22, 255], [88, 110, 117, 255]];

/// The entity path of `leaf` of a controller's run.
pub(super) fn entity(controller: &str, leaf: &str) -> String {
    format!("/{controller}/{leaf}")
}

/// One series entity of a trace: a scalar signal, or the components of an indexed one (state, θ,
/// u) side by side, one row per sample.
pub(super) struct Series<'a> {
    /// The entity's leaf under `/<controller>/`.
    pub leaf: String,
    /// The legend's label of each component, after the controller's name.
    pub labels: Vec<String>,
    /// Each component's values, one per sample.
    pub values: Vec<Cow<'a, [f64]>>,
    /// Each component's colour; `None`: the controller's.
    pub tints: Vec<Option<Rgba>>,
    /// Lines between samples, or steps for piecewise-constant signals (q, θ).
    pub mode: InterpolationMode,
}

/// Every signal of `trace` (`simulation::signals`), the components of one leaf gathered into one
/// entity; θ_i, u_i and the state's x_i in the colours of their index.
pub(super) fn series(trace: &Trace) -> Vec<Series<'_>> {
    let mut out: Vec<Series<'_>> = Vec::new();
    for s in of_trace(trace) {
        let tint = s.signal.index().map(|i| INDEXED[i % INDEXED.len()]);
        let mode = if s.step { InterpolationMode::StepAfter } else { InterpolationMode::Linear };
        match out.last_mut() {
            Some(last) if last.leaf == s.leaf => {
                last.labels.push(s.label);
                last.values.push(s.signal.values(trace));
                last.tints.push(tint);
            }
            _ => out.push(Series { values: vec![s.signal.values(trace)], labels: vec![s.label], tints: vec![tint], mode, leaf: s.leaf }),
        }
    }
    out
}

/// Logs every series of `trace` on both timelines, each with its static style (a name and colour
/// per component, so the viewer's legend says which is which).
pub(super) fn log_series(rec: &RecordingStream, trace: &Trace, tint: Rgba) -> Result<()> {
    let c = trace.controller.as_str();
    let times = time_columns(&trace.t, &trace.j);
    for s in series(trace) {
        if let Some(bad) = s.values.iter().find(|v| v.len() != trace.len()) {
            bail!("{c}/{}: {} values for {} samples", s.leaf, bad.len(), trace.len());
        }
        let style = SeriesLines::new()
            .with_colors(s.tints.iter().map(|t| color(t.unwrap_or(tint))))
            .with_names(s.labels.iter().map(|l| format!("{c} {l}")))
            .with_widths(vec![2.0; s.labels.len()])
            .with_interpolation_mode(s.mode);
        let columns: Vec<&[f64]> = s.values.iter().map(|v| v.as_ref()).collect();
        send_series(rec, &entity(c, &s.leaf), &times, &columns, &style)?;
    }
    Ok(())
}

/// The two timelines of the hybrid time domain: `t` (a duration) and `j` (a sequence).
pub(super) fn time_columns(t: &[f64], j: &[i64]) -> [TimeColumn; 2] {
    [TimeColumn::new_duration_secs("t", t.iter().copied()), TimeColumn::new_sequence("j", j.iter().copied())]
}

/// A series of one or more components (`columns`, of equal length: one row per sample, the
/// components side by side) with its static style, sent as one batch of rows; non-finite values
/// become NaN, which breaks the line instead of wrecking the plot's range.
pub(super) fn send_series(rec: &RecordingStream, path: &str, times: &[TimeColumn; 2], columns: &[&[f64]], style: &dyn rerun::AsComponents) -> Result<()> {
    rec.log_static(path, style)?;
    let width = columns.len();
    let rows = columns.first().map_or(0, |c| c.len());
    let values = (0..rows).flat_map(|r| columns.iter().map(move |c| c[r])).map(|v| if v.is_finite() { v } else { f64::NAN });
    rec.send_columns(path, times.clone(), Scalars::new(values).columns(std::iter::repeat_n(width, rows))?)?;
    Ok(())
}
