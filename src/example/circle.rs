//! Section 4.1: the circle S1 with p' = S p θ_1 u_1 (eq. (21)), the family (22), target p* = (0, 1)
//! and bad point p# = (0, -1) (W's maximum).

use nalgebra::{SVector, Vector2};

use super::{Example, Initial, StudyExample, TrackingMetric, point3};
use crate::math::manifold::{Sphere, sampler};
use crate::math::plant::Plant;
use crate::example::scene::{Projection, Scene, SceneDim, SceneItem};
use crate::math::uncertainty::Rng;
use crate::math::synergy::CircleFamily;

/// The plant on S1: one input, b_1(p) = S p.
#[derive(Debug, Clone, Copy)]
pub struct CirclePlant;

impl Plant<2> for CirclePlant {
    type M = Sphere;
    fn manifold(&self) -> &Sphere {
        &Sphere
    }
    fn inputs(&self) -> usize {
        1
    }
    /// b_1(p) = S p = (p_2, -p_1).
    fn b(&self, p: &SVector<f64, 2>, _i: usize) -> SVector<f64, 2> {
        Vector2::new(p[1], -p[0])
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
    fn displacement(&self) -> Option<crate::math::uncertainty::noise::Displacement> {
        Some(crate::math::uncertainty::noise::Displacement::Circle)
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
}
