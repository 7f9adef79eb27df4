//! Section 4.5: the nonholonomic vehicle z' = θ_1 u_1 ψ, ψ' = u_2 S ψ (eq. (nonholonomicmodel)),
//! pushed forward by φ of eq. (24) to p = (μ, ψ) ∈ R × S1 × S1 ⊂ R^5 (eq.
//! (obstacle_avoidance_kinematics_nonholonomic)): b_1(p) = (Dφ(φ^-1(μ)) ψ, 0, 0), gated by the
//! unknown θ_1, and b_2(p) = (0, 0, 0, S ψ), with no unknown direction. The law
//! (eq. (obstacle_avoidance_kinematics_nonholonomic_ES_law), with the sign of NOTES erratum 1) is
//! the oscillatory law (11a) with T_1 = 1 on u_1 and the constant turning rate u_2 = 2π/ε.
//!
//! Its Lie-bracket average is not eq. (9): the proof of Prop. 5 averages the heading out too and
//! finds μ' = -(θ_1² γ / 2) Σ_{i=1,2} <b_i, ∇V_q> b_i with the holonomic b_i = Dφ e_i.

use nalgebra::{SVector, Vector2, Vector3};

use super::{Example, Initial, StudyExample, TrackingMetric, Vehicle, vehicle};
use crate::example::scene::{Projection, Scene, SceneDim};
use crate::math::controller::EsInput;
use crate::math::lanes::Real;
use crate::math::lanes::model::{LANE_INPUTS, LaneModel, MAX_CONSTANTS};
use crate::math::manifold::{Cylinder, sampler};
use crate::math::obstacle::Diffeomorphism;
use crate::math::obstacle::diffeomorphism::{jacobian_lanes, push_forward_lanes};
use crate::math::plant::Plant;
use crate::math::plant::drive_sum;
use crate::math::synergy::CylinderFamily;
use crate::math::uncertainty::Rng;

/// The unicycle in the chart: input 1 drives along the heading, input 2 turns it.
#[derive(Debug, Clone, Copy)]
pub struct NonholonomicPlant {
    /// φ of eq. (24) for the obstacle's bounding ball.
    pub chart: Diffeomorphism,
}

/// μ, the position part of p = (μ, ψ): its first three coordinates.
pub fn mu(p: &SVector<f64, 5>) -> Vector3<f64> {
    Vector3::new(p[0], p[1], p[2])
}

/// (v, 0, 0): a velocity of μ as a vector of R^5 (the heading unchanged).
fn lift(v: &Vector3<f64>) -> SVector<f64, 5> {
    SVector::<f64, 5>::new(v[0], v[1], v[2], 0.0, 0.0)
}

impl NonholonomicPlant {
    /// b_1 = (Dφ(φ^-1(μ)) ψ, 0, 0) and b_2 = (0, 0, 0, S ψ), S ψ = (ψ_2, -ψ_1) (Section 4.5), for
    /// one point and in lanes.
    #[inline(always)]
    pub fn columns<R: Real>(d0: R, p: &[R; 5]) -> [[R; 5]; 2] {
        let zero = R::splat(0.0);
        let drive = lift_lanes(&push_forward_lanes(&jacobian_lanes(d0, &mu_lanes(p)), &[p[3], p[4]]));
        [drive, [zero, zero, zero, p[4], -p[3]]]
    }
}

impl Plant<5> for NonholonomicPlant {
    type M = Cylinder;
    fn manifold(&self) -> &Cylinder {
        &Cylinder
    }
    fn inputs(&self) -> usize {
        2
    }
    /// Only the drive u_1 has an unknown gain θ_1.
    fn directions(&self) -> usize {
        1
    }
    fn direction_of(&self, i: usize) -> Option<usize> {
        (i == 0).then_some(0)
    }
    /// b_1 and b_2 ([`NonholonomicPlant::columns`]).
    fn b(&self, p: &SVector<f64, 5>, i: usize) -> SVector<f64, 5> {
        SVector::from(Self::columns(self.chart.d0, &p.data.0[0])[i])
    }
    /// Every b_i from one [`Self::columns`].
    fn weighted(&self, p: &SVector<f64, 5>, w: &[f64]) -> SVector<f64, 5> {
        let columns = Self::columns(self.chart.d0, &p.data.0[0]);
        SVector::from(drive_sum(self.inputs(), w, |i| columns[i]))
    }
    /// The averaged flow of the proof of Prop. 5, μ' = -(θ_1² γ / 2) Σ_{i=1,2} <b_i, ∇V_q> b_i with
    /// b_i = Dφ e_i. The heading is frozen (ψ' = 0): H_V of the proof has no heading (it is averaged
    /// out with the fast turning), and a frozen ψ keeps the state an exact copy of H_V's μ.
    fn averaged_flow(&self, p: &SVector<f64, 5>, grad: &SVector<f64, 5>, theta: &[i8], gamma: f64) -> SVector<f64, 5> {
        let th = theta[0] as f64;
        let jac = self.chart.jacobian_at(&mu(p));
        let g = mu(grad);
        let v = (0..2).fold(Vector3::zeros(), |acc, i| {
            let b = jac.column(i).into_owned();
            acc - b * (0.5 * gamma * th * th * g.dot(&b))
        });
        lift(&v)
    }
}

