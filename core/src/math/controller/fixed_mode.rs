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
