//! Any hybrid arc ([`HybridArc`]) as a Rerun recording: each state component as a series on both
//! timelines of the hybrid time domain, `t` (a duration) and `j` (a sequence), with the pre-jump and
//! post-jump rows at every jump (the vertical steps of a plot over t), the jump counter j over t,
//! and the first two components as a phase portrait, one strip per interval of flow.

use std::path::Path;

use anyhow::{Result, bail};
use rerun::blueprint::components::{PanelState, PlayState};
use rerun::blueprint::{Blueprint, BlueprintPanel, Horizontal, SelectionPanel, Spatial2DView, TimePanel, TimeSeriesView, Vertical};
use rerun::{LineStrips2D, Points2D, RecordingStream, Scalars, SeriesLines, TimeColumn};

use crate::math::hybrid::HybridArc;

/// Writes `arc` to `path` (atomically), under `/<name>/...`, with `labels` naming the state's
/// components (one each; entity path parts, so no '/' or spaces). The recording's id is `name`.
///
/// ```no_run
/// use nalgebra::Vector2;
/// use synseek::math::hybrid::{HybridArc, SolverOptions, State, simulate};
/// use synseek::math::hybrid::test_models::TextbookBall;
///
/// let ball = TextbookBall { gravity: 9.81, restitution: 0.8 };
/// let mut arc = HybridArc::new();
/// let opts = SolverOptions { t_end: 3.0, ..Default::default() };
/// simulate(&ball, State { x: Vector2::new(1.0, 0.0), d: () }, &opts, &mut arc);
/// synseek::io::record::write_arc("ball.rrd".as_ref(), "ball", &arc, &["h", "v"]).unwrap();
/// ```
pub fn write_arc<const N: usize, D: Copy + PartialEq>(path: &Path, name: &str, arc: &HybridArc<N, D>, labels: &[&str]) -> Result<()> {
    check_labels::<N>(name, labels)?;
    super::save::save_atomically(path, "synseek", name, arc_layout(name, labels), |rec| log_arc(rec, name, arc, labels))
}

/// Logs `arc` under `/<name>/` to any stream (see [`write_arc`]).
pub fn log_arc<const N: usize, D: Copy + PartialEq>(rec: &RecordingStream, name: &str, arc: &HybridArc<N, D>, labels: &[&str]) -> Result<()> {
    check_labels::<N>(name, labels)?;
    let rows = arc.rows();
    let times = || [TimeColumn::new_duration_secs("t", rows.iter().map(|r| r.time.t)), TimeColumn::new_sequence("j", rows.iter().map(|r| r.time.j as i64))];
    for (i, label) in labels.iter().enumerate() {
        let path = format!("/{name}/{label}");
        rec.log_static(path.as_str(), &SeriesLines::new().with_names([*label]).with_widths([2.0]))?;
        let values = rows.iter().map(|r| if r.state.x[i].is_finite() { r.state.x[i] } else { f64::NAN });
        rec.send_columns(path.as_str(), times(), Scalars::new(values).columns_of_unit_batches()?)?;
    }
    let j_path = format!("/{name}/j");
    rec.log_static(j_path.as_str(), &SeriesLines::new().with_names(["j"]).with_widths([2.0]))?;
    let t_only = [TimeColumn::new_duration_secs("t", rows.iter().map(|r| r.time.t))];
    rec.send_columns(j_path.as_str(), t_only, Scalars::new(rows.iter().map(|r| r.time.j as f64)).columns_of_unit_batches()?)?;
    if N >= 2 {
        // One strip per interval of flow: a jump is not a line of the phase portrait.
        let mut strips: Vec<Vec<[f32; 2]>> = Vec::new();
        let mut last_j = None;
        for r in rows {
            if last_j != Some(r.time.j) {
                strips.push(Vec::new());
                last_j = Some(r.time.j);
            }
            if let Some(s) = strips.last_mut() {
                s.push([r.state.x[0] as f32, r.state.x[1] as f32]);
            }
        }
        // The second component upwards, as in a plot (the viewer's 2D y axis points down).
        rec.log_static(format!("/{name}/phase"), &rerun::Transform3D::from_scale([1.0, -1.0, 1.0]))?;
        rec.log_static(format!("/{name}/phase/path"), &LineStrips2D::new(strips))?;
        let point = format!("/{name}/phase/point");
        rec.log_static(point.as_str(), &Points2D::update_fields().with_radii([0.03]))?;
        let positions = rows.iter().map(|r| [r.state.x[0] as f32, r.state.x[1] as f32]);
        rec.send_columns(point.as_str(), times(), Points2D::update_fields().with_positions(positions).columns_of_unit_batches()?)?;
    }
    Ok(())
}

