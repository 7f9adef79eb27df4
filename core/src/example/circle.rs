//! Section 4.1: the circle S1 with p' = S p θ_1 u_1 (eq. (21)), the family (22), target p* = (0, 1)
//! and bad point p# = (0, -1) (W's maximum).

use nalgebra::{SVector, Vector2};

use super::{Example, Initial, StudyExample, TrackingMetric, point3};
use crate::example::scene::{PaperLayout, Projection, Scene, SceneDim, SceneItem};
use crate::math::lanes::Real;
use crate::math::lanes::model::{LANE_INPUTS, LaneModel, MAX_CONSTANTS};
use crate::math::manifold::{UnitSphere, sampler};
use crate::math::perturbation::ambient_lanes;
use crate::math::plant::Plant;
use crate::math::plant::drive_sum;
use crate::math::synergy::CircleFamily;
use crate::math::uncertainty::Rng;

/// The plant on S1: one input, b_1(p) = S p.
#[derive(Debug, Clone, Copy)]
pub struct CirclePlant;

impl Plant<2> for CirclePlant {
    type M = UnitSphere;
    fn manifold(&self) -> &UnitSphere {
        &UnitSphere
    }
    fn inputs(&self) -> usize {
        1
    }
    /// b_1(p) = S p ([`CirclePlant::columns`]).
    fn b(&self, p: &SVector<f64, 2>, i: usize) -> SVector<f64, 2> {
        SVector::from(Self::columns(&p.data.0[0])[i])
    }
}

impl CirclePlant {
    /// b_1(p) = S p = (p_2, -p_1) (eq. (21)), for one point and in lanes.
    #[inline(always)]
    pub fn columns<R: Real>(p: &[R; 2]) -> [[R; 2]; 1] {
        [[p[1], -p[0]]]
    }
}

/// The S1 example.
#[derive(Debug, Clone)]
pub struct Circle {
    /// The family (22) for the target.
    pub family: CircleFamily,
    /// p(0).
    pub p0: Vector2<f64>,
}

impl Example<2> for Circle {
    type Plant = CirclePlant;
    type Family = CircleFamily;

    /// Noise displaces the point as `uncertainty::noise` describes for this space.
    fn displacement(&self) -> Option<std::sync::Arc<dyn crate::math::uncertainty::displacement::Displacement>> {
        Some(std::sync::Arc::new(crate::math::uncertainty::displacement::CircleRotation))
    }
    fn plant(&self) -> &CirclePlant {
        &CirclePlant
    }
    fn family(&self) -> &CircleFamily {
        &self.family
    }
    fn initial(&self) -> SVector<f64, 2> {
        self.p0
    }
    fn target(&self) -> SVector<f64, 2> {
        self.family.target
    }
    fn bad_point(&self) -> SVector<f64, 2> {
        -self.family.target
    }
    fn display(&self, p: &SVector<f64, 2>) -> [f32; 3] {
        point3(p.as_slice())
    }

    fn scene(&self) -> Scene {
        let circle = (0..=256)
            .map(|k| {
                let a = 2.0 * std::f64::consts::PI * k as f64 / 256.0;
                [a.cos() as f32, a.sin() as f32, 0.0]
            })
            .collect();
        Scene {
            dim: SceneDim::Two,
            items: vec![
                SceneItem::Curve { name: "S1".into(), points: circle, color: [140, 140, 140, 255], width: 0.01, dashed: false },
                SceneItem::Marker { name: "target".into(), position: self.display(&self.target()), color: [255, 200, 0, 255], radius: 0.05, label: "p* (target)".into() },
                SceneItem::Marker { name: "bad_point".into(), position: self.display(&self.bad_point()), color: [60, 60, 60, 255], radius: 0.05, label: "p# (bad critical point)".into() },
            ],
            rigid_body: false,
        }
    }
}

impl StudyExample<2> for Circle {
    /// Haar (uniform) on S1.
    fn draw_initial(&self, rng: &mut Rng) -> Initial {
        Initial { p0: sampler::sphere(rng, 2), psi0: None }
    }
    fn projection(&self) -> Projection {
        Projection::Plane
    }
    fn tracking_metric(&self) -> TrackingMetric {
        TrackingMetric::State
    }
    /// Fig. 1: the runs on the cylinder S1 × [0, T].
    fn paper_layout(&self) -> PaperLayout {
        PaperLayout::Cylinder
    }
}

/// The circle's closed loop in lanes: k = p*.
impl LaneModel<2> for Circle {
    fn constants(&self) -> [f64; MAX_CONSTANTS] {
        let mut k = [0.0; MAX_CONSTANTS];
        k[..2].copy_from_slice(self.family.target.as_slice());
        k
    }
    /// b_1(p) w_1 = S p w_1 (eq. (21)), summed as `plant::drive` sums it.
    #[inline(always)]
    fn drive<R: Real>(_k: &[R; MAX_CONSTANTS], p: &[R; 2], w: &[R; LANE_INPUTS]) -> [R; 2] {
        let b = CirclePlant::columns(p);
        drive_sum(1, w, |i| b[i])
    }
    #[inline(always)]
    fn w<R: Real>(k: &[R; MAX_CONSTANTS], p: &[R; 2]) -> R {
        CircleFamily::w_lanes(&[k[0], k[1]], p)
    }
    #[inline(always)]
    fn value_and_min<R: Real>(k: &[R; MAX_CONSTANTS], p: &[R; 2], q: R) -> (R, R) {
        CircleFamily::value_and_min_lanes(&[k[0], k[1]], p, q)
    }
    /// The ambient pull projected on T_pS1 (`Example::perturbation_toward`'s default).
    #[inline(always)]
    fn perturbation<R: Real>(_k: &[R; MAX_CONSTANTS], p: &[R; 2], a: R, r: R, toward: &[R; 2]) -> [R; 2] {
        UnitSphere::project_tangent_lanes(p, &ambient_lanes(p, a, r, toward))
    }
    #[inline(always)]
    fn retract<R: Real>(p: &[R; 2]) -> [R; 2] {
        UnitSphere::retract_lanes(p)
    }
    const DISPLACES: bool = true;
    #[inline(always)]
    fn displace<R: Real>(m: &[R; crate::math::uncertainty::displacement::LANE_MAP], p: &[R; 2]) -> [R; 2] {
        crate::math::uncertainty::displacement::circle_lanes(m, p)
    }
}
