//! Section 4.4: the rigid body R' = Σ_i R ê_i θ_i u_i on SO(3), as p = vec(R) ∈ R^9 with
//! b_i(p) = -(ê_i ⊗ I3) p = vec(R ê_i); target R* = I, bad point R# = diag(-1, 1, -1) (a rotation
//! by π about e2, a saddle of W).

use nalgebra::{Matrix3, SVector, Vector3};

use super::{Example, Initial, StudyExample, TrackingMetric};
use crate::example::scene::{Projection, Scene, SceneDim, SceneItem};
use crate::math::lanes::Real;
use crate::math::lanes::model::{LANE_INPUTS, LaneModel, MAX_CONSTANTS};
use crate::math::manifold::rotation::{unvec, vec};
use crate::math::manifold::{SO3, sampler};
use crate::math::perturbation::ambient_lanes;
use crate::math::plant::{Plant, drive_sum};
use crate::math::synergy::RotationFamily;
use crate::math::uncertainty::Rng;

/// The attitude kinematics: three body-axis inputs.
#[derive(Debug, Clone, Copy)]
pub struct AttitudePlant;

impl Plant<9> for AttitudePlant {
    type M = SO3;
    fn manifold(&self) -> &SO3 {
        &SO3
    }
    fn inputs(&self) -> usize {
        3
    }
    /// b_i(p) = vec(R ê_i) ([`AttitudePlant::b_lanes`]).
    fn b(&self, p: &SVector<f64, 9>, i: usize) -> SVector<f64, 9> {
        SVector::from(Self::b_lanes(&p.data.0[0], i))
    }
}

impl AttitudePlant {
    /// b_i(p) = vec(R ê_i) in lanes and for one point, column by column: R ê_1 = [0, r_3, -r_2],
    /// R ê_2 = [-r_3, 0, r_1], R ê_3 = [r_2, -r_1, 0] (r_k the columns of R, ê_i x = e_i × x).
    #[inline(always)]
    pub fn b_lanes<R: Real>(p: &[R; 9], i: usize) -> [R; 9] {
        let zero = [R::splat(0.0); 3];
        let col = |k: usize| crate::math::manifold::rotation::column(p, k);
        let neg = |k: usize| {
            let c = col(k);
            [-c[0], -c[1], -c[2]]
        };
        let cols = match i {
            0 => [zero, col(2), neg(1)],
            1 => [neg(2), zero, col(0)],
            _ => [col(1), neg(0), zero],
        };
        let mut out = [R::splat(0.0); 9];
        for k in 0..3 {
            out[3 * k..3 * k + 3].copy_from_slice(&cols[k]);
        }
        out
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
    fn displacement(&self) -> Option<std::sync::Arc<dyn crate::math::uncertainty::displacement::Displacement>> {
        Some(std::sync::Arc::new(crate::math::uncertainty::displacement::BodyRotation))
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

/// The rigid body's closed loop in lanes: k = (diag A, w).
impl LaneModel<9> for RigidBody {
    fn constants(&self) -> [f64; MAX_CONSTANTS] {
        let (a, axis) = self.family.lane_constants();
        let mut k = [0.0; MAX_CONSTANTS];
        k[..3].copy_from_slice(&a);
        k[3..6].copy_from_slice(&axis);
        k
    }
    /// Σ_i b_i(p) w_i, summed as `plant::drive` sums it.
    #[inline(always)]
    fn drive<R: Real>(_k: &[R; MAX_CONSTANTS], p: &[R; 9], w: &[R; LANE_INPUTS]) -> [R; 9] {
        drive_sum(3, w, |i| AttitudePlant::b_lanes(p, i))
    }
    #[inline(always)]
    fn w<R: Real>(k: &[R; MAX_CONSTANTS], p: &[R; 9]) -> R {
        RotationFamily::w_lanes(&[k[0], k[1], k[2]], p)
    }
    #[inline(always)]
    fn value_and_min<R: Real>(k: &[R; MAX_CONSTANTS], p: &[R; 9], q: R) -> (R, R) {
        RotationFamily::value_and_min_lanes(&[k[0], k[1], k[2]], &[k[3], k[4], k[5]], p, q)
    }
    /// The ambient pull projected on T_R SO(3) (`Example::perturbation_toward`'s default).
    #[inline(always)]
    fn perturbation<R: Real>(_k: &[R; MAX_CONSTANTS], p: &[R; 9], a: R, r: R, toward: &[R; 9]) -> [R; 9] {
        SO3::project_tangent_lanes(p, &ambient_lanes(p, a, r, toward))
    }
    #[inline(always)]
    fn retract<R: Real>(p: &[R; 9]) -> [R; 9] {
        SO3::retract_lanes(p)
    }
    const DISPLACES: bool = true;
    #[inline(always)]
    fn displace<R: Real>(m: &[R; crate::math::uncertainty::displacement::LANE_MAP], p: &[R; 9]) -> [R; 9] {
        crate::math::uncertainty::displacement::body_lanes(m, p)
    }
}
