//! The tests of `math::controller::fixed_mode` (src/math/controller/fixed_mode.rs), from outside the crate: they use its public API (and `synseek_core::internals`).

use synseek_core::math::controller::Law;
use synseek_core::simulation::trace::EventKind;

/// From the maximum of V_1 on S1 (μ(p, 1) = 1.1 > δ, where the hybrid law jumps at t = 0) and
/// with θ switching, fixed-mode never jumps in q: every event of its run is a θ switch and its
/// q column is q0 throughout, while the hybrid law, from the same state, does jump.
#[test]
fn fixed_mode_never_jumps_in_q() {
    // The maximum of V_1 (angle about 5.548 rad): the circle-escape start.
    let sets = ["p0=[0.7416198487095663, -0.6708203932499369]".to_string(), "q0=1".to_string()];
    let source = synseek_core::simulation::scenario::load(Some("circle"), None, &sets).unwrap();
    let p = synseek_core::simulation::scenario::prepare(source).unwrap();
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
