//! Synthetic scenes and runs shared by the recorder's tests: a circle S1 with its target and bad
//! point, and runs along arcs of it with one q-jump and one theta switch each.

use crate::example::scene::{Scene, SceneDim, SceneItem};
use crate::simulation::trace::{Event, EventKind, Trace};

/// A circle scene: S1, the target p* = (0, 1), the bad point p# = (0, -1).
pub(super) fn circle_scene() -> Scene {
    let circle = (0..=128)
        .map(|k| {
            let a = std::f32::consts::TAU * k as f32 / 128.0;
            [a.cos(), a.sin(), 0.0]
        })
        .collect();
    Scene {
        dim: SceneDim::Two,
        items: vec![
            SceneItem::Curve { name: "circle".into(), points: circle, color: [160, 160, 160, 255], width: 0.01, dashed: false },
            SceneItem::Marker { name: "target".into(), position: [0.0, 1.0, 0.0], color: [40, 170, 40, 255], radius: 0.04, label: "p*".into() },
            SceneItem::Marker { name: "bad".into(), position: [0.0, -1.0, 0.0], color: [60, 60, 60, 255], radius: 0.04, label: "p#".into() },
        ],
        rigid_body: false,
    }
}

/// `n` samples of a run along the circle from angle `a0` to `a1`, with one q-jump and one
/// theta switch, and a jump counter that counts them.
pub(super) fn arc_trace(controller: &str, n: usize, a0: f32, a1: f32) -> Trace {
    let mut tr = Trace::new(controller, 2, 2);
    for k in 0..n {
        let s = k as f32 / (n - 1) as f32;
        let a = a0 + s * (a1 - a0);
        let t = 10.0 * s as f64;
        tr.t.push(t);
        tr.j.push(if t < 3.0 {
            0
        } else if t < 6.0 {
            1
        } else {
            2
        });
        tr.position.push([a.cos(), a.sin(), 0.0]);
        tr.v.push((1.0 - a.sin()) as f64);
        tr.q.push(if t < 3.0 { 1.0 } else { 2.0 });
        tr.mu.push(0.1);
        tr.theta[0].push(if t < 6.0 { 1.0 } else { -1.0 });
        tr.theta[1].push(1.0);
        tr.u[0].push(a.cos() as f64);
        tr.u[1].push(a.sin() as f64);
        tr.distance.push(((a.cos()).powi(2) + (a.sin() - 1.0).powi(2)).sqrt() as f64);
        tr.perturbation.push(0.0);
    }
    let at = |t: f32| [(a0 + t / 10.0 * (a1 - a0)).cos(), (a0 + t / 10.0 * (a1 - a0)).sin(), 0.0];
    tr.events = vec![
        Event { t: 3.0, j: 1, position: at(3.0), kind: EventKind::QJump { from: 1, to: 2 } },
        Event { t: 6.0, j: 2, position: at(6.0), kind: EventKind::ThetaSwitch { from: vec![1, 1], to: vec![-1, 1] } },
    ];
    tr
}

pub(super) fn two_runs() -> Vec<Trace> {
    vec![arc_trace("hybrid", 100, -1.2, 1.5707964), arc_trace("nonhybrid", 100, -1.5, -1.6)]
}

/// The synthetic circle scenario written to `dir/circle.rrd`, with the default options.
pub fn written_circle(dir: &std::path::Path) -> std::path::PathBuf {
    let path = dir.join("circle.rrd");
    super::write_recording(&path, "circle", &circle_scene(), &two_runs(), &super::RecordOptions::default()).unwrap();
    path
}
