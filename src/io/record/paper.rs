//! The entities of the "as in the paper" tab (see `blueprint`), under `/paper/`, static: what the
//! paper's figures draw and the side-by-side views do not. The S1 × time cylinder of Fig. 1 with
//! both runs lifted onto it, the level sets of V_q in the plane of Figs. 2 and 5, and the three
//! column spheres of R of Fig. 4 with both runs' columns and the initial and target columns as
//! arrows. Fig. 3's sphere needs nothing new (the tab overlays the runs' own entities).

use anyhow::Result;
use rerun::components::Radius;
use rerun::{Arrows3D, RecordingStream};

use super::world::{color, log_strips};
use crate::example::scene::{PaperLayout, PaperView, SceneDim, cylinder_wireframe, paper_pair, sphere_wireframe};
use crate::simulation::trace::Trace;

/// The cylinder's height for the whole horizon, in the units of its radius 1: time runs upwards.
pub const CYLINDER_HEIGHT: f32 = 4.0;

const GREY: [u8; 4] = [150, 150, 150, 255];

/// The runs the tab draws, with the paper's colours.
fn drawn<'a>(traces: &'a [Trace]) -> Vec<(&'a Trace, [u8; 4])> {
    let names: Vec<&str> = traces.iter().map(|t| t.controller.as_str()).collect();
    paper_pair(&names).into_iter().filter_map(|(c, rgba)| traces.iter().find(|t| t.controller == c).map(|t| (t, rgba))).collect()
}

/// Logs what the tab of `paper` needs beyond the runs.
pub fn log_paper(rec: &RecordingStream, paper: &PaperView, traces: &[Trace]) -> Result<()> {
    let thin = Radius::new_ui_points(1.0);
    let path = Radius::new_ui_points(2.0);
    match paper.layout {
        PaperLayout::Plane => {
            if !paper.level_sets.is_empty() {
                log_strips(rec, "/paper/level_sets", SceneDim::Two, &paper.level_sets, thin, color(GREY), 1.0)?;
            }
        }
        PaperLayout::Sphere => {}
        PaperLayout::Cylinder => {
            let t_end = traces.iter().filter_map(|t| t.t.last().copied()).fold(0.0, f64::max).max(1e-9);
            let lift = |t: f64, p: &[f32; 3]| [p[0], p[1], (t / t_end) as f32 * CYLINDER_HEIGHT];
            let (mut frame, rulings) = cylinder_wireframe(CYLINDER_HEIGHT);
            frame.extend(rulings);
            log_strips(rec, "/paper/cylinder/frame", SceneDim::Three, &frame, thin, color(GREY), 0.0)?;
            let [x, y, _] = paper.target_shown;
            log_strips(rec, "/paper/cylinder/target", SceneDim::Three, &[vec![[x, y, 0.0], [x, y, CYLINDER_HEIGHT]]], path, color([0, 0, 0, 255]), 0.0)?;
            for (t, rgba) in drawn(traces) {
                let lifted: Vec<[f32; 3]> = t.t.iter().zip(&t.position).filter(|(_, p)| p.iter().all(|v| v.is_finite())).map(|(s, p)| lift(*s, p)).collect();
                log_strips(rec, &format!("/paper/cylinder/{}", t.controller), SceneDim::Three, &[lifted], path, color(rgba), 0.0)?;
            }
        }
        PaperLayout::Columns => {
            let column = |s: &[f64], k: usize| [s[3 * k] as f32, s[3 * k + 1] as f32, s[3 * k + 2] as f32];
            for k in 0..3 {
                let base = format!("/paper/column_{}", k + 1);
                log_strips(rec, &format!("{base}/sphere"), SceneDim::Three, &sphere_wireframe(), thin, color(GREY), 0.0)?;
                for (t, rgba) in drawn(traces) {
                    let pts: Vec<[f32; 3]> = t.state.iter().filter(|s| s.len() >= 9).map(|s| column(s, k)).filter(|p| p.iter().all(|v| v.is_finite())).collect();
                    log_strips(rec, &format!("{base}/{}", t.controller), SceneDim::Three, &[pts], path, color(rgba), 0.0)?;
                }
                if paper.initial.len() >= 9 && paper.target.len() >= 9 {
                    for (leaf, s, rgba) in [("initial", &paper.initial, [225, 225, 225, 255]), ("target", &paper.target, [230, 170, 0, 255])] {
                        rec.log_static(format!("{base}/{leaf}"), &Arrows3D::from_vectors([column(s, k)]).with_colors([color(rgba)]).with_labels([leaf]))?;
                    }
                }
            }
        }
    }
    Ok(())
}
