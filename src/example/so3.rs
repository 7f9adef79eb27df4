//! Section 4.4: the rigid body R' = Σ_i R ê_i θ_i u_i on SO(3), as p = vec(R) ∈ R^9 with
//! b_i(p) = -(ê_i ⊗ I3) p = vec(R ê_i); target R* = I, bad point R# = diag(-1, 1, -1) (a rotation
//! by π about e2, a saddle of W).

use nalgebra::{Matrix3, SVector, Vector3};

use super::{Example, Initial, StudyExample, TrackingMetric};
use crate::math::manifold::{Rotations, sampler};
use crate::math::manifold::rotation::{hat, unvec, vec};
use crate::math::plant::Plant;
use crate::example::scene::{Projection, Scene, SceneDim, SceneItem};
use crate::math::uncertainty::Rng;
use crate::math::synergy::RotationFamily;

/// The attitude kinematics: three body-axis inputs.
#[derive(Debug, Clone, Copy)]
pub struct AttitudePlant;

impl Plant<9> for AttitudePlant {
    type M = Rotations;
    fn manifold(&self) -> &Rotations {
        &Rotations
    }
    fn inputs(&self) -> usize {
        3
    }
    /// b_i(p) = vec(R ê_i).
    fn b(&self, p: &SVector<f64, 9>, i: usize) -> SVector<f64, 9> {
        let mut e = Vector3::zeros();
        e[i] = 1.0;
        vec(&(unvec(p) * hat(&e)))
    }
}

/// The SO(3) example.
#[derive(Debug, Clone)]
pub struct RigidBody {
    /// The SO(3) family of Section 4.4.
    pub family: RotationFamily,
    /// R(0).
    pub r0: Matrix3<f64>,
}

impl Example<9> for RigidBody {
    type Plant = AttitudePlant;
    type Family = RotationFamily;

    /// Noise displaces the point as `uncertainty::noise` describes for this space.
    fn displacement(&self) -> Option<crate::math::uncertainty::noise::Displacement> {
        Some(crate::math::uncertainty::noise::Displacement::Body)
    }
    fn plant(&self) -> &AttitudePlant {
        &AttitudePlant
    }
    fn family(&self) -> &RotationFamily {
        &self.family
    }
    fn initial(&self) -> SVector<f64, 9> {
        vec(&self.r0)
    }
    fn target(&self) -> SVector<f64, 9> {
        vec(&Matrix3::identity())
    }
    fn bad_point(&self) -> SVector<f64, 9> {
        vec(&Matrix3::from_diagonal(&Vector3::new(-1.0, 1.0, -1.0)))
    }
    /// The body z-axis R e3 (the third column), traced on the unit sphere as in Fig. 4.
    fn display(&self, p: &SVector<f64, 9>) -> [f32; 3] {
        [p[6] as f32, p[7] as f32, p[8] as f32]
    }
    fn attitude(&self, p: &SVector<f64, 9>) -> Option<[[f32; 3]; 3]> {
        let r = unvec(p);
        Some(std::array::from_fn(|i| std::array::from_fn(|j| r[(i, j)] as f32)))
    }

    fn scene(&self) -> Scene {
        Scene {
            dim: SceneDim::Three,
            items: vec![
                SceneItem::Sphere { name: "body_z_sphere".into(), radius: 1.0, color: [150, 150, 150, 30] },
                SceneItem::Marker { name: "target".into(), position: self.display(&self.target()), color: [255, 200, 0, 255], radius: 0.05, label: "R* e3 (target)".into() },
                SceneItem::Marker { name: "bad_point".into(), position: self.display(&self.bad_point()), color: [60, 60, 60, 255], radius: 0.05, label: "R# e3 (bad point)".into() },
            ],
            rigid_body: true,
        }
    }
}

impl StudyExample<9> for RigidBody {
    /// Haar (uniform) on SO(3).
    fn draw_initial(&self, rng: &mut Rng) -> Initial {
        Initial { p0: sampler::rotation(rng), psi0: None }
    }
    /// The body z-axis R e3 on the sphere.
    fn projection(&self) -> Projection {
        Projection::SphereSide
    }
    fn tracking_metric(&self) -> TrackingMetric {
        TrackingMetric::State
    }
}
