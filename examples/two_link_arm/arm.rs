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
//! own critical points elsewhere. The scene draws the arm's reach, its target and bad poses and
//! the torus's square chart; the runs are drawn by their end effector.
//!
//! The arm is registered as a user's crate would register its own system (a `Registration` with
//! its builder and two scenario files, `arm` and `arm-escape`). `main.rs` hands the registry to
//! the whole command line; the integration tests and the Python extension of
//! `python/examples/arm_extension` include this file for [`registry`].

use std::f64::consts::PI;

use serde::Deserialize;
use synseek::error::InputError;
use synseek::example::scene::{Projection, Scene, SceneDim, SceneItem};
use synseek::example::{Example, Initial, StudyExample, TrackingMetric};
use synseek::math::manifold::{Product, UnitSphere};
use synseek::math::plant::Plant;
use synseek::math::synergy::{CircleFamily, ProductFamily};
use synseek::math::uncertainty::Rng;
use synseek::math::uncertainty::displacement::{Displacement, TorusRotations};
use synseek::nalgebra::{SVector, Vector2, Vector4};
use synseek::simulation::scenario::{Built, Checker, Registration, Registry, ScenarioConfig, system_params};

/// Link lengths (m).
const L1: f64 = 1.0;
const L2: f64 = 0.8;
/// The square chart of T², angles in [-π/2, 3π/2) so that no critical point lies on its edge,
/// drawn to the right of the arm: a = (-π/2, -π/2) at `CHART_ORIGIN`, a side of `CHART_SIDE`.
const CHART_ORIGIN: [f64; 2] = [2.4, -1.8];
const CHART_SIDE: f64 = 3.6;
type Torus = Product<UnitSphere, UnitSphere, 2, 2>;
const TORUS: Torus = Product { first: UnitSphere, second: UnitSphere };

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
#[derive(Debug, Clone)]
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
        let ring = |r: f64| {
            (0..=128)
                .map(|k| {
                    let a = 2.0 * PI * k as f64 / 128.0;
                    [(r * a.cos()) as f32, (r * a.sin()) as f32, 0.0]
                })
                .collect()
        };
        let arm = |a1: f64, a2: f64| links(pose(a1, a2).as_slice()).iter().map(|p| [p[0], p[1], 0.0]).collect();
        let (x0, y0, s) = (CHART_ORIGIN[0] as f32, CHART_ORIGIN[1] as f32, CHART_SIDE as f32);
        let mut items = vec![
            SceneItem::Curve { name: "reach".into(), points: ring(L1 + L2), color: [140, 140, 140, 255], width: 0.01, dashed: true },
            SceneItem::Curve { name: "target_pose".into(), points: arm(0.0, 0.0), color: [255, 200, 0, 255], width: 0.02, dashed: false },
            SceneItem::Curve { name: "bad_pose".into(), points: arm(PI, PI), color: [60, 60, 60, 255], width: 0.02, dashed: true },
            SceneItem::Curve {
                name: "chart".into(),
                points: vec![[x0, y0, 0.0], [x0 + s, y0, 0.0], [x0 + s, y0 + s, 0.0], [x0, y0 + s, 0.0], [x0, y0, 0.0]],
                color: [140, 140, 140, 255],
                width: 0.01,
                dashed: false,
            },
            SceneItem::Marker { name: "chart_target".into(), position: chart((0.0, 0.0)), color: [255, 200, 0, 255], radius: 0.06, label: "a* = (0, 0)".into() },
        ];
        for (name, a, label) in [("chart_bad_pi_0", (PI, 0.0), "(π, 0)"), ("chart_bad_0_pi", (0.0, PI), "(0, π)"), ("chart_bad_pi_pi", (PI, PI), "(π, π) start")] {
            items.push(SceneItem::Marker { name: name.into(), position: chart(a), color: [60, 60, 60, 255], radius: 0.06, label: label.into() });
        }
        Scene { dim: SceneDim::Two, items, rigid_body: false }
    }
    /// Each joint turned by its own noise angle.
    fn displacement(&self) -> Option<std::sync::Arc<dyn Displacement>> {
        Some(std::sync::Arc::new(TorusRotations(2)))
    }
}

/// What the studies need: uniform joint angles for Monte Carlo, the plane for the figure, the
/// distance of the states for the eps-sweep.
impl StudyExample<4> for Arm {
    fn draw_initial(&self, rng: &mut Rng) -> Initial {
        let (a1, a2) = (2.0 * PI * rng.uniform(), 2.0 * PI * rng.uniform());
        Initial { p0: pose(a1, a2).as_slice().to_vec(), psi0: None }
    }
    fn projection(&self) -> Projection {
        Projection::Plane
    }
    fn tracking_metric(&self) -> TrackingMetric {
        TrackingMetric::State
    }
}

/// The arm's own table of a scenario file, `[system]`: the start p(0) ∈ T² ⊂ R^4.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Params {
    p0: Vec<f64>,
}

/// Checks `[system]` and builds the arm: p0 is (cos a1, sin a1, cos a2, sin a2), each pair within
/// 1e-6 of the unit circle.
fn build(c: &ScenarioConfig, ck: &Checker) -> Result<Built, InputError> {
    let params: Params = system_params(c, ck)?;
    let p = ck.vector("system.p0", &params.p0, 4)?;
    for k in 0..2 {
        ck.on_manifold("system.p0", (p[2 * k].hypot(p[2 * k + 1]) - 1.0).abs(), "the torus T² (each joint's pair on the unit circle)")?;
    }
    let p0 = pose(p[1].atan2(p[0]), p[3].atan2(p[2]));
    let joint = CircleFamily { target: Vector2::new(1.0, 0.0) };
    Built::new::<4, _>(Arm { family: ProductFamily::new(joint, joint), p0 }, "the torus T² of the joint angles")
}

/// The arm's registration: its claim, its builder and its two scenario files.
pub fn registration() -> Registration {
    Registration::new(
        "arm",
        "A two-link arm on T² (a system beyond the paper): from (π, π), W's maximum held by the pull, the hybrid law stretches the arm; the non-hybrid ES law stays folded.",
        build,
    )
    .scenario("arm", include_str!("scenarios/arm.toml"))
    .scenario("arm-escape", include_str!("scenarios/arm-escape.toml"))
}

/// The paper's examples and the arm.
pub fn registry() -> Result<Registry, InputError> {
    Registry::builtin().with(registration())
}
