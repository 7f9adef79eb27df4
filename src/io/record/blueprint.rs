//! The layout a recording opens with: one spatial view per run, side by side, each showing the
//! scene and that run only; below them time series that compare the runs (theta, q, V, distance to
//! the target, clearance). The time cursor follows the end of timeline `t`, so the first glance shows
//! every whole path and the final state rather than the first instant.

use rerun::blueprint::components::{PanelState, PlayState};
use rerun::blueprint::{Blueprint, BlueprintPanel, ContainerLike, Horizontal, SelectionPanel, Spatial2DView, Spatial3DView, Tabs, TimePanel, TimeSeriesView, Vertical};

use super::run::entity;
use super::series::{CLEARANCE, DISTANCE, Q, THETA, THETA_SWITCH, V};
use crate::example::scene::{PaperLayout, PaperView, Scene, SceneDim, paper_pair};
use crate::simulation::trace::Trace;

/// The names of the two tabs of a recording with the paper's layout.
pub const SIDE_BY_SIDE_TAB: &str = "side by side";
/// The tab laid out as the paper's figure (see `paper`).
pub const PAPER_TAB: &str = "as in the paper";

/// The blueprint of a scenario's recording (send it with `RecordingStreamBuilder::with_blueprint`
/// or `Blueprint::send`): the runs side by side, and with `paper` a second tab laid out as the
/// paper's figure. The side-by-side tab comes first, so it is the one shown when the recording opens.
pub fn layout(scene: &Scene, traces: &[Trace], paper: Option<&PaperView>) -> Blueprint {
    let mut runs: Vec<ContainerLike> = traces.iter().map(|tr| spatial(scene.dim, &tr.controller, vec!["/world/**".to_string(), format!("/{}/**", tr.controller)])).collect();
    if runs.is_empty() {
        runs.push(spatial(scene.dim, "scene", vec!["/world/**".to_string()]));
    }

    let mut series: Vec<ContainerLike> = Vec::new();
    if let Some(first) = traces.first() {
        let c = &first.controller;
        let contents = [entity(c, THETA), entity(c, THETA_SWITCH)];
        series.push(TimeSeriesView::new("θ (same schedule for every run)").with_contents(contents).into());
    }
    series.push(compare("q", Q, traces));
    series.push(compare("V", V, traces));
    series.push(compare("distance to target", DISTANCE, traces));
    if traces.iter().any(|tr| tr.clearance.is_some()) {
        series.push(compare("clearance", CLEARANCE, traces));
    }

    let side_by_side = Vertical::new([Horizontal::new(runs).into(), Horizontal::new(series).into()]).with_row_shares([3.0, 2.0]);
    let root: ContainerLike = match paper {
        Some(paper) => Tabs::new([side_by_side.with_name(SIDE_BY_SIDE_TAB).into(), paper_tab(paper, traces).into()]).into(),
        None => side_by_side.into(),
    };
    Blueprint::new(root)
        .with_time_panel(TimePanel::new().with_timeline("t").with_play_state(PlayState::Following).with_state(PanelState::Collapsed))
        .with_blueprint_panel(BlueprintPanel::new().with_state(PanelState::Collapsed))
        .with_selection_panel(SelectionPanel::new().with_state(PanelState::Collapsed))
}

/// A recording's layout, and what names it among layouts (everything its blueprint is built
/// from), if it is to be sent from the cache of [`send_layout`].
#[derive(Debug)]
pub struct Layout {
    /// The blueprint.
    pub blueprint: Blueprint,
    /// What the blueprint is built from (`None`: not cached).
    pub key: Option<String>,
}

impl From<Blueprint> for Layout {
    fn from(blueprint: Blueprint) -> Self {
        Layout { blueprint, key: None }
    }
}

/// [`layout`] with its key: the scene's dimension, the runs' names and whether each has a
/// clearance, and the paper tab's layout and pair (all that `layout` reads).
pub fn run_layout(scene: &Scene, traces: &[Trace], paper: Option<&PaperView>) -> Layout {
    let runs: Vec<String> = traces.iter().map(|t| format!("{}{}", t.controller, if t.clearance.is_some() { "+clearance" } else { "" })).collect();
    let names: Vec<&str> = traces.iter().map(|t| t.controller.as_str()).collect();
    let tab = paper.map(|p| format!("{:?} {:?}", p.layout, paper_pair(&names)));
    Layout { key: Some(format!("runs {:?} {} tab {tab:?}", scene.dim, runs.join(","))), blueprint: layout(scene, traces, paper) }
}

