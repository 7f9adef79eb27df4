//! The synergy at work (the escape scenarios): from a critical point of V_1 other than the target,
//! held there by the pull, the hybrid law jumps to q = 2 at once and reaches the target; the same
//! law with the q-logic removed (fixed-mode) stays trapped. Seeds 1..10.

use synseek::math::controller::Law;
use synseek::simulation::summary::{RunSummary, summarize};
use synseek::simulation::trace::EventKind;

use crate::prepared;

fn run(name: &str, seed: u64, law: Law) -> (RunSummary, Vec<EventKind>) {
    let p = prepared(name, &[&format!("seed={seed}")]);
    let out = p.run(law);
    let jumps = out.trace.events.iter().filter(|e| matches!(e.kind, EventKind::QJump { .. })).map(|e| e.kind.clone()).collect();
    (summarize(&out.trace, p.config.t_end, p.config.tolerance, out.wall_seconds), jumps)
}

/// `trapped`: whether fixed-mode must stay trapped on every seed (see `sphere_escape`).
fn check(name: &str, trapped: bool) {
    let start = {
        let p = prepared(name, &[]);
        let out = p.run(Law::FixedMode);
        out.trace.distance[0]
    };
    for seed in 1..=10 {
        let (h, jumps) = run(name, seed, Law::Hybrid);
        let ctx = format!("{name}, seed {seed}");
        assert_eq!(jumps.first(), Some(&EventKind::QJump { from: 1, to: 2 }), "{ctx}: the hybrid law jumps to q = 2 first");
        assert!(h.success, "{ctx}: hybrid final distance {:.4}", h.final_distance);
        let (f, jumps) = run(name, seed, Law::FixedMode);
        assert!(jumps.is_empty(), "{ctx}: fixed-mode never jumps");
        assert_eq!(f.termination, "time reached", "{ctx}");
        // Trapped: it ends where it started, not merely short of the tolerance.
        assert!(!trapped || f.final_distance > 0.9 * start, "{ctx}: fixed-mode final distance {:.4}, start {start:.4}", f.final_distance);
    }
}

#[test]
fn circle_escape() {
    check("circle-escape", true);
}

/// On S2 the claim holds for the hybrid law only: no pull found traps fixed-mode on every seed
/// while letting the averaged flow escape (assets/scenarios/sphere-escape.toml lists the sweep; at
/// the chosen a = 6, r = 0.3 fixed-mode escapes on seeds 2, 7 and 10). It still never jumps.
#[test]
fn sphere_escape() {
    check("sphere-escape", false);
}

#[test]
fn so3_escape() {
    check("so3-escape", true);
}

#[test]
fn holonomic_escape() {
    check("holonomic-escape", true);
}

#[test]
fn nonholonomic_escape() {
    check("nonholonomic-escape", true);
}