/// The nonholonomic vehicle example.
#[derive(Debug, Clone)]
pub struct Nonholonomic {
    /// The plane, the obstacle, the chart and the family.
    pub vehicle: Vehicle,
    /// The plant in the chart, with the heading.
    pub plant: NonholonomicPlant,
    /// ψ(0), a unit vector.
    pub psi0: Vector2<f64>,
    /// ε of the law, for the turning rate u_2 = 2π/ε.
    pub epsilon: f64,
}

impl Nonholonomic {
    /// The unicycle around `vehicle`'s obstacle with heading ψ(0) = `psi0` and the law's ε.
    pub fn new(vehicle: Vehicle, psi0: Vector2<f64>, epsilon: f64) -> Self {
        let plant = NonholonomicPlant { chart: vehicle.chart };
        Nonholonomic { vehicle, plant, psi0, epsilon }
    }
}

impl Example<5> for Nonholonomic {
    type Plant = NonholonomicPlant;
    type Family = CylinderFamily;

    /// Noise displaces the point as `uncertainty::noise` describes for this space.
    fn displacement(&self) -> Option<std::sync::Arc<dyn crate::math::uncertainty::displacement::Displacement>> {
        Some(std::sync::Arc::new(crate::math::uncertainty::displacement::PlaneShift(self.vehicle.chart)))
    }
    fn plant(&self) -> &NonholonomicPlant {
        &self.plant
    }
    fn family(&self) -> &CylinderFamily {
        &self.vehicle.family
    }
    /// p(0) = (φ(z(0)), ψ(0)).
    fn initial(&self) -> SVector<f64, 5> {
        let m = self.vehicle.chart.phi(&self.vehicle.z0);
        SVector::<f64, 5>::new(m[0], m[1], m[2], self.psi0[0], self.psi0[1])
    }
    /// (μ*, ψ(0)); the target is the set {μ*} × S1, the heading is free.
    fn target(&self) -> SVector<f64, 5> {
        let m = self.vehicle.mu_star();
        SVector::<f64, 5>::new(m[0], m[1], m[2], self.psi0[0], self.psi0[1])
    }
    /// ((ρ*, -ϑ*), ψ(0)); the heading is again free.
    fn bad_point(&self) -> SVector<f64, 5> {
        let m = self.vehicle.bad_mu();
        SVector::<f64, 5>::new(m[0], m[1], m[2], self.psi0[0], self.psi0[1])
    }
    /// |z - z*|, whatever the heading.
    fn distance(&self, p: &SVector<f64, 5>) -> f64 {
        self.vehicle.distance(p.as_slice())
    }
    fn display(&self, p: &SVector<f64, 5>) -> [f32; 3] {
        self.vehicle.display(p.as_slice())
    }
    /// (φ(z), ψ(0)): V_q depends on μ = φ(z) alone, so the heading is any.
    fn from_display(&self, xy: [f64; 2]) -> Option<SVector<f64, 5>> {
        self.vehicle.state_at(Vector2::new(xy[0], xy[1])).map(|m| SVector::<f64, 5>::new(m[0], m[1], m[2], self.psi0[0], self.psi0[1]))
    }
    /// ψ in the plane.
    fn heading(&self, p: &SVector<f64, 5>) -> Option<[f32; 3]> {
        Some([p[3] as f32, p[4] as f32, 0.0])
    }
    fn scene(&self) -> Scene {
        Scene { dim: SceneDim::Two, items: self.vehicle.scene_items(), rigid_body: false }
    }
    /// The pull of NOTES towards φ^-1(toward) (z# by default) in the plane, pushed forward to μ; it
    /// does not turn the heading.
    fn perturbation_toward(&self, p: &SVector<f64, 5>, amplitude: f64, radius: f64, toward: &SVector<f64, 5>) -> SVector<f64, 5> {
        lift(&self.vehicle.perturbation(p.as_slice(), amplitude, radius, toward.as_slice()))
    }
    fn clearance(&self, p: &SVector<f64, 5>) -> Option<f64> {
        Some(self.vehicle.clearance(p.as_slice()))
    }
    /// z = φ^-1(μ), where the clearance (a distance less r_v, 1-Lipschitz) is measured.
    fn clearance_point(&self, p: &SVector<f64, 5>) -> Option<[f64; 2]> {
        let z = self.vehicle.position(p.as_slice());
        Some([z[0], z[1]])
    }
    /// u_1: the law (11a) with oscillator 1; u_2 = 2π/ε.
    fn es_inputs(&self) -> Vec<EsInput> {
        vec![EsInput::Dither { oscillator: 0, quadrature: false }, EsInput::Constant(std::f64::consts::TAU / self.epsilon)]
    }
}

