//! `example = "holonomic"`: the single integrator around an obstacle (Section 4.2); only θ_1
//! switches.

use super::{VehicleParams, vehicle};
use crate::error::{InputError, refuse};
use crate::example::Holonomic;
use crate::simulation::scenario::{Built, Checker, Registration, ScenarioConfig, system_params};

/// The holonomic vehicle's registration, with its two scenario files.
pub fn registration() -> Registration {
    Registration::new(
        "holonomic",
        "Sec. 4.2, Fig. 2: the hybrid law reaches z* = (0, 2) around the obstacle under switching and vanishing theta_1; the vanilla synergistic feedback (designed for theta = 1) fails.",
        build,
    )
    .scenario("holonomic", include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/../assets/scenarios/holonomic.toml")))
    .scenario("holonomic-escape", include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/../assets/scenarios/holonomic-escape.toml")))
}

fn build(c: &ScenarioConfig, ck: &Checker) -> Result<Built, InputError> {
    if c.theta0.as_ref().is_some_and(|t| t.get(1) != Some(&1)) {
        return refuse(ck.origin, "theta0", "theta_2 = 1 in the holonomic example (Section 4.2); only theta_1 switches: give [theta_1, 1]");
    }
    let params: VehicleParams = system_params(c, ck)?;
    let v = vehicle(ck, &params)?;
    Ok(Built::with_lanes::<3, _>(Holonomic::new(v), "R x S1 (the plane outside the obstacle's bounding ball)")?.holding(1))
}