/// The layout of an arc's recording: the components over time beside the phase portrait.
pub fn arc_layout(name: &str, labels: &[&str]) -> Blueprint {
    let series: Vec<rerun::blueprint::ContainerLike> = labels.iter().chain(std::iter::once(&"j")).map(|l| TimeSeriesView::new(*l).with_contents([format!("/{name}/{l}")]).into()).collect();
    let mut top: Vec<rerun::blueprint::ContainerLike> = vec![Vertical::new(series).into()];
    if labels.len() >= 2 {
        top.push(Spatial2DView::new(format!("{} against {}", labels[1], labels[0])).with_origin(format!("/{name}/phase")).into());
    }
    Blueprint::new(Horizontal::new(top))
        .with_time_panel(TimePanel::new().with_timeline("t").with_play_state(PlayState::Following).with_state(PanelState::Collapsed))
        .with_blueprint_panel(BlueprintPanel::new().with_state(PanelState::Collapsed))
        .with_selection_panel(SelectionPanel::new().with_state(PanelState::Collapsed))
}

fn check_labels<const N: usize>(name: &str, labels: &[&str]) -> Result<()> {
    let part = |p: &str| !p.is_empty() && !p.contains(['/', ' ']);
    if !part(name) {
        bail!("arc name {name:?} cannot be an entity path part (non-empty, no '/' or space)");
    }
    if labels.len() != N {
        bail!("arc {name:?}: {} labels for a state of {N} components", labels.len());
    }
    for l in labels {
        if !part(l) || ["j", "phase"].contains(l) || labels.iter().filter(|m| *m == l).count() > 1 {
            bail!("arc {name:?}: label {l:?} must be a distinct entity path part (no '/' or space), not \"j\" or \"phase\"");
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use nalgebra::Vector2;

    use super::*;
    use crate::math::hybrid::test_models::TextbookBall;
    use crate::math::hybrid::{SolverOptions, State, simulate};

    /// The written arc reads back with every row on both timelines, pre- and post-jump rows
    /// included.
    #[test]
    fn an_arc_is_written_with_every_row_on_both_timelines() {
        let ball = TextbookBall { gravity: 9.81, restitution: 0.8 };
        let opts = SolverOptions { step: 1e-2, t_end: 10.0, j_max: 3, ..Default::default() };
        let mut arc = HybridArc::new();
        simulate(&ball, State { x: Vector2::new(1.0, 0.0), d: () }, &opts, &mut arc);
        assert_eq!(arc.jumps().count(), 3);
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("ball.rrd");
        write_arc(&path, "ball", &arc, &["h", "v"]).unwrap();
        let info = crate::io::record::inspect(&path).unwrap();
        assert_eq!(info.recording_id, "ball");
        for leaf in ["h", "v", "phase/point"] {
            let e = info.entity(&format!("/ball/{leaf}")).unwrap_or_else(|| panic!("{leaf}"));
            assert_eq!(e.rows_on_t, arc.len() as u64, "{leaf}");
        }
        assert!(info.entity("/ball/phase/path").unwrap().static_rows > 0);
        assert!(write_arc(&path, "ball", &arc, &["h"]).is_err(), "one label per component");
        assert!(write_arc(&path, "ball", &arc, &["h", "a b"]).is_err());
    }
}
