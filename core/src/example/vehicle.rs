//! What the two vehicle examples (Sections 4.2 and 4.5) share: the plane with its obstacle O, the
//! diffeomorphism φ of eq. (24) for the ball that bounds O, the family after eq. (25) for the
//! target z*, the bad point z# = φ^-1(ρ*, -ϑ*) straight behind the obstacle, the adversarial pull
//! (NOTES) defined in the plane and pushed forward by Dφ, and the picture.

use nalgebra::{Vector2, Vector3};

use crate::example::scene::SceneItem;
use crate::math::lanes::model::MAX_CONSTANTS;
use crate::math::lanes::{Real, build};
use crate::math::obstacle::diffeomorphism::{jacobian_lanes, phi_inv_lanes, push_forward_lanes};
use crate::math::obstacle::{Diffeomorphism, Obstacle};
use crate::math::perturbation::{Perturbation, ambient_lanes};
use crate::math::synergy::{CircleFamily, CylinderFamily};
use crate::math::uncertainty::Rng;

/// Vertices of the polygon that draws a disk's outline.
const DISK_VERTICES: usize = 128;

/// A vehicle in the plane around one obstacle, from z(0) to z*.
#[derive(Debug, Clone)]
pub struct Vehicle {
    /// The obstacle's true shape (parry) and the vehicle's radius.
    pub obstacle: Obstacle,
    /// φ for the bounding ball z_O + d0 B.
    pub chart: Diffeomorphism,
    /// {V_q} for p* = φ(z*).
    pub family: CylinderFamily,
    /// z(0).
    pub z0: Vector2<f64>,
    /// z*.
    pub target: Vector2<f64>,
}

impl Vehicle {
    /// The vehicle around `obstacle`; z0 and target must lie outside its bounding ball.
    pub fn new(obstacle: Obstacle, z0: Vector2<f64>, target: Vector2<f64>) -> Self {
        let chart = Diffeomorphism { center: obstacle.center, d0: obstacle.radius };
        let p_star = chart.phi(&target);
        let family = CylinderFamily { rho_star: p_star[0], circle: CircleFamily { target: Vector2::new(p_star[1], p_star[2]) } };
        Vehicle { obstacle, chart, family, z0, target }
    }

    /// μ* = φ(z*) = (ρ*, ϑ*).
    pub fn mu_star(&self) -> Vector3<f64> {
        self.chart.phi(&self.target)
    }

    /// (ρ*, -ϑ*): where W(ϑ) has its maximum at the target's distance, the point a continuous law
    /// can be trapped at (NOTES, bad critical points).
    pub fn bad_mu(&self) -> Vector3<f64> {
        let m = self.mu_star();
        Vector3::new(m[0], -m[1], -m[2])
    }

    /// z = φ^-1(μ) from the first three coordinates of p.
    pub fn position(&self, p: &[f64]) -> Vector2<f64> {
        self.chart.phi_inv(&Vector3::new(p[0], p[1], p[2]))
    }

    /// μ = φ(z) for a point z of the plane outside the bounding ball (inside it, no state).
    pub fn state_at(&self, z: Vector2<f64>) -> Option<Vector3<f64>> {
        ((z - self.obstacle.center).norm() > self.obstacle.radius).then(|| self.chart.phi(&z))
    }

    /// |z - z*| in the plane (NOTES: Euclidean distance for vehicles).
    pub fn distance(&self, p: &[f64]) -> f64 {
        (self.position(p) - self.target).norm()
    }

    /// Clearance of the vehicle's disk to the true shape at z = φ^-1(μ).
    pub fn clearance(&self, p: &[f64]) -> f64 {
        self.obstacle.clearance(&self.position(p))
    }

    /// The pull of NOTES in the plane, d_z(z) = a β(|z - z#| / r) (z# - z), pushed forward to
    /// μ = φ(z) by Dφ(z) (the same vector field in the chart, as b_i = Dφ e_i is); z# = φ^-1 of
    /// the first three coordinates of `toward` (the bad point (ρ*, -ϑ*) by default).
    pub fn perturbation(&self, p: &[f64], amplitude: f64, radius: f64, toward: &[f64]) -> Vector3<f64> {
        // No pull without its Jacobian either (as the lanes compute it, `lanes::pull` below).
        if amplitude == 0.0 {
            return Vector3::zeros();
        }
        let z = self.position(p);
        let toward = self.position(toward);
        let dz = Perturbation { amplitude, radius, toward }.ambient(&z);
        self.chart.push_forward(&Vector3::new(p[0], p[1], p[2]), &dz)
    }

    /// A start for Monte Carlo studies: uniform (by area) on the annulus between the obstacle's
    /// bounding ball (plus the vehicle's radius and a margin of 5%) and twice the target's
    /// distance from its centre, rejecting points where the vehicle would touch the true shape.
    pub fn draw_position(&self, rng: &mut Rng) -> Vec<f64> {
        let o = &self.obstacle;
        let inner = (o.radius + o.vehicle_radius) * 1.05;
        let outer = (2.0 * (self.target - o.center).norm()).max(inner + 1.0);
        loop {
            let r = (rng.uniform() * (outer * outer - inner * inner) + inner * inner).sqrt();
            let a = 2.0 * std::f64::consts::PI * rng.uniform();
            let z = o.center + Vector2::new(r * a.cos(), r * a.sin());
            if o.clearance(&z) > 0.0 {
                return vec![z[0], z[1]];
            }
        }
    }

