//! The one boundary between nalgebra (the rest of synseek) and glam (parry 0.31's math types):
//! points of the plane cross it here and nowhere else.

use nalgebra::Vector2;
use parry2d_f64::math::{Pose, Vector};

/// A point of the plane as parry sees it.
pub fn to_parry(z: &Vector2<f64>) -> Vector {
    Vector::new(z[0], z[1])
}

/// A point of parry's as the rest of synseek sees it.
pub fn from_parry(v: Vector) -> Vector2<f64> {
    Vector2::new(v.x, v.y)
}

/// The rigid placement z -> R(angle) z + translation.
pub fn pose(translation: &Vector2<f64>, angle: f64) -> Pose {
    Pose::new(to_parry(translation), angle)
}
