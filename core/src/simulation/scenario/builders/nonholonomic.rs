//! `example = "nonholonomic"`: the unicycle around an obstacle (Section 4.5), with its heading
//! ψ(0) (`psi0`, default (1, 0)).

use serde::Deserialize;

use super::{VehicleParams, unit, vehicle};
use crate::error::InputError;
use crate::example::Nonholonomic;
use crate::math::obstacle::ShapeConfig;
use crate::simulation::scenario::{Built, Checker, Registration, ScenarioConfig, system_params};

/// The unicycle's `[system]`: the vehicles' keys and the heading.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Params {
    p0: Vec<f64>,
    target: Vec<f64>,
    obstacle: Option<ShapeConfig>,
    vehicle_radius: Option<f64>,
    psi0: Option<Vec<f64>>,
}

/// The nonholonomic vehicle's registration, with its two scenario files.
pub fn registration() -> Registration {
    Registration::new("nonholonomic", "Sec. 4.5, Fig. 5: the hybrid law steers the unicycle to z* = (0, 2); the non-hybrid ES law is trapped behind the obstacle by the adversarial pull.", build)
        .scenario("nonholonomic", include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/../assets/scenarios/nonholonomic.toml")))
        .scenario("nonholonomic-escape", include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/../assets/scenarios/nonholonomic-escape.toml")))
}

fn build(c: &ScenarioConfig, ck: &Checker) -> Result<Built, InputError> {
    let params: Params = system_params(c, ck)?;
    let psi0 = params.psi0.unwrap_or_else(|| vec![1.0, 0.0]);
    let psi0 = unit::<2>(ck, "system.psi0", &psi0)?;
    let v = vehicle(ck, &VehicleParams { p0: params.p0, target: params.target, obstacle: params.obstacle, vehicle_radius: params.vehicle_radius })?;
    Built::with_lanes::<5, _>(Nonholonomic::new(v, psi0, c.epsilon), "R x S1 x S1 (position outside the obstacle's bounding ball, heading)")
}
