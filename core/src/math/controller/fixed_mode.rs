//! The ablation `fixed-mode`: the minimum-seeking law (11) on the single warped potential V_{q0}
//! of the synergistic family, with the q-logic (19) removed, so q = q0 for ever. It measures the
//! value of V_{q0} only, as the hybrid law measures V_q.
//!
//! It is the control that separates the two things the hybrid law has over the non-hybrid one
//! (Sec. 3 of the paper): the warp Φ_q of the potential, and the switching between potentials.
//! Every V_q has critical points other than p* (Definition 6); from one of them, held there by a
//! small perturbation, fixed-mode is trapped as the non-hybrid law is on W, and only the switching
//! (μ >= δ, q⁺ ∈ argmin V_q) escapes.
//!
//! The law itself is `MinimumSeeking` evaluated on V_{q0} by the closed loop; this module names it
//! and tests the one property that defines it.

/// The controller's name on the command line, in scenario files and in recordings.
pub const NAME: &str = "fixed-mode";

#[cfg(test)]
mod tests {
    use crate::math::controller::Law;
    use crate::simulation::trace::EventKind;

    /// From the maximum of V_1 on S1 (μ(p, 1) = 1.1 > δ, where the hybrid law jumps at t = 0) and
    /// with θ switching, fixed-mode never jumps in q: every event of its run is a θ switch and its
    /// q column is q0 throughout, while the hybrid law, from the same state, does jump.
    #[test]
    fn fixed_mode_never_jumps_in_q() {
        // The maximum of V_1 (angle about 5.548 rad): the circle-escape start.
        let sets = ["p0=[0.7416198487095663, -0.6708203932499369]".to_string(), "q0=1".to_string()];
        let source = crate::simulation::scenario::load(Some("circle"), None, &sets).unwrap();
        let p = crate::simulation::scenario::prepare(source).unwrap();
        let fixed = p.run(Law::FixedMode).trace;
        assert!(fixed.events.iter().all(|e| matches!(e.kind, EventKind::ThetaSwitch { .. })), "{:?}", fixed.events);
        assert!(fixed.events.len() >= 5, "θ switched {} times", fixed.events.len());
        assert!(fixed.q.iter().all(|&q| q == 1.0));
        assert!(fixed.mu.iter().any(|&m| m > p.settings.delta), "μ exceeds δ where the logic would jump");
        let hybrid = p.run(Law::Hybrid).trace;
        assert!(hybrid.events.iter().any(|e| matches!(e.kind, EventKind::QJump { .. })));
    }

    #[test]
    fn its_name_round_trips() {
        assert_eq!(Law::parse("fixed-mode"), Some(Law::FixedMode));
        assert_eq!(Law::FixedMode.name(), "fixed-mode");
        let toml: Vec<Law> = serde_json::from_str("[\"fixed-mode\"]").unwrap();
        assert_eq!(toml, vec![Law::FixedMode]);
        assert!(Law::FixedMode.is_oscillatory() && !Law::FixedMode.has_logic() && Law::FixedMode.uses_family());
    }
}
