//! `example = "circle"`: S1 (Section 4.1), p0 and the target on the unit circle.

use serde::Deserialize;

use super::unit;
use crate::error::InputError;
use crate::example::Circle;
use crate::math::synergy::CircleFamily;
use crate::simulation::scenario::{Built, Checker, Registration, ScenarioConfig, system_params};

/// The circle's `[system]`: p(0) and p*, unit vectors of R².
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Params {
    p0: Vec<f64>,
    target: Vec<f64>,
}

/// The circle's registration, with its two scenario files.
pub fn registration() -> Registration {
    Registration::new("circle", "Sec. 4.1, Fig. 1: from p# = (0, -1) the hybrid law reaches p* = (0, 1) despite the adversarial pull; the non-hybrid ES law is trapped near p#.", build)
        .scenario("circle", include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/../assets/scenarios/circle.toml")))
        .scenario("circle-escape", include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/../assets/scenarios/circle-escape.toml")))
}

fn build(c: &ScenarioConfig, ck: &Checker) -> Result<Built, InputError> {
    let params: Params = system_params(c, ck)?;
    let p0 = unit::<2>(ck, "system.p0", &params.p0)?;
    let target = unit::<2>(ck, "system.target", &params.target)?;
    Built::with_lanes::<2, _>(Circle { family: CircleFamily { target }, p0 }, "the circle S1")
}
