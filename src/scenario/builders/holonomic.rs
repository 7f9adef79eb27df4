//! `example = "holonomic"`: the single integrator around an obstacle (Section 4.2); only θ_1
//! switches.

use super::{shape, vehicle};
use crate::error::{InputError, refuse};
use crate::example::Holonomic;
use crate::scenario::registration::{Built, Registration};
use crate::scenario::{Checker, ScenarioConfig};
use crate::synergy::CylinderFamily;

/// The holonomic vehicle's registration.
pub const REGISTRATION: Registration = Registration {
    name: "holonomic",
    claim: "Sec. 4.2, Fig. 2: the hybrid law reaches z* = (0, 2) around the obstacle under switching and vanishing theta_1; the vanilla synergistic feedback (designed for theta = 1) fails.",
    build,
};

fn build(c: &ScenarioConfig, ck: &Checker) -> Result<Built, InputError> {
    if c.psi0.is_some() {
        return refuse(ck.origin, "psi0", "the holonomic vehicle has no heading; psi0 is for example = \"nonholonomic\"");
    }
    if c.theta0.as_ref().is_some_and(|t| t.get(1) != Some(&1)) {
        return refuse(ck.origin, "theta0", "theta_2 = 1 in the holonomic example (Section 4.2); only theta_1 switches: give [theta_1, 1]");
    }
    let v = vehicle(ck, c)?;
    let mut sh = shape::<3, CylinderFamily>(2, 1, &v.family, "R x S1 (the plane outside the obstacle's bounding ball)");
    sh.switching = vec![true, false];
    Ok(Built::new::<3, _>(Holonomic::new(v), sh))
}
