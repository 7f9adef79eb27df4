//! Section 4.2: target seeking with obstacle avoidance for the single integrator
//! z' = Σ_i e_i θ_i u_i in the plane, pushed forward by φ of eq. (24) to p' = Σ_i b_i(p) θ_i u_i on
//! R × S1 with b_i(p) = Dφ(φ^-1(p)) e_i, i = 1, 2. θ_1 switches, θ_2 = 1; one oscillator (T_1 = 1)
//! drives both inputs in quadrature (u_1 from η, u_2 from S η), which the paper's "π/2 phase shift"
//! is and which makes the Lie-bracket cross terms cancel (NOTES).

use nalgebra::{SVector, Vector2};

use super::{Example, Initial, StudyExample, TrackingMetric, Vehicle, vehicle};
use crate::example::scene::{Projection, Scene, SceneDim};
use crate::math::controller::EsInput;
use crate::math::lanes::Real;
use crate::math::lanes::model::{LANE_INPUTS, LaneModel, MAX_CONSTANTS};
use crate::math::manifold::Cylinder;
use crate::math::obstacle::Diffeomorphism;
use crate::math::obstacle::diffeomorphism::jacobian_lanes;
use crate::math::plant::Plant;
use crate::math::plant::drive_sum;
use crate::math::synergy::CylinderFamily;
use crate::math::uncertainty::Rng;

/// The single integrator in the chart: two inputs, b_i(p) = Dφ(φ^-1(p)) e_i.
#[derive(Debug, Clone, Copy)]
pub struct HolonomicPlant {
    /// φ of eq. (24) for the obstacle's bounding ball.
    pub chart: Diffeomorphism,
}

impl Plant<3> for HolonomicPlant {
    type M = Cylinder;
    fn manifold(&self) -> &Cylinder {
        &Cylinder
    }
    fn inputs(&self) -> usize {
        2
    }
    /// b_i(p) = Dφ(φ^-1(p)) e_i ([`HolonomicPlant::columns`]).
    fn b(&self, p: &SVector<f64, 3>, i: usize) -> SVector<f64, 3> {
        SVector::from(Self::columns(self.chart.d0, &p.data.0[0])[i])
    }
    /// Every b_i from one [`Self::columns`].
    fn weighted(&self, p: &SVector<f64, 3>, w: &[f64]) -> SVector<f64, 3> {
        let columns = Self::columns(self.chart.d0, &p.data.0[0]);
        SVector::from(drive_sum(self.inputs(), w, |i| columns[i]))
    }
}

impl HolonomicPlant {
    /// b_i(p) = Dφ(φ^-1(p)) e_i, the columns of Dφ (Section 4.2), for one point and in lanes.
    #[inline(always)]
    pub fn columns<R: Real>(d0: R, p: &[R; 3]) -> [[R; 3]; 2] {
        let j = jacobian_lanes(d0, p);
        [[j[0][0], j[1][0], j[2][0]], [j[0][1], j[1][1], j[2][1]]]
    }
}

/// The holonomic vehicle example.
#[derive(Debug, Clone)]
pub struct Holonomic {
    /// The plane, the obstacle, the chart and the family.
    pub vehicle: Vehicle,
    /// The plant in the chart.
    pub plant: HolonomicPlant,
}

impl Holonomic {
    /// The holonomic vehicle around `vehicle`'s obstacle.
    pub fn new(vehicle: Vehicle) -> Self {
        let plant = HolonomicPlant { chart: vehicle.chart };
        Holonomic { vehicle, plant }
    }
}

impl Example<3> for Holonomic {
    type Plant = HolonomicPlant;
    type Family = CylinderFamily;