/// Sends `layout` to `rec`, active and default, as `RecordingStreamBuilder::with_blueprint` does.
/// A keyed layout's messages are made once per application and key and kept: rerun 0.36.3's
/// conversion of a blueprint into messages (`Blueprint::to_log_msgs`) leaves a recording in
/// memory that holds itself, two threads that never end, each time; a server of thousands of
/// runs cannot afford that per run. (The layout's store keeps one id for every recording of the
/// application and key, as the layout is the same.)
pub fn send_layout(rec: &rerun::RecordingStream, layout: Layout) -> anyhow::Result<()> {
    use std::collections::HashMap;
    use std::sync::{Mutex, OnceLock};
    let activation = rerun::blueprint::BlueprintActivation { make_active: true, make_default: true };
    let Some(key) = layout.key else {
        return Ok(layout.blueprint.send(rec, activation)?);
    };
    let app = rec.store_info().map(|i| i.application_id().clone()).ok_or_else(|| anyhow::anyhow!("a disabled recording has no layout"))?;
    static MADE: OnceLock<Mutex<HashMap<String, Vec<rerun::log::LogMsg>>>> = OnceLock::new();
    let cache = MADE.get_or_init(Default::default);
    let name = format!("{app}\u{0}{key}");
    let cached = cache.lock().unwrap_or_else(|e| e.into_inner()).get(&name).cloned();
    let msgs = match cached {
        Some(msgs) => msgs,
        None => {
            let (memory, storage) = rerun::RecordingStreamBuilder::new(app.clone()).recording_id("synseek-layout").memory()?;
            layout.blueprint.send(&memory, activation)?;
            memory.flush_blocking()?;
            let all = storage.take();
            // The memory sink holds its own stream: swapped out, the stream and its threads end.
            memory.disconnect();
            drop((memory, storage));
            let msgs: Vec<rerun::log::LogMsg> = all.into_iter().filter(|m| matches!(m, rerun::log::LogMsg::BlueprintActivationCommand(_)) || m.store_id().is_blueprint()).collect();
            cache.lock().unwrap_or_else(|e| e.into_inner()).insert(name, msgs.clone());
            msgs
        }
    };
    let (commands, messages): (Vec<rerun::log::LogMsg>, Vec<rerun::log::LogMsg>) = msgs.into_iter().partition(|m| matches!(m, rerun::log::LogMsg::BlueprintActivationCommand(_)));
    match commands.into_iter().next() {
        Some(rerun::log::LogMsg::BlueprintActivationCommand(cmd)) => rec.send_blueprint(messages, cmd),
        _ => anyhow::bail!("the layout's messages hold no activation"),
    }
    Ok(())
}

/// The tab laid out as the paper's figure: the hybrid law and its baseline together on the
/// example's space (the entities of `paper.rs` where the runs' own do not suffice), and θ.
fn paper_tab(paper: &PaperView, traces: &[Trace]) -> Vertical {
    let names: Vec<&str> = traces.iter().map(|t| t.controller.as_str()).collect();
    let pair: Vec<String> = paper_pair(&names).into_iter().map(|(c, _)| c).collect();
    let runs = |with: &[&str]| -> Vec<String> { with.iter().map(|s| s.to_string()).chain(pair.iter().map(|c| format!("/{c}/**"))).collect() };
    let space: Vec<ContainerLike> = match paper.layout {
        PaperLayout::Cylinder => vec![Spatial3DView::new("S1 × [0, T], time upwards").with_origin("/paper/cylinder").with_contents(["/paper/cylinder/**"]).into()],
        PaperLayout::Plane => vec![Spatial2DView::new("the plane over the level sets of V_q").with_origin("/").with_contents(runs(&["/world/**", "/paper/level_sets"])).into()],
        PaperLayout::Sphere => vec![Spatial3DView::new(format!("{}, both runs", paper.space)).with_origin("/").with_contents(runs(&["/world/**"])).into()],
        PaperLayout::Columns => {
            (1..=3).map(|k| Spatial3DView::new(format!("column {k} of R")).with_origin(format!("/paper/column_{k}")).with_contents([format!("/paper/column_{k}/**")]).into()).collect()
        }
    };
    let theta: Vec<ContainerLike> = traces.first().map(|first| TimeSeriesView::new("θ").with_contents([entity(&first.controller, THETA)]).into()).into_iter().collect();
    let body: Vec<ContainerLike> = if paper.layout == PaperLayout::Columns {
        vec![Horizontal::new(space).into(), Horizontal::new(theta).into()]
    } else {
        vec![Horizontal::new(space.into_iter().chain(theta)).with_column_shares([3.0, 1.0]).into()]
    };
    Vertical::new(body).with_name(PAPER_TAB)
}

/// A run's own view: the origin is the scene's, the contents the world and this run only, so the
/// runs never hide each other and rigid bodies may all sit at the origin.
fn spatial(dim: SceneDim, title: &str, contents: Vec<String>) -> ContainerLike {
    match dim {
        SceneDim::Two => Spatial2DView::new(title).with_origin("/").with_contents(contents).into(),
        SceneDim::Three => Spatial3DView::new(title).with_origin("/").with_contents(contents).into(),
    }
}

/// One series of every run in one plot, each in its controller's colour.
fn compare(title: &str, leaf: &str, traces: &[Trace]) -> ContainerLike {
    let contents: Vec<String> = traces.iter().map(|tr| entity(&tr.controller, leaf)).collect();
    TimeSeriesView::new(title).with_contents(contents).into()
}

#[cfg(test)]
mod tests {
    use super::super::fixtures::written_circle;
    use super::super::inspect;

    #[test]
    fn blueprint_has_a_view_per_run_and_per_series() {
        let dir = tempfile::tempdir().unwrap();
        let path = written_circle(dir.path());
        let bp = inspect(&path).unwrap().blueprint.unwrap();
        let views = bp.entities.iter().filter(|e| e.starts_with("/view/") && e.matches('/').count() == 2);
        // 2 spatial views + theta, q, V, distance (no clearance in this scenario).
        assert_eq!(views.count(), 6, "{:?}", bp.entities);
        for panel in ["/time_panel", "/blueprint_panel", "/selection_panel", "/viewport"] {
            assert!(bp.entities.iter().any(|e| e == panel), "{panel}: {:?}", bp.entities);
        }
    }
}
