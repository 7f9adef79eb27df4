//! `example = "so3"`: the rigid body's attitude on SO(3) (Section 4.4), R* = I, weights w~.

use nalgebra::{Matrix3, Vector3};

use super::{no_vehicle_fields, rotation, shape};
use crate::error::{InputError, refuse};
use crate::example::RigidBody;
use crate::scenario::registration::{Built, Registration};
use crate::scenario::{Checker, ScenarioConfig};
use crate::synergy::RotationFamily;

/// The rigid body's registration.
pub const REGISTRATION: Registration = Registration {
    name: "so3",
    claim: "Sec. 4.4, Fig. 4: from R# = diag(-1, 1, -1) the hybrid law reaches R* = I; the non-hybrid ES law is trapped near R#.",
    build,
};

fn build(c: &ScenarioConfig, ck: &Checker) -> Result<Built, InputError> {
    let r0 = rotation(ck, "p0", &c.p0)?;
    let target = rotation(ck, "target", &c.target)?;
    if (target - Matrix3::identity()).norm() > 1e-9 {
        return refuse(ck.origin, "target", "the SO(3) family targets R* = I (rows [1,0,0, 0,1,0, 0,0,1]); rotate the problem to the identity");
    }
    let w = c.weights.clone().unwrap_or_else(|| vec![11.0, 12.0, 13.0]);
    let w = ck.vector("weights", &w, 3)?;
    if w.iter().any(|x| *x <= 0.0) {
        return refuse(ck.origin, "weights", format!("w~ must have positive entries, got {w:?}"));
    }
    let family = RotationFamily::from_weights(Vector3::from_column_slice(&w));
    let sh = shape(3, 3, &family, "SO(3)");
    no_vehicle_fields(ck, c)?;
    Ok(Built::new::<9, _>(RigidBody { family, r0 }, sh))
}
