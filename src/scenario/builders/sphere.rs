//! `example = "sphere"`: S2 (Section 4.3), with the family's p*_⊥ (`target_perp`).

use super::{no_vehicle_fields, shape, unit};
use crate::error::{InputError, refuse};
use crate::example::Sphere2;
use crate::scenario::registration::{Built, Registration};
use crate::scenario::{Checker, ScenarioConfig};
use crate::synergy::SphereFamily;

/// The sphere's registration.
pub const REGISTRATION: Registration = Registration {
    name: "sphere",
    claim: "Sec. 4.3, Fig. 3: from p# = (0, 0, -1) the hybrid law reaches p* = (0, 0, 1); the non-hybrid ES law is trapped near p#.",
    build,
};

fn build(c: &ScenarioConfig, ck: &Checker) -> Result<Built, InputError> {
    let p0 = unit::<3>(ck, "p0", &c.p0)?;
    let target = unit::<3>(ck, "target", &c.target)?;
    let Some(perp) = &c.target_perp else {
        return refuse(ck.origin, "target_perp", "the sphere family needs p*_perp, a unit vector orthogonal to the target");
    };
    let perp = unit::<3>(ck, "target_perp", perp)?;
    if perp.dot(&target).abs() > 1e-6 {
        return refuse(ck.origin, "target_perp", format!("must be orthogonal to the target; <p*_perp, p*> = {:.3e}", perp.dot(&target)));
    }
    let family = SphereFamily { target, perp };
    let sh = shape(3, 3, &family, "the sphere S2");
    no_vehicle_fields(ck, c)?;
    Ok(Built::new::<3, _>(Sphere2 { family, p0 }, sh))
}
