//! `example = "circle"`: S1 (Section 4.1), p0 and the target on the unit circle.

use super::{no_vehicle_fields, shape, unit};
use crate::error::InputError;
use crate::example::Circle;
use crate::scenario::registration::{Built, Registration};
use crate::scenario::{Checker, ScenarioConfig};
use crate::synergy::CircleFamily;

/// The circle's registration.
pub const REGISTRATION: Registration = Registration {
    name: "circle",
    claim: "Sec. 4.1, Fig. 1: from p# = (0, -1) the hybrid law reaches p* = (0, 1) despite the adversarial pull; the non-hybrid ES law is trapped near p#.",
    build,
};

fn build(c: &ScenarioConfig, ck: &Checker) -> Result<Built, InputError> {
    let p0 = unit::<2>(ck, "p0", &c.p0)?;
    let target = unit::<2>(ck, "target", &c.target)?;
    let family = CircleFamily { target };
    let sh = shape(1, 1, &family, "the circle S1");
    no_vehicle_fields(ck, c)?;
    Ok(Built::new::<2, _>(Circle { family, p0 }, sh))
}
