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
        let (arm, traces) = runs(seed);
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
