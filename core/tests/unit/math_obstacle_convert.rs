//! The tests of `math::obstacle::convert` (src/math/obstacle/convert.rs), from outside the crate: they use its public API (and `synseek_core::internals`).

use nalgebra::Vector2;
use synseek_core::internals::{from_parry, pose, to_parry};

#[test]
fn round_trip_and_rotation_sense() {
    let z = Vector2::new(0.25, -3.5);
    assert_eq!(from_parry(to_parry(&z)), z);
    // A quarter turn is counter-clockwise: e1 -> e2.
    let m = pose(&Vector2::new(1.0, 0.0), std::f64::consts::FRAC_PI_2);
    let moved = from_parry(m.transform_point(to_parry(&Vector2::x())));
    assert!((moved - Vector2::new(1.0, 1.0)).norm() < 1e-15);
}
