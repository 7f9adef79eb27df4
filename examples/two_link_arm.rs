//! A planar two-link arm whose joint angles live on the torus T² = S1 × S1 ⊂ R^4, p = (p1, p2) with
//! p_i = (cos a_i, sin a_i). Each joint is driven by a motor whose direction θ_i ∈ {-1, 0, 1} is
//! unknown and switches (a wiring fault, a failing driver): p_i' = θ_i u_i S p_i, the circle's
//! plant of eq. (21) on each joint. The target is the stretched arm a = (0, 0); the nominal
//! potential W = W1 + W2 (eq. (22) on each joint) has its other critical points at (π, 0), (0, π)
//! and (π, π), and the arm starts at (π, π), W's maximum, with the adversarial pull there.
//!
//! The hybrid law runs the q-logic of eq. (19) on the product family V_(q1, q2) = V1_q1 + V2_q2
//! (four modes, Δ* = min(Δ1*, Δ2*)), the non-hybrid law descends W, and the averaged flow is the
//! ideal reference; all three see the same θ schedule and the same pull. At (π, π) ∇W = 0 and the
//! pull holds the non-hybrid law, while no V_q is critical there (μ = 0, both joints' modes tie):
//! the hybrid law flows away on V_(1,1) without a jump, and the q-logic stands guard at V_q's
//! own critical points elsewhere. The recording draws the
//! arm (links, end-effector path) beside the torus's square chart, with θ, q, V and the distance.
//!
//! cargo run --release --example two_link_arm [-- OUT.rrd [SEED]]

use std::f64::consts::PI;

use synseek::nalgebra::{SVector, Vector2, Vector4};
use synseek::rerun::{self, LineStrips2D, Points2D, TimeColumn};
use synseek::controller::{Law, MinimumSeeking, Oscillator};
use synseek::example::Example;
use synseek::hybrid::SolverOptions;
use synseek::manifold::{Product, Sphere};
use synseek::plant::Plant;
use synseek::scene::{Scene, SceneDim, SceneItem, controller_color};
use synseek::simulation::{RunSettings, run};
use synseek::synergy::{CircleFamily, ProductFamily};
use synseek::trace::{EventKind, Trace};
use synseek::uncertainty::{AutomatonParams, generate};

/// Link lengths (m).
const L1: f64 = 1.0;
const L2: f64 = 0.8;
/// The square chart of T², angles in [-π/2, 3π/2) so that no critical point lies on its edge,
/// drawn to the right of the arm: a = (-π/2, -π/2) at `CHART_ORIGIN`, a side of `CHART_SIDE`.
const CHART_ORIGIN: [f64; 2] = [2.4, -1.8];
const CHART_SIDE: f64 = 3.6;
/// Horizon (s).
pub const T_END: f64 = 30.0;
/// Amplitude a and radius r of the pull towards (π, π): the circle's a = 3, r = 0.3 (NOTES) per
/// joint. The pull's radius is a chord of R^4, in which both joints' offsets add in quadrature,
/// so r = 0.3 sqrt(2) gives each joint the circle's 0.3. (With r = 0.3 itself the non-hybrid law
/// escaped on seeds 1 and 4 of 1..5; the hybrid law's runs were the same.)
pub const PULL: (f64, f64) = (3.0, 0.3 * std::f64::consts::SQRT_2);
type Torus = Product<Sphere, Sphere, 2, 2>;
const TORUS: Torus = Product { first: Sphere, second: Sphere };

/// The arm's joints as a plant on T²: input i turns joint i, b_i(p) = S p_i.
pub struct ArmPlant;

impl Plant<4> for ArmPlant {
    type M = Torus;
    fn manifold(&self) -> &Torus {
        &TORUS
    }
    fn inputs(&self) -> usize {
        2
    }
    fn b(&self, p: &SVector<f64, 4>, i: usize) -> SVector<f64, 4> {
        let mut b = Vector4::zeros();
        let k = 2 * i;
        b[k] = p[k + 1];
        b[k + 1] = -p[k];
        b
    }
}

/// The arm from `p0` towards the stretched pose.
pub struct Arm {
    pub family: ProductFamily<CircleFamily, CircleFamily, 2, 2>,
    pub p0: Vector4<f64>,
}

/// p ∈ T² for joint angles (a1, a2).
pub fn pose(a1: f64, a2: f64) -> Vector4<f64> {
    Vector4::new(a1.cos(), a1.sin(), a2.cos(), a2.sin())
}

/// Joint angles of p, each in [-π/2, 3π/2) (the chart's range).
pub fn angles(p: &[f64]) -> (f64, f64) {
    let wrap = |a: f64| if a < -PI / 2.0 { a + 2.0 * PI } else { a };
    (wrap(p[1].atan2(p[0])), wrap(p[3].atan2(p[2])))
}

