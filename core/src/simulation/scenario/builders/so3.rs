//! `example = "so3"`: the rigid body's attitude on SO(3) (Section 4.4), R* = I, weights w~.

use nalgebra::{Matrix3, Vector3};
use serde::Deserialize;

use super::rotation;
use crate::error::{InputError, refuse};
use crate::example::RigidBody;
use crate::math::synergy::RotationFamily;
use crate::simulation::scenario::{Built, Checker, Registration, ScenarioConfig, system_params};

/// The rigid body's `[system]`: R(0) and R* row by row, and w~ of the family.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Params {
    p0: Vec<f64>,
    target: Vec<f64>,
    weights: Option<Vec<f64>>,
}

/// The rigid body's registration, with its two scenario files.
pub fn registration() -> Registration {
    Registration::new("so3", "Sec. 4.4, Fig. 4: from R# = diag(-1, 1, -1) the hybrid law reaches R* = I; the non-hybrid ES law is trapped near R#.", build)
        .scenario("so3", include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/../assets/scenarios/so3.toml")))
        .scenario("so3-escape", include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/../assets/scenarios/so3-escape.toml")))
}

fn build(c: &ScenarioConfig, ck: &Checker) -> Result<Built, InputError> {
    let params: Params = system_params(c, ck)?;
    let r0 = rotation(ck, "system.p0", &params.p0)?;
    let target = rotation(ck, "system.target", &params.target)?;
    if (target - Matrix3::identity()).norm() > 1e-9 {
        return refuse(ck.origin, "system.target", "the SO(3) family targets R* = I (rows [1,0,0, 0,1,0, 0,0,1]); rotate the problem to the identity");
    }
    let w = params.weights.unwrap_or_else(|| vec![11.0, 12.0, 13.0]);
    let w = ck.vector("system.weights", &w, 3)?;
    if w.iter().any(|x| *x <= 0.0) {
        return refuse(ck.origin, "system.weights", format!("w~ must have positive entries, got {w:?}"));
    }
    let family = RotationFamily::from_weights(Vector3::from_column_slice(&w));
    Built::with_lanes::<9, _>(RigidBody { family, r0 }, "SO(3)")
}
