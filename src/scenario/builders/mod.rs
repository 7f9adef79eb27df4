//! One builder per built-in example: the checks of the fields only that example reads (its initial
//! state on its manifold, its target, its family's data, its obstacle), then the example itself.
//! The checks every example shares are in `validate`; the list of builders is `registry`.

pub mod circle;
pub mod holonomic;
pub mod nonholonomic;
pub mod so3;
pub mod sphere;

use nalgebra::{Matrix3, SVector, Vector2};

use super::validate::num;
use super::{Checker, ScenarioConfig, Shape};
use crate::error::{InputError, refuse};
use crate::example::Vehicle;
use crate::manifold::{Manifold, Rotations, Sphere};
use crate::obstacle::Obstacle;
use crate::synergy::PotentialFamily;

/// The shape of an example with `r` directions (all switching) and `osc` oscillators.
pub fn shape<const N: usize, F: PotentialFamily<N>>(r: usize, osc: usize, f: &F, manifold: &'static str) -> Shape {
    Shape { directions: r, switching: vec![true; r], oscillators: osc, delta_range: f.delta_range(), modes: f.modes(), manifold }
}

/// Refuses the vehicles' fields in a scenario of an example without an obstacle.
pub fn no_vehicle_fields(ck: &Checker, c: &ScenarioConfig) -> Result<(), InputError> {
    for (field, given) in [("obstacle", c.obstacle.is_some()), ("vehicle_radius", c.vehicle_radius.is_some()), ("psi0", c.psi0.is_some())] {
        if given {
            return refuse(ck.origin, field, "only the vehicle examples (holonomic, nonholonomic) have an obstacle, a vehicle radius and a heading");
        }
    }
    Ok(())
}

/// A point of S^{N-1} given in R^N, within 1e-6 of the sphere, then normalised.
pub fn unit<const N: usize>(ck: &Checker, field: &str, v: &[f64]) -> Result<SVector<f64, N>, InputError> {
    let p = SVector::<f64, N>::from_column_slice(&ck.vector(field, v, N)?);
    ck.on_manifold(field, Manifold::<N>::distance_to(&Sphere, &p), "the unit sphere")?;
    Ok(Manifold::<N>::retract(&Sphere, &p))
}

/// A rotation given as 9 numbers, row by row, within 1e-6 of SO(3), then projected onto it.
pub fn rotation(ck: &Checker, field: &str, v: &[f64]) -> Result<Matrix3<f64>, InputError> {
    let r = Matrix3::from_row_slice(&ck.vector(field, v, 9)?);
    let p = crate::manifold::rotation::vec(&r);
    ck.on_manifold(field, Rotations.distance_to(&p), "SO(3) (R^T R = I, det R = 1)")?;
    Ok(crate::manifold::rotation::unvec(&Rotations.retract(&p)))
}

/// The vehicles' plane: the obstacle (its shape checked), the start z(0) and the target z*, both
/// outside the ball z_O + d0 B that bounds the obstacle (where φ of eq. (24) is defined; for the
/// target this is Assumption 6) and with the vehicle's disk clear of the true shape.
pub fn vehicle(ck: &Checker, c: &ScenarioConfig) -> Result<Vehicle, InputError> {
    let Some(shape) = &c.obstacle else {
        return refuse(
            ck.origin,
            "obstacle",
            "the vehicle examples need an [obstacle] table: shape = \"disk\" (center, radius), \"box\" (center, half_extents, rotation), \"convex_polygon\" (points) or \"compound\" (parts)",
        );
    };
    shape.validate().map_err(|e| InputError::new(format!("{}: obstacle.{}", ck.origin, e.field), e.message))?;
    let rv = ck.non_negative("vehicle_radius", c.vehicle_radius.unwrap_or(0.05))?;
    let obstacle = Obstacle::new(shape.clone(), rv);
    let (zo, d0) = (obstacle.center, obstacle.radius);
    let f = |v: f64| if v.abs() < 1e7 { format!("{v:.4}") } else { num(v) };
    let ball = format!("the ball that bounds the obstacle (z_O = ({}, {}), d0 = {})", f(zo[0]), f(zo[1]), f(d0));
    let z0 = Vector2::from_column_slice(&ck.vector("p0", &c.p0, 2)?);
    let target = Vector2::from_column_slice(&ck.vector("target", &c.target, 2)?);
    let target_r = (target - zo).norm();
    if !(target_r > d0) {
        return refuse(ck.origin, "target", format!("violates Assumption 6: z* must lie outside {ball}, i.e. |z* - z_O| > d0; here |z* - z_O| = {target_r:.4}"));
    }
    let start_r = (z0 - zo).norm();
    if !(start_r > d0) {
        return refuse(ck.origin, "p0", format!("the start z(0) must lie outside {ball}, where φ of eq. (24) is defined, i.e. |z(0) - z_O| > d0; here |z(0) - z_O| = {start_r:.4}"));
    }
    for (field, z, what) in [("target", target, "the target"), ("p0", z0, "the start")] {
        if obstacle.penetrates(&z) {
            return refuse(ck.origin, field, format!("the vehicle (radius vehicle_radius = {rv}) at {what} overlaps the obstacle: clearance {:.4} must be > 0", obstacle.clearance(&z)));
        }
    }
    Ok(Vehicle::new(obstacle, z0, target))
}
