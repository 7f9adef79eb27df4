//! One builder per built-in example: the checks of the fields only that example reads (its initial
//! state on its manifold, its target, its family's data, its obstacle), then the example itself.
//! The checks every example shares are in `validate`; the list of builders is `registry`.

pub mod circle;
pub mod custom;
pub mod holonomic;
pub mod nonholonomic;
pub mod so3;
pub mod sphere;

use nalgebra::{Matrix3, SVector, Vector2};

use super::validate::num;
use super::{Checker, Registration};
use crate::error::{InputError, refuse};
use crate::example::Vehicle;
use crate::math::manifold::{Manifold, SO3, UnitSphere};
use crate::math::obstacle::Obstacle;
use crate::math::obstacle::ShapeConfig;

/// The paper's five examples, each with its scenario files, in the order `synseek list` shows them.
pub fn paper() -> Vec<Registration> {
    vec![circle::registration(), sphere::registration(), so3::registration(), holonomic::registration(), nonholonomic::registration()]
}

/// What the stock program registers: the paper's five examples, and `custom`, the systems a
/// scenario file types itself.
pub fn builtin() -> Vec<Registration> {
    let mut all = paper();
    all.push(custom::registration());
    all
}

/// A point of S^{N-1} given in R^N, within 1e-6 of the sphere, then normalised.
pub fn unit<const N: usize>(ck: &Checker, field: &str, v: &[f64]) -> Result<SVector<f64, N>, InputError> {
    let p = SVector::<f64, N>::from_column_slice(&ck.vector(field, v, N)?);
    if p.norm() == 0.0 {
        return refuse(ck.origin, field, "is the origin, which is not on the unit sphere and has no nearest point on it; give a unit vector");
    }
    ck.on_manifold(field, Manifold::<N>::distance_to(&UnitSphere, &p), "the unit sphere")?;
    Ok(Manifold::<N>::retract(&UnitSphere, &p))
}

/// A rotation given as 9 numbers, row by row, within 1e-6 of SO(3), then projected onto it.
pub fn rotation(ck: &Checker, field: &str, v: &[f64]) -> Result<Matrix3<f64>, InputError> {
    let r = Matrix3::from_row_slice(&ck.vector(field, v, 9)?);
    let p = crate::math::manifold::rotation::vec(&r);
    ck.on_manifold(field, SO3.distance_to(&p), "SO(3) (R^T R = I, det R = 1)")?;
    Ok(crate::math::manifold::rotation::unvec(&SO3.retract(&p)))
}

/// The vehicles' own keys of `[system]`: the obstacle, the vehicle's radius, the start and the
/// target in the plane.
#[derive(Debug, Clone, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VehicleParams {
    /// z(0).
    pub p0: Vec<f64>,
    /// z*.
    pub target: Vec<f64>,
    /// The obstacle's true shape.
    pub obstacle: Option<ShapeConfig>,
    /// The vehicle's radius r_v (default 0.05).
    pub vehicle_radius: Option<f64>,
}

/// The vehicles' plane: the obstacle (its shape checked), the start z(0) and the target z*, both
/// outside the ball z_O + d0 B that bounds the obstacle (where φ of eq. (24) is defined; for the
/// target this is Assumption 6) and with the vehicle's disk clear of the true shape.
pub fn vehicle(ck: &Checker, c: &VehicleParams) -> Result<Vehicle, InputError> {
    let Some(shape) = &c.obstacle else {
        return refuse(
            ck.origin,
            "system.obstacle",
            "the vehicle examples need an [system.obstacle] table: shape = \"disk\" (center, radius), \"box\" (center, half_extents, rotation), \"convex_polygon\" (points) or \"compound\" (parts)",
        );
    };
    shape.validate().map_err(|e| InputError::new(format!("{}: system.obstacle.{}", ck.origin, e.field), e.message))?;
    let rv = ck.non_negative("system.vehicle_radius", c.vehicle_radius.unwrap_or(0.05))?;
    let obstacle = Obstacle::new(shape.clone(), rv);
    let (zo, d0) = (obstacle.center, obstacle.radius);
    let f = |v: f64| if v.abs() < 1e7 { format!("{v:.4}") } else { num(v) };
    let ball = format!("the ball that bounds the obstacle (z_O = ({}, {}), d0 = {})", f(zo[0]), f(zo[1]), f(d0));
    let z0 = Vector2::from_column_slice(&ck.vector("system.p0", &c.p0, 2)?);
    let target = Vector2::from_column_slice(&ck.vector("system.target", &c.target, 2)?);
    let target_r = (target - zo).norm();
    if !(target_r > d0) {
        return refuse(ck.origin, "system.target", format!("violates Assumption 6: z* must lie outside {ball}, i.e. |z* - z_O| > d0; here |z* - z_O| = {target_r:.4}"));
    }
    let start_r = (z0 - zo).norm();
    if !(start_r > d0) {
        return refuse(ck.origin, "system.p0", format!("the start z(0) must lie outside {ball}, where φ of eq. (24) is defined, i.e. |z(0) - z_O| > d0; here |z(0) - z_O| = {start_r:.4}"));
    }
    for (field, z, what) in [("system.target", target, "the target"), ("system.p0", z0, "the start")] {
        if obstacle.penetrates(&z) {
            return refuse(ck.origin, field, format!("the vehicle (radius vehicle_radius = {rv}) at {what} overlaps the obstacle: clearance {:.4} must be > 0", obstacle.clearance(&z)));
        }
    }
    Ok(Vehicle::new(obstacle, z0, target))
}
