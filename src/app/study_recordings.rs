//! Recordings of studies over many runs: the ε-sweep's tracking error over time (one series per
//! factor), and a Monte Carlo study's initial states coloured by outcome (one view per controller).

use std::path::Path;

use anyhow::Result;
use rerun::blueprint::components::PanelState;
use rerun::blueprint::{Blueprint, BlueprintPanel, ContainerLike, Horizontal, SelectionPanel, Spatial2DView, Spatial3DView, TimePanel, TimeSeriesView, Vertical};

use crate::app::sweep::eps::{EpsSweep, ErrorCurve};
use crate::app::sweep::monte_carlo::MonteCarlo;
use crate::example::scene::{Scene, SceneDim};
use crate::io::record::{RecordingIds, save_to};

fn panels(b: Blueprint) -> Blueprint {
    b.with_time_panel(TimePanel::new().with_timeline("t").with_state(PanelState::Collapsed))
        .with_blueprint_panel(BlueprintPanel::new().with_state(PanelState::Collapsed))
        .with_selection_panel(SelectionPanel::new().with_state(PanelState::Collapsed))
}

/// A colour per factor, from dark (f = 1) to light (small f).
fn shade(k: usize, n: usize) -> [u8; 4] {
    let s = if n <= 1 { 0.0 } else { k as f32 / (n - 1) as f32 };
    [(220.0 - 120.0 * s) as u8, (60.0 + 150.0 * s) as u8, (40.0 + 180.0 * s) as u8, 255]
}

/// The recording of a study of `scenario`: an application id of its own (its layout is not a
/// run's), the study's name and seed in its recording id, and a name.
fn study_ids(scenario: &str, study: &str, seed: u64) -> RecordingIds {
    RecordingIds { application: format!("synseek {scenario} {study}"), recording: format!("{scenario}-{study}-seed-{seed}"), name: Some(format!("{scenario} {study} seed {seed}")) }
}

/// `<scenario>.eps-sweep.rrd`, written whole to `path`: `/error/f=<factor>` over `t`.
pub fn write_eps_recording(path: &Path, sweep: &EpsSweep, curves: &[ErrorCurve]) -> Result<()> {
    let view = TimeSeriesView::new(format!("{}: |x_ES(t) - x_avg(t)| per eps factor", sweep.scenario)).with_contents(["/error/**"]);
    let bp = panels(Blueprint::new(Vertical::new([ContainerLike::from(view)])));
    save_to(path, &study_ids(&sweep.scenario, "eps-sweep", sweep.seed), bp, |rec| {
        for (k, c) in curves.iter().enumerate() {
            let e = format!("/error/f={}", c.factor);
            rec.log_static(e.as_str(), &rerun::SeriesLines::new().with_colors([shade(k, curves.len())]).with_names([format!("eps = {} eps_paper", c.factor)]))?;
            let times = rerun::TimeColumn::new_duration_secs("t", c.t.iter().copied());
            rec.send_columns(e.as_str(), [times], rerun::Scalars::new(c.error.iter().copied()).columns_of_unit_batches()?)?;
        }
        Ok(())
    })
}

/// `<scenario>.monte-carlo.rrd`, written whole to `path`: per controller, `/<controller>/success` and `/<controller>/failure`
/// points at the initial states (where the example draws them), on the scenario's scene.
pub fn write_mc_recording(path: &Path, mc: &MonteCarlo, scene: &Scene) -> Result<()> {
    let views: Vec<ContainerLike> = mc
        .controllers
        .iter()
        .map(|c| {
            let name = format!("{}: {:.0}% reach the target (green) from N = {}", c.controller, 100.0 * c.success_rate, c.runs);
            let contents = ["/world/**".to_string(), format!("/{}/**", c.controller)];
            match scene.dim {
                SceneDim::Two => Spatial2DView::new(name).with_origin("/").with_contents(contents).into(),
                SceneDim::Three => Spatial3DView::new(name).with_origin("/").with_contents(contents).into(),
            }
        })
        .collect();
    let bp = panels(Blueprint::new(Horizontal::new(views)));
    save_to(path, &study_ids(&mc.scenario, "monte-carlo", mc.seed), bp, |rec| {
        let starts: Vec<[f32; 3]> = mc.runs.iter().map(|r| r.start).collect();
        crate::io::record::world::log_world(rec, scene, starts.iter())?;
        for c in &mc.controllers {
            if scene.dim == SceneDim::Two {
                crate::io::record::world::flip_y(rec, &format!("/{}", c.controller))?;
            }
            for (leaf, ok, color) in [("success", true, [40, 200, 80, 255]), ("failure", false, [230, 40, 40, 255])] {
                let pts: Vec<[f32; 3]> = mc.runs.iter().filter(|r| *r.controller == *c.controller && r.success == ok).map(|r| r.start).collect();
                let e = format!("/{}/{leaf}", c.controller);
                match scene.dim {
                    SceneDim::Two => rec.log_static(e.as_str(), &rerun::Points2D::new(pts.iter().map(|p| [p[0], p[1]])).with_colors([color]).with_radii([rerun::Radius::new_ui_points(3.0)]))?,
                    SceneDim::Three => rec.log_static(e.as_str(), &rerun::Points3D::new(pts).with_colors([color]).with_radii([rerun::Radius::new_ui_points(3.0)]))?,
                }
            }
        }
        Ok(())
    })
}
