//! The one boundary between nalgebra (the rest of synseek) and glam (parry 0.31's math types):
//! points of the plane cross it here and nowhere else.

use nalgebra::Vector2;
use parry2d_f64::math::{Pose, Vector};

/// A point of the plane as parry sees it.
pub(super) fn to_parry(z: &Vector2<f64>) -> Vector {
    Vector::new(z[0], z[1])
}

/// A point of parry's as the rest of synseek sees it.
pub(super) fn from_parry(v: Vector) -> Vector2<f64> {
    Vector2::new(v.x, v.y)
}

/// The rigid placement z -> R(angle) z + translation.
pub(super) fn pose(translation: &Vector2<f64>, angle: f64) -> Pose {
    Pose::new(to_parry(translation), angle)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_and_rotation_sense() {
        let z = Vector2::new(0.25, -3.5);
        assert_eq!(from_parry(to_parry(&z)), z);
        // A quarter turn is counter-clockwise: e1 -> e2.
        let m = pose(&Vector2::new(1.0, 0.0), std::f64::consts::FRAC_PI_2);
        let moved = from_parry(m.transform_point(to_parry(&Vector2::x())));
        assert!((moved - Vector2::new(1.0, 1.0)).norm() < 1e-15);
    }
}
