//! The scalar signals of a run over hybrid time (t, j), each a plotted series under
//! `/<controller>/<leaf>`, as `simulation::signals` declares them (the export reads the same
//! declaration).

use std::borrow::Cow;

use anyhow::Result;
use rerun::components::InterpolationMode;
use rerun::{RecordingStream, Scalars, SeriesLines, TimeColumn};

use super::world::color;
use crate::example::scene::Rgba;
use crate::simulation::signals::{Signal, of_trace};
use crate::simulation::trace::Trace;

/// Series leaf names, shared with the blueprint that plots them: the signals' own, and the θ
/// switch markers'.
pub(super) use crate::simulation::signals::{CLEARANCE, DISTANCE, Q, THETA, V};
pub(super) const THETA_SWITCH: &str = "theta_switch";

/// Colours of the components theta_i and u_i, by index.
pub(super) const INDEXED: [Rgba; 6] = [
    [211, 54, 130, 255],
    [42, 161, 152, 255],
    [181, 137, 0, 255],
    [108, 113, 196, 255],
    [203, 75, 22, 255],
    [88, 110, 117, 255],
];

/// The entity path of `leaf` of a controller's run.
pub(super) fn entity(controller: &str, leaf: &str) -> String {
    format!("/{controller}/{leaf}")
}

/// One plotted signal of a trace.
pub(super) struct Column<'a> {
    /// The entity's leaf under `/<controller>/`.
    pub leaf: String,
    /// The legend's label after the controller's name.
    pub label: String,
    /// One value per sample.
    pub values: Cow<'a, [f64]>,
    /// `None`: the controller's colour.
    pub tint: Option<Rgba>,
    /// Lines between samples, or steps for piecewise-constant signals (q, θ).
    pub mode: InterpolationMode,
}

/// Every scalar signal the recording plots: the declared signals (`simulation::signals`) but the
/// state, which `state` logs; θ_i and u_i in the colours of their index.
pub(super) fn columns(trace: &Trace) -> Vec<Column<'_>> {
    of_trace(trace)
        .into_iter()
        .filter(|s| !matches!(s.signal, Signal::State(_)))
        .map(|s| Column {
            values: s.signal.values(trace),
            tint: s.signal.index().map(|i| INDEXED[i % INDEXED.len()]),
            mode: if s.step { InterpolationMode::StepAfter } else { InterpolationMode::Linear },
            leaf: s.leaf,
            label: s.label,
        })
        .collect()
}

/// Logs every column of `trace` on both timelines, each with its static style.
pub(super) fn log_series(rec: &RecordingStream, trace: &Trace, tint: Rgba) -> Result<()> {
    let c = trace.controller.as_str();
    let times = time_columns(&trace.t, &trace.j);
    for col in columns(trace) {
        let style = SeriesLines::new()
            .with_colors([color(col.tint.unwrap_or(tint))])
            .with_names([format!("{c} {}", col.label)])
            .with_widths([2.0])
            .with_interpolation_mode(col.mode);
        send_series(rec, &entity(c, &col.leaf), &times, &col.values, &style)?;
    }
    Ok(())
}

/// The two timelines of the hybrid time domain: `t` (a duration) and `j` (a sequence).
pub(super) fn time_columns(t: &[f64], j: &[i64]) -> [TimeColumn; 2] {
    [
        TimeColumn::new_duration_secs("t", t.iter().copied()),
        TimeColumn::new_sequence("j", j.iter().copied()),
    ]
}

/// A scalar series with its static style; non-finite values become NaN, which breaks the line
/// instead of wrecking the plot's range.
pub(super) fn send_series(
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