    /// Noise displaces the point as `uncertainty::noise` describes for this space.
    fn displacement(&self) -> Option<std::sync::Arc<dyn crate::math::uncertainty::displacement::Displacement>> {
        Some(std::sync::Arc::new(crate::math::uncertainty::displacement::PlaneShift(self.vehicle.chart)))
    }
    fn plant(&self) -> &HolonomicPlant {
        &self.plant
    }
    fn family(&self) -> &CylinderFamily {
        &self.vehicle.family
    }
    /// p(0) = φ(z(0)).
    fn initial(&self) -> SVector<f64, 3> {
        self.vehicle.chart.phi(&self.vehicle.z0)
    }
    /// p* = φ(z*).
    fn target(&self) -> SVector<f64, 3> {
        self.vehicle.mu_star()
    }
    /// p# = (ρ*, -ϑ*).
    fn bad_point(&self) -> SVector<f64, 3> {
        self.vehicle.bad_mu()
    }
    fn distance(&self, p: &SVector<f64, 3>) -> f64 {
        self.vehicle.distance(p.as_slice())
    }
    fn display(&self, p: &SVector<f64, 3>) -> [f32; 3] {
        self.vehicle.display(p.as_slice())
    }
    /// μ = φ(z) (eq. (24)): the level sets of V_q are drawn in the plane through it.
    fn from_display(&self, xy: [f64; 2]) -> Option<SVector<f64, 3>> {
        self.vehicle.state_at(Vector2::new(xy[0], xy[1]))
    }
    fn scene(&self) -> Scene {
        Scene { dim: SceneDim::Two, items: self.vehicle.scene_items(), rigid_body: false }
    }
    /// The pull of NOTES towards φ^-1(toward) (z# by default) in the plane, pushed forward by Dφ.
    fn perturbation_toward(&self, p: &SVector<f64, 3>, amplitude: f64, radius: f64, toward: &SVector<f64, 3>) -> SVector<f64, 3> {
        self.vehicle.perturbation(p.as_slice(), amplitude, radius, toward.as_slice())
    }
    fn clearance(&self, p: &SVector<f64, 3>) -> Option<f64> {
        Some(self.vehicle.clearance(p.as_slice()))
    }
    /// z = φ^-1(μ), where the clearance (a distance less r_v, 1-Lipschitz) is measured.
    fn clearance_point(&self, p: &SVector<f64, 3>) -> Option<[f64; 2]> {
        let z = self.vehicle.position(p.as_slice());
        Some([z[0], z[1]])
    }
    /// One oscillator for both inputs: u_1 from η_1, u_2 from S η_1 (Section 4.2).
    fn es_inputs(&self) -> Vec<EsInput> {
        vec![EsInput::Dither { oscillator: 0, quadrature: false }, EsInput::Dither { oscillator: 0, quadrature: true }]
    }
}

impl StudyExample<3> for Holonomic {
    /// Uniform by area on an annulus around the obstacle (see [`Vehicle::draw_position`]).
    fn draw_initial(&self, rng: &mut Rng) -> Initial {
        Initial { p0: self.vehicle.draw_position(rng), psi0: None }
    }
    fn projection(&self) -> Projection {
        Projection::Plane
    }
    fn tracking_metric(&self) -> TrackingMetric {
        TrackingMetric::Display
    }
    /// p0 is the position in the plane.
    fn start_of(&self, p: &SVector<f64, 3>) -> Vec<f64> {
        self.vehicle.position(p.as_slice()).as_slice().to_vec()
    }
}

impl LaneModel<3> for Holonomic {
    fn constants(&self) -> [f64; MAX_CONSTANTS] {
        self.vehicle.lane_constants()
    }
    /// b_1 w_1 + b_2 w_2 with b_i the columns of Dφ, summed as `plant::drive` sums it.
    #[inline(always)]
    fn drive<R: Real>(k: &[R; MAX_CONSTANTS], p: &[R; 3], w: &[R; LANE_INPUTS]) -> [R; 3] {
        let b = HolonomicPlant::columns(vehicle::lanes::d0(k), p);
        drive_sum(2, w, |i| b[i])
    }
    #[inline(always)]
    fn w<R: Real>(k: &[R; MAX_CONSTANTS], p: &[R; 3]) -> R {
        CylinderFamily::w_lanes(&vehicle::lanes::family(k), p)
    }
    #[inline(always)]
    fn value_and_min<R: Real>(k: &[R; MAX_CONSTANTS], p: &[R; 3], q: R) -> (R, R) {
        CylinderFamily::value_and_min_lanes(&vehicle::lanes::family(k), p, q)
    }
    #[inline(always)]
    fn perturbation<R: Real>(k: &[R; MAX_CONSTANTS], p: &[R; 3], a: R, r: R, toward: &[R; 3]) -> [R; 3] {
        vehicle::lanes::perturbation(k, p, a, r, toward)
    }
    #[inline(always)]
    fn retract<R: Real>(p: &[R; 3]) -> [R; 3] {
        Cylinder::retract_lanes(p)
    }
    const WATCHES: bool = true;
    #[inline(always)]
    fn watched<R: Real>(k: &[R; MAX_CONSTANTS], p: &[R; 3]) -> [R; 2] {
        vehicle::lanes::position(k, p)
    }
}