    /// [x, y, 0] for the point z = φ^-1(μ).
    pub fn display(&self, p: &[f64]) -> [f32; 3] {
        let z = self.position(p);
        [z[0] as f32, z[1] as f32, 0.0]
    }

    /// The obstacle's true outline (filled, one polygon per part), its bounding ball (dashed: what
    /// the controller avoids, labelled with d0), the target and the bad point.
    pub fn scene_items(&self) -> Vec<SceneItem> {
        let flat = |z: &Vector2<f64>| [z[0] as f32, z[1] as f32, 0.0];
        let outlines = self.obstacle.config.outlines(DISK_VERTICES);
        let many = outlines.len() > 1;
        let mut items: Vec<SceneItem> = outlines
            .iter()
            .enumerate()
            .map(|(k, o)| SceneItem::Polygon { name: if many { format!("obstacle/part_{}", k + 1) } else { "obstacle".into() }, points: o.iter().map(flat).collect(), color: [120, 120, 120, 90] })
            .collect();
        let (c, d0) = (self.obstacle.center, self.obstacle.radius);
        let ball = (0..=DISK_VERTICES)
            .map(|k| {
                let a = std::f64::consts::TAU * k as f64 / DISK_VERTICES as f64;
                flat(&(c + Vector2::new(a.cos(), a.sin()) * d0))
            })
            .collect();
        // Light blue dashes, so that the ball shows even where it coincides with a disk's outline.
        items.push(SceneItem::Curve { name: "bounding_ball".into(), points: ball, color: [150, 190, 255, 255], width: 0.025, dashed: true });
        // Its label on the ring, lower right, where it covers neither the shape nor the target.
        let corner = std::f64::consts::FRAC_1_SQRT_2;
        items.push(SceneItem::Marker {
            name: "bounding_ball/label".into(),
            position: flat(&(c + Vector2::new(corner, -corner) * d0)),
            color: [150, 190, 255, 255],
            radius: 0.04,
            label: format!("bounding ball, d0 = {d0:.2}"),
        });
        items.push(SceneItem::Marker { name: "target".into(), position: flat(&self.target), color: [255, 200, 0, 255], radius: 0.08, label: "z* (target)".into() });
        let bad = self.chart.phi_inv(&self.bad_mu());
        items.push(SceneItem::Marker { name: "bad_point".into(), position: flat(&bad), color: [60, 60, 60, 255], radius: 0.08, label: "z# (behind the obstacle)".into() });
        items
    }
}

/// The lane formulas the two vehicles share (`simulation::lanes::LaneModel`), over the numbers of
/// [`Vehicle::lane_constants`]: k = (z_O, d0, ρ*, e^ρ*, ϑ*).
pub(crate) mod lanes {
    use super::*;

    /// The family's numbers within k (`CylinderFamily::constants`).
    #[inline(always)]
    pub fn family<R: Real>(k: &[R; MAX_CONSTANTS]) -> [R; 4] {
        [k[3], k[4], k[5], k[6]]
    }

    /// d0 within k.
    #[inline(always)]
    pub fn d0<R: Real>(k: &[R; MAX_CONSTANTS]) -> R {
        k[2]
    }

    /// Dφ at μ, as [`Diffeomorphism::jacobian_at`].
    #[inline(always)]
    pub fn jacobian<R: Real>(k: &[R; MAX_CONSTANTS], mu: &[R; 3]) -> [[R; 2]; 3] {
        jacobian_lanes(d0(k), mu)
    }

    /// z = φ^-1(μ), as [`Vehicle::position`].
    #[inline(always)]
    pub fn position<R: Real>(k: &[R; MAX_CONSTANTS], mu: &[R; 3]) -> [R; 2] {
        phi_inv_lanes([k[0], k[1]], d0(k), mu)
    }

    /// The pull in the chart, as [`Vehicle::pull`] computes it (zero where a = 0).
    #[inline(always)]
    pub fn perturbation<R: Real>(k: &[R; MAX_CONSTANTS], mu: &[R; 3], a: R, r: R, toward: &[R; 3]) -> [R; 3] {
        let dz = ambient_lanes(&position(k, mu), a, r, &position(k, toward));
        let d = push_forward_lanes(&jacobian(k, mu), &dz);
        let none = a.eq(R::splat(0.0));
        build(R::splat(0.0), |n| R::select(none, R::splat(0.0), d[n]))
    }
}

impl Vehicle {
    /// The numbers the lane formulas read: z_O, d0, then the family's ρ*, e^ρ*, ϑ*.
    pub fn lane_constants(&self) -> [f64; MAX_CONSTANTS] {
        let f = self.family.constants();
        [self.chart.center[0], self.chart.center[1], self.chart.d0, f[0], f[1], f[2], f[3], 0.0]
    }
}
