//! Section 4.3: the sphere S2 with b_i(p) = e_i - <p, e_i> p (i = 1, 2, 3), the family of Section
//! 4.3, target p* = (0, 0, 1), p*_⊥ = (0, 1, 0) and bad point p# = -p* (W's maximum).

use nalgebra::{SVector, Vector3};

use super::{Example, Initial, StudyExample, TrackingMetric, point3};
use crate::example::scene::{Projection, Scene, SceneDim, SceneItem};
use crate::math::lanes::Real;
use crate::math::lanes::model::{LANE_INPUTS, LaneModel, MAX_CONSTANTS};
use crate::math::manifold::{UnitSphere, sampler};
use crate::math::perturbation::ambient_lanes;
use crate::math::plant::Plant;
use crate::math::plant::drive_sum;
use crate::math::synergy::SphereFamily;
use crate::math::uncertainty::Rng;

/// The plant on S2: three inputs, b_i(p) = e_i - <p, e_i> p (the projected coordinate axes).
#[derive(Debug, Clone, Copy)]
pub struct SpherePlant;

impl Plant<3> for SpherePlant {
    type M = UnitSphere;
    fn manifold(&self) -> &UnitSphere {
        &UnitSphere
    }
    fn inputs(&self) -> usize {
        3
    }
    /// b_i(p) = e_i - <p, e_i> p ([`SpherePlant::columns`]).
    fn b(&self, p: &SVector<f64, 3>, i: usize) -> SVector<f64, 3> {
        SVector::from(Self::columns(&p.data.0[0])[i])
    }
    /// Every b_i from one [`Self::columns`].
    fn weighted(&self, p: &SVector<f64, 3>, w: &[f64]) -> SVector<f64, 3> {
        let columns = Self::columns(&p.data.0[0]);
        SVector::from(drive_sum(self.inputs(), w, |i| columns[i]))
    }
}

impl SpherePlant {
    /// b_i(p) = e_i - p p_i, i = 1, 2, 3 (Section 4.3), for one point and in lanes.
    #[inline(always)]
    pub fn columns<R: Real>(p: &[R; 3]) -> [[R; 3]; 3] {
        let e = |n: usize, i: usize| R::splat(if n == i { 1.0 } else { 0.0 });
        let column = |i: usize| [e(0, i) - p[0] * p[i], e(1, i) - p[1] * p[i], e(2, i) - p[2] * p[i]];
        [column(0), column(1), column(2)]
    }
}

/// The S2 example.
#[derive(Debug, Clone)]
pub struct Sphere2 {
    /// The S2 family of Section 4.3.
    pub family: SphereFamily,
    /// p(0).
    pub p0: Vector3<f64>,
}

impl Example<3> for Sphere2 {
    type Plant = SpherePlant;
    type Family = SphereFamily;

    /// Noise displaces the point as `uncertainty::noise` describes for this space.
    fn displacement(&self) -> Option<std::sync::Arc<dyn crate::math::uncertainty::displacement::Displacement>> {
        Some(std::sync::Arc::new(crate::math::uncertainty::displacement::SphereRotation))
    }
    fn plant(&self) -> &SpherePlant {
        &SpherePlant
    }
    fn family(&self) -> &SphereFamily {
        &self.family
    }
    fn initial(&self) -> SVector<f64, 3> {
        self.p0
    }
    fn target(&self) -> SVector<f64, 3> {
        self.family.target
    }
    fn bad_point(&self) -> SVector<f64, 3> {
        -self.family.target
    }
    fn display(&self, p: &SVector<f64, 3>) -> [f32; 3] {
        point3(p.as_slice())
    }

    fn scene(&self) -> Scene {
        Scene {
            dim: SceneDim::Three,
            items: vec![
                SceneItem::Sphere { name: "S2".into(), radius: 1.0, color: [150, 150, 150, 40] },
                SceneItem::Marker { name: "target".into(), position: self.display(&self.target()), color: [255, 200, 0, 255], radius: 0.05, label: "p* (target)".into() },
                SceneItem::Marker { name: "bad_point".into(), position: self.display(&self.bad_point()), color: [60, 60, 60, 255], radius: 0.05, label: "p# (bad critical point)".into() },
            ],
            rigid_body: false,
        }
    }
}

impl StudyExample<3> for Sphere2 {
    /// Haar (uniform) on S2.
    fn draw_initial(&self, rng: &mut Rng) -> Initial {
        Initial { p0: sampler::sphere(rng, 3), psi0: None }
    }
    fn projection(&self) -> Projection {
        Projection::SphereSide
    }
    fn tracking_metric(&self) -> TrackingMetric {
        TrackingMetric::State
    }
}

/// The sphere's closed loop in lanes: k = (p*, p*_⊥).
impl LaneModel<3> for Sphere2 {
    fn constants(&self) -> [f64; MAX_CONSTANTS] {
        let mut k = [0.0; MAX_CONSTANTS];
        k[..3].copy_from_slice(self.family.target.as_slice());
        k[3..6].copy_from_slice(self.family.perp.as_slice());
        k
    }
    /// Σ_i b_i(p) w_i, summed as `plant::drive` sums it.
    #[inline(always)]
    fn drive<R: Real>(_k: &[R; MAX_CONSTANTS], p: &[R; 3], w: &[R; LANE_INPUTS]) -> [R; 3] {
        let b = SpherePlant::columns(p);
        drive_sum(3, w, |i| b[i])
    }
    #[inline(always)]
    fn w<R: Real>(k: &[R; MAX_CONSTANTS], p: &[R; 3]) -> R {
        SphereFamily::w_lanes(&[k[0], k[1], k[2]], p)
    }
    #[inline(always)]
    fn value_and_min<R: Real>(k: &[R; MAX_CONSTANTS], p: &[R; 3], q: R) -> (R, R) {
        SphereFamily::value_and_min_lanes(&[k[0], k[1], k[2]], &[k[3], k[4], k[5]], p, q)
    }
    /// The ambient pull projected on T_pS2 (`Example::perturbation_toward`'s default).
    #[inline(always)]
    fn perturbation<R: Real>(_k: &[R; MAX_CONSTANTS], p: &[R; 3], a: R, r: R, toward: &[R; 3]) -> [R; 3] {
        UnitSphere::project_tangent_lanes(p, &ambient_lanes(p, a, r, toward))
    }
    #[inline(always)]
    fn retract<R: Real>(p: &[R; 3]) -> [R; 3] {
        UnitSphere::retract_lanes(p)
    }
    const DISPLACES: bool = true;
    #[inline(always)]
    fn displace<R: Real>(m: &[R; crate::math::uncertainty::displacement::LANE_MAP], p: &[R; 3]) -> [R; 3] {
        crate::math::uncertainty::displacement::sphere_lanes(m, p)
    }
}
