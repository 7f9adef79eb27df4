//! `example = "nonholonomic"`: the unicycle around an obstacle (Section 4.5), with its heading
//! ψ(0) (`psi0`, default (1, 0)).

use super::{shape, unit, vehicle};
use crate::error::InputError;
use crate::example::Nonholonomic;
use crate::scenario::registration::{Built, Registration};
use crate::scenario::{Checker, ScenarioConfig};
use crate::synergy::CylinderFamily;

/// The nonholonomic vehicle's registration.
pub const REGISTRATION: Registration = Registration {
    name: "nonholonomic",
    claim: "Sec. 4.5, Fig. 5: the hybrid law steers the unicycle to z* = (0, 2); the non-hybrid ES law is trapped behind the obstacle by the adversarial pull.",
    build,
};

fn build(c: &ScenarioConfig, ck: &Checker) -> Result<Built, InputError> {
    let psi0 = c.psi0.clone().unwrap_or_else(|| vec![1.0, 0.0]);
    let psi0 = unit::<2>(ck, "psi0", &psi0)?;
    let v = vehicle(ck, c)?;
    let sh = shape::<5, CylinderFamily>(1, 1, &v.family, "R x S1 x S1 (position outside the obstacle's bounding ball, heading)");
    Ok(Built::new::<5, _>(Nonholonomic::new(v, psi0, c.epsilon), sh))
}
