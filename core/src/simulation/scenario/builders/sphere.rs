//! `example = "sphere"`: S2 (Section 4.3), with the family's p*_⊥ (`target_perp`).

use serde::Deserialize;

use super::unit;
use crate::error::{InputError, refuse};
use crate::example::Sphere2;
use crate::math::synergy::SphereFamily;
use crate::simulation::scenario::{Built, Checker, Registration, ScenarioConfig, system_params};

/// The sphere's `[system]`: p(0), p* and p*_⊥, unit vectors of R³.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Params {
    p0: Vec<f64>,
    target: Vec<f64>,
    target_perp: Option<Vec<f64>>,
}

/// The sphere's registration, with its two scenario files.
pub fn registration() -> Registration {
    Registration::new("sphere", "Sec. 4.3, Fig. 3: from p# = (0, 0, -1) the hybrid law reaches p* = (0, 0, 1); the non-hybrid ES law is trapped near p#.", build)
        .scenario("sphere", include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/../assets/scenarios/sphere.toml")))
        .scenario("sphere-escape", include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/../assets/scenarios/sphere-escape.toml")))
}

fn build(c: &ScenarioConfig, ck: &Checker) -> Result<Built, InputError> {
    let params: Params = system_params(c, ck)?;
    let p0 = unit::<3>(ck, "system.p0", &params.p0)?;
    let target = unit::<3>(ck, "system.target", &params.target)?;
    let Some(perp) = &params.target_perp else {
        return refuse(ck.origin, "system.target_perp", "the sphere family needs p*_perp, a unit vector orthogonal to the target");
    };
    let perp = unit::<3>(ck, "system.target_perp", perp)?;
    if perp.dot(&target).abs() > 1e-6 {
        return refuse(ck.origin, "system.target_perp", format!("must be orthogonal to the target; <p*_perp, p*> = {:.3e}", perp.dot(&target)));
    }
    Built::with_lanes::<3, _>(Sphere2 { family: SphereFamily { target, perp }, p0 }, "S2")
}
