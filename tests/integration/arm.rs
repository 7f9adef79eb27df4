//! The two-link arm of `examples/two_link_arm.rs`, run here on seeds 1..5: the hybrid law reaches
//! the stretched pose from (π, π), the non-hybrid law stays held at (π, π) by the pull.

#[path = "../../examples/two_link_arm.rs"]
#[allow(dead_code)]
mod two_link_arm;

use synseek::example::Example;
use two_link_arm::{PULL, q_jumps, runs};

#[test]
fn hybrid_reaches_the_stretched_arm_and_nonhybrid_stays_folded_on_seeds_1_to_5() {
    for seed in 1..=5 {
        let (arm, traces) = runs(seed).expect("valid settings");
        let (hybrid, nonhybrid, averaged) = (&traces[0], &traces[1], &traces[2]);
        let last = |tr: &synseek::trace::Trace| nalgebra::Vector4::from_column_slice(tr.state.last().unwrap());
        for tr in &traces {
            assert!(tr.termination.is_normal(), "seed {seed} {}: {}", tr.controller, tr.termination);
        }
        // Reached: within the dither's residual of the target (see the tolerance's reason below).
        let d_h = arm.distance(&last(hybrid));
        assert!(d_h < TOLERANCE, "seed {seed}: hybrid ends {d_h:.3} from the target");
        eprintln!("seed {seed}: hybrid {d_h:.3} from the target after {} q-jumps", q_jumps(hybrid));
        assert!(arm.distance(&last(averaged)) < TOLERANCE, "seed {seed}: averaged ends {:.3} away", arm.distance(&last(averaged)));
        // Trapped: still inside the pull's radius around (π, π).
        let held = (last(nonhybrid) - arm.bad_point()).norm();
        assert!(held < PULL.1, "seed {seed}: nonhybrid ends {held:.3} from (π, π)");
    }
}

/// The ES runs never sit on the target: the dither keeps each joint about 0.1 away (NOTES,
/// "residual dither"), so two joints end up to about 0.1 sqrt(2) ≈ 0.14 away in R^4; 0.25 leaves
/// room for that and is still far below the 2 sqrt(2) ≈ 2.83 of the start and the 0.3 of the pull.
const TOLERANCE: f64 = 0.25;

/// The q-logic at work on the product: from the maximum of V_(1,1) (the pair of the joints'
/// maxima of V_1, found by `synergy::verify`), μ exceeds Δ* > δ, so the hybrid law jumps at t = 0
/// to the best mode and reaches the target from there.
#[test]
fn from_the_maximum_of_v_1_1_the_hybrid_law_jumps_at_once_and_reaches_the_target() {
    use synseek::plant::Plant;
    use synseek::synergy::{PotentialFamily, verify};
    use synseek::trace::EventKind;
    let (mut arm, settings) = two_link_arm::setup(1);
    let grid: Vec<_> = (0..144).map(|k| two_link_arm::pose(0.1 + 0.52 * (k / 12) as f64, 0.1 + 0.52 * (k % 12) as f64)).collect();
    let torus = arm.plant().manifold().clone();
    let gap = verify::synergy_gap_on(arm.family(), &torus, &arm.target(), &grid);
    let top = gap.points.iter().filter(|c| c.q == 1).max_by(|a, b| arm.family().v_q(&a.p, 1).total_cmp(&arm.family().v_q(&b.p, 1))).expect("V_(1,1) has critical points");
    assert!(top.mu > settings.delta, "μ = {} at V_(1,1)'s maximum", top.mu);
    arm.p0 = top.p;
    let trace = synseek::simulation::run(&arm, synseek::controller::Law::Hybrid, &settings).expect("valid settings").trace;
    let first = trace.events.iter().find(|e| matches!(e.kind, EventKind::QJump { .. })).expect("a q-jump");
    assert_eq!(first.t, 0.0);
    assert!(matches!(first.kind, EventKind::QJump { from: 1, to } if to != 1));
    let d = *trace.distance.last().unwrap();
    assert!(d < TOLERANCE, "hybrid ends {d:.3} from the target");
    eprintln!("from V_(1,1)'s maximum (μ = {:.3}): {:?}, final distance {d:.3}, {} q-jumps", top.mu, first.kind, q_jumps(&trace));
}