/// Base, elbow and end effector in the plane (the second angle is relative to the first link).
pub fn links(p: &[f64]) -> [[f32; 2]; 3] {
    let (a1, a2) = angles(p);
    let elbow = [L1 * a1.cos(), L1 * a1.sin()];
    let end = [elbow[0] + L2 * (a1 + a2).cos(), elbow[1] + L2 * (a1 + a2).sin()];
    [[0.0, 0.0], [elbow[0] as f32, elbow[1] as f32], [end[0] as f32, end[1] as f32]]
}

/// Where joint angles land on the chart.
fn chart(a: (f64, f64)) -> [f32; 3] {
    let s = CHART_SIDE / (2.0 * PI);
    [(CHART_ORIGIN[0] + (a.0 + PI / 2.0) * s) as f32, (CHART_ORIGIN[1] + (a.1 + PI / 2.0) * s) as f32, 0.0]
}

impl Example<4> for Arm {
    type Plant = ArmPlant;
    type Family = ProductFamily<CircleFamily, CircleFamily, 2, 2>;
    fn plant(&self) -> &ArmPlant {
        &ArmPlant
    }
    fn family(&self) -> &Self::Family {
        &self.family
    }
    fn initial(&self) -> SVector<f64, 4> {
        self.p0
    }
    fn target(&self) -> SVector<f64, 4> {
        pose(0.0, 0.0)
    }
    /// W's maximum (π, π), where the pull holds a continuous law.
    fn bad_point(&self) -> SVector<f64, 4> {
        pose(PI, PI)
    }
    /// The end effector.
    fn display(&self, p: &SVector<f64, 4>) -> [f32; 3] {
        let e = links(p.as_slice())[2];
        [e[0], e[1], 0.0]
    }
    fn scene(&self) -> Scene {
        let ring = |r: f64| (0..=128).map(|k| { let a = 2.0 * PI * k as f64 / 128.0; [(r * a.cos()) as f32, (r * a.sin()) as f32, 0.0] }).collect();
        let arm = |a1: f64, a2: f64| links(pose(a1, a2).as_slice()).iter().map(|p| [p[0], p[1], 0.0]).collect();
        let (x0, y0, s) = (CHART_ORIGIN[0] as f32, CHART_ORIGIN[1] as f32, CHART_SIDE as f32);
        let mut items = vec![
            SceneItem::Curve { name: "reach".into(), points: ring(L1 + L2), color: [140, 140, 140, 255], width: 0.01, dashed: true },
            SceneItem::Curve { name: "target_pose".into(), points: arm(0.0, 0.0), color: [255, 200, 0, 255], width: 0.02, dashed: false },
            SceneItem::Curve { name: "bad_pose".into(), points: arm(PI, PI), color: [60, 60, 60, 255], width: 0.02, dashed: true },
            SceneItem::Curve { name: "chart".into(), points: vec![[x0, y0, 0.0], [x0 + s, y0, 0.0], [x0 + s, y0 + s, 0.0], [x0, y0 + s, 0.0], [x0, y0, 0.0]], color: [140, 140, 140, 255], width: 0.01, dashed: false },
            SceneItem::Marker { name: "chart_target".into(), position: chart((0.0, 0.0)), color: [255, 200, 0, 255], radius: 0.06, label: "a* = (0, 0)".into() },
        ];
        for (name, a, label) in [("chart_bad_pi_0", (PI, 0.0), "(π, 0)"), ("chart_bad_0_pi", (0.0, PI), "(0, π)"), ("chart_bad_pi_pi", (PI, PI), "(π, π) start")] {
            items.push(SceneItem::Marker { name: name.into(), position: chart(a), color: [60, 60, 60, 255], radius: 0.06, label: label.into() });
        }
        Scene { dim: SceneDim::Two, items, rigid_body: false }
    }
}

/// The arm started at (π, π) and the settings of one seed: the paper's circle gains (γ = 1,
/// κ = 4, δ = 1/4) on each joint, two oscillators of periods T = (2, 1) with ε = 1/sqrt(8π) (the
/// sphere's, whose two slower oscillators these are), and θ from the automaton (14) with the
/// defaults χ1 = 1, χ2 = 1/2, T_0 = 1, both joints switching.
pub fn setup(seed: u64) -> (Arm, RunSettings) {
    let joint = CircleFamily { target: Vector2::new(1.0, 0.0) };
    let arm = Arm { family: ProductFamily::new(joint, joint), p0: pose(PI, PI) };
    let epsilon = 1.0 / (8.0 * PI).sqrt();
    let oscillators: Vec<Oscillator> = [2.0, 1.0].iter().map(|&t| Oscillator::new(t, epsilon, Vector2::new(1.0, 0.0))).collect();
    let es = MinimumSeeking { gamma: 1.0, kappa: 4.0, epsilon, oscillators, inputs: arm.es_inputs() };
    let sample = 1.0 / 50.0;
    let step = sample / (sample / (es.fastest_period() / 64.0)).ceil();
    let params = AutomatonParams { chi_1: 1.0, chi_2: 0.5, t_0: 1.0, theta0: vec![1, 1], switching: vec![true, true] };
    let settings = RunSettings {
        es,
        delta: 0.25,
        schedule: generate(&params, T_END, seed),
        perturbation: Some(PULL),
        toward: None,
        noise: None,
        q0: 1,
        solver: SolverOptions { step, t_end: T_END, ..SolverOptions::default() },
        smooth_step: sample / 20.0,
        samples_per_second: 50.0,
        interrupt: None,
    };
    (arm, settings)
}

