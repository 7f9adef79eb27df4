//! The obstacle as the simulation sees it: its true shape (for clearance and collisions) and the
//! ball z_O + d0 B that bounds it (Section 4.2: "there exists z_O and d0 > 0 such that
//! O ⊂ z_O + d B for all d >= d0"), which is all the controller knows of it. The vehicle is a disk
//! of radius r_v; its clearance is parry's distance between that disk and the true shape, made
//! negative (minus the penetration depth) when they overlap.

use nalgebra::Vector2;
use parry2d_f64::math::Pose;
use parry2d_f64::query;
use parry2d_f64::shape::{Ball, SharedShape};

use super::ShapeConfig;
use super::convert::{from_parry, to_parry};

/// The obstacle O, its bounding ball and the vehicle's size.
#[derive(Debug, Clone)]
pub struct Obstacle {
    /// The description it was built from (for drawing its outline).
    pub config: ShapeConfig,
    /// The centre z_O of the bounding ball (parry's bounding sphere).
    pub center: Vector2<f64>,
    /// The radius d0 of the bounding ball.
    pub radius: f64,
    /// The radius r_v of the vehicle's disk.
    pub vehicle_radius: f64,
    pose: Pose,
    shape: SharedShape,
}

impl Obstacle {
    /// The obstacle of a validated shape ([`ShapeConfig::validate`]).
    pub fn new(config: ShapeConfig, vehicle_radius: f64) -> Self {
        let (pose, shape) = config.to_parry();
        let ball = shape.compute_bounding_sphere(&pose);
        Obstacle { config, center: from_parry(ball.center), radius: ball.radius, vehicle_radius, pose, shape }
    }

    /// Clearance between the vehicle's disk centred at z and the true shape: parry's distance
    /// between the two shapes when they are apart; when they touch or overlap, minus the
    /// penetration depth, r_v - dist(z, O) for a centre outside O and r_v + (depth of z in O) for a
    /// centre inside. For a compound the depth is the largest over the parts containing z (a lower
    /// bound of the depth in the union; the sign, which is what a collision needs, is exact).
    pub fn clearance(&self, z: &Vector2<f64>) -> f64 {
        let at = Pose::from_translation(to_parry(z));
        let vehicle = Ball::new(self.vehicle_radius);
        let apart = query::distance(&self.pose, &*self.shape, &at, &vehicle).map(|d| d.distance).unwrap_or(0.0);
        if apart > 0.0 {
            return apart;
        }
        let pt = to_parry(z);
        if self.contains(z) {
            -(self.vehicle_radius + self.depth(pt))
        } else {
            // Solid distances: 0 inside, exact outside, also for compounds (parry notes).
            -(self.vehicle_radius - self.shape.distance_to_point(&self.pose, pt, true))
        }
    }

    /// Whether the point z lies in the true shape (parry's `contains_point`, reliable for
    /// compounds, whose signed distances can be wrong on internal edges).
    pub fn contains(&self, z: &Vector2<f64>) -> bool {
        self.shape.contains_point(&self.pose, to_parry(z))
    }

    /// Whether the vehicle at z penetrates the obstacle: negative clearance or centre inside.
    pub fn penetrates(&self, z: &Vector2<f64>) -> bool {
        self.clearance(z) < 0.0 || self.contains(z)
    }

    /// Depth of a point inside the shape: its distance to the boundary of the deepest part.
    fn depth(&self, pt: parry2d_f64::math::Vector) -> f64 {
        let part_depth = |pose: &Pose, shape: &SharedShape| {
            if shape.contains_point(pose, pt) { -shape.distance_to_point(pose, pt, false) } else { 0.0 }
        };
        match self.shape.as_compound() {
            Some(c) => c.shapes().iter().map(|(p, s)| part_depth(&(self.pose * *p), s)).fold(0.0, f64::max),
            None => part_depth(&self.pose, &self.shape),
        }
    }
}