impl StudyExample<5> for Nonholonomic {
    /// Uniform by area on an annulus around the obstacle (see [`Vehicle::draw_position`]), with a
    /// uniform heading.
    fn draw_initial(&self, rng: &mut Rng) -> Initial {
        let p0 = self.vehicle.draw_position(rng);
        Initial { p0, psi0: Some(sampler::sphere(rng, 2)) }
    }
    fn projection(&self) -> Projection {
        Projection::Plane
    }
    fn tracking_metric(&self) -> TrackingMetric {
        TrackingMetric::Display
    }
    /// p0 is the position in the plane.
    fn start_of(&self, p: &SVector<f64, 5>) -> Vec<f64> {
        self.vehicle.position(p.as_slice()).as_slice().to_vec()
    }
}

/// μ of p = (μ, ψ) in lanes.
#[inline(always)]
fn mu_lanes<R: Real>(p: &[R; 5]) -> [R; 3] {
    [p[0], p[1], p[2]]
}

/// (v, 0, 0) in lanes, as `lift`.
#[inline(always)]
fn lift_lanes<R: Real>(v: &[R; 3]) -> [R; 5] {
    let zero = R::splat(0.0);
    [v[0], v[1], v[2], zero, zero]
}

impl LaneModel<5> for Nonholonomic {
    fn constants(&self) -> [f64; MAX_CONSTANTS] {
        self.vehicle.lane_constants()
    }
    /// b_1 w_1 + b_2 w_2, summed as `plant::drive` sums it (the zeros included, so that signed
    /// zeros agree).
    #[inline(always)]
    fn drive<R: Real>(k: &[R; MAX_CONSTANTS], p: &[R; 5], w: &[R; LANE_INPUTS]) -> [R; 5] {
        let b = NonholonomicPlant::columns(vehicle::lanes::d0(k), p);
        drive_sum(2, w, |i| b[i])
    }
    #[inline(always)]
    fn w<R: Real>(k: &[R; MAX_CONSTANTS], p: &[R; 5]) -> R {
        CylinderFamily::w_lanes(&vehicle::lanes::family(k), &mu_lanes(p))
    }
    #[inline(always)]
    fn value_and_min<R: Real>(k: &[R; MAX_CONSTANTS], p: &[R; 5], q: R) -> (R, R) {
        CylinderFamily::value_and_min_lanes(&vehicle::lanes::family(k), &mu_lanes(p), q)
    }
    /// The plane's pull pushed forward to μ; the heading is not pulled.
    #[inline(always)]
    fn perturbation<R: Real>(k: &[R; MAX_CONSTANTS], p: &[R; 5], a: R, r: R, toward: &[R; 5]) -> [R; 5] {
        lift_lanes(&vehicle::lanes::perturbation(k, &mu_lanes(p), a, r, &mu_lanes(toward)))
    }
    #[inline(always)]
    fn retract<R: Real>(p: &[R; 5]) -> [R; 5] {
        Cylinder::retract_lanes(p)
    }
    const WATCHES: bool = true;
    #[inline(always)]
    fn watched<R: Real>(k: &[R; MAX_CONSTANTS], p: &[R; 5]) -> [R; 2] {
        vehicle::lanes::position(k, &mu_lanes(p))
    }
}