/// Hybrid, non-hybrid and averaged runs of one seed (the settings checked by `run`).
pub fn runs(seed: u64) -> Result<(Arm, Vec<Trace>), synseek::error::InputError> {
    let (arm, settings) = setup(seed);
    let traces = [Law::Hybrid, Law::Nonhybrid, Law::Averaged].into_iter().map(|law| run(&arm, law, &settings).map(|o| o.trace)).collect::<Result<_, _>>()?;
    Ok((arm, traces))
}

/// The number of q-jumps of a run.
pub fn q_jumps(trace: &Trace) -> usize {
    trace.events.iter().filter(|e| matches!(e.kind, EventKind::QJump { .. })).count()
}

/// The arm's links over time and the run's point and path on the chart, under the run's own
/// entities (so they appear in its view); the chart's path is cut where an angle wraps.
fn log_arm(rec: &rerun::RecordingStream, trace: &Trace) -> anyhow::Result<()> {
    let c = &trace.controller;
    let tint = controller_color(c);
    let color = rerun::Color::from_unmultiplied_rgba(tint[0], tint[1], tint[2], tint[3]);
    let times = || [TimeColumn::new_duration_secs("t", trace.t.iter().copied()), TimeColumn::new_sequence("j", trace.j.iter().copied())];
    rec.log_static(format!("/{c}/arm"), &LineStrips2D::update_fields().with_colors([color]).with_radii([0.025]))?;
    let strips = trace.state.iter().map(|p| links(p).to_vec());
    rec.send_columns(format!("/{c}/arm"), times(), LineStrips2D::update_fields().with_strips(strips).columns_of_unit_batches()?)?;
    let on_chart: Vec<[f32; 3]> = trace.state.iter().map(|p| chart(angles(p))).collect();
    let mut pieces: Vec<Vec<[f32; 2]>> = vec![Vec::new()];
    for (k, p) in on_chart.iter().enumerate() {
        if k > 0 && ((p[0] - on_chart[k - 1][0]).abs() > 1.0 || (p[1] - on_chart[k - 1][1]).abs() > 1.0) {
            pieces.push(Vec::new());
        }
        pieces.last_mut().unwrap().push([p[0], p[1]]);
    }
    rec.log_static(format!("/{c}/chart/path"), &LineStrips2D::new(pieces).with_colors([color]).with_radii([0.01]))?;
    rec.log_static(format!("/{c}/chart/point"), &Points2D::update_fields().with_colors([color]).with_radii([0.05]))?;
    let positions = on_chart.iter().map(|p| [p[0], p[1]]);
    rec.send_columns(format!("/{c}/chart/point"), times(), Points2D::update_fields().with_positions(positions).columns_of_unit_batches()?)?;
    Ok(())
}

#[allow(dead_code)] // the integration tests include this file for `runs`, not for `main`
fn main() -> anyhow::Result<()> {
    let mut args = std::env::args().skip(1);
    let out = args.next().unwrap_or_else(|| "recordings/two_link_arm.rrd".into());
    let seed: u64 = match args.next() {
        Some(s) => s.parse().map_err(|e| anyhow::anyhow!("SEED must be a whole number >= 0, got {s:?}: {e}"))?,
        None => 1,
    };
    let (arm, traces) = runs(seed)?;
    for tr in &traces {
        let (a1, a2) = angles(tr.state.last().map_or(&[1.0, 0.0, 1.0, 0.0][..], |p| p));
        println!(
            "seed {seed} {:9}: final distance {:.3} (angles {a1:+.3}, {a2:+.3}), {} q-jumps, {}",
            tr.controller,
            tr.distance.last().copied().unwrap_or(f64::NAN),
            q_jumps(tr),
            tr.termination
        );
    }
    if let Some(dir) = std::path::Path::new(&out).parent() {
        std::fs::create_dir_all(dir)?;
    }
    let scene = arm.scene();
    let id = format!("two_link_arm-seed-{seed}");
    synseek::record::save_atomically(out.as_ref(), "synseek", &id, synseek::record::layout(&scene, &traces), |rec| {
        synseek::record::log_to_stream(rec, "two_link_arm", &scene, &traces)?;
        traces.iter().try_for_each(|tr| log_arm(rec, tr))
    })?;
    println!("wrote {out}");
    Ok(())
}
