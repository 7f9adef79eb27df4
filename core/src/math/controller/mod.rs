//! The controllers compared in every example, each with only the information it may use:
//!
//! - `hybrid`: the minimum-seeking law (11) on V(p, q) = V_q(p) with the q-logic (19); it measures
//!   the value of V only (model-free), never θ, b_i or ∇V.
//! - `nonhybrid`: the same oscillatory law on the single potential W (Scheinker and Krstic): no q,
//!   no jumps of its own.
//! - `averaged`: the ideal closed loop H_V of eq. (8)-(9), u_i = -γ <∇V, θ_i b_i>: knows θ and ∇V;
//!   the reference the ES runs approach as ε -> 0 (Theorem 2).
//! - `synergistic`: the vanilla model-based synergistic feedback u_i = -γ <∇V_q, b_i> with the same
//!   q-logic, designed as if θ = 1 and applied to the true switching plant.
//! - `fixed-mode`: the ablation of the q-logic (`fixed_mode`): the law (11) on the single warped
//!   potential V_{q0}, q never jumps. It tells "the warp helps" from "the switching helps".

mod fixed_mode;
mod gradient;
mod minimum_seeking;
mod oscillator;

pub use gradient::{averaged_inputs, synergistic_inputs};
pub use minimum_seeking::{Drive, Drives, EsInput, MinimumSeeking, oscillators_used, phase};
pub(crate) use oscillator::CHAIN;
pub use oscillator::{Oscillator, StageEtas, StepRotations};

use serde::{Deserialize, Serialize};

/// Which controller closes the loop.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, PartialOrd, Ord)]
#[serde(rename_all = "lowercase")]
pub enum Law {
    /// The minimum-seeking law (11) with the q-logic (19).
    Hybrid,
    /// The same law on W alone (Scheinker and Krstic).
    Nonhybrid,
    /// The ideal averaged closed loop H_V of eq. (8)-(9).
    Averaged,
    /// The model-based synergistic feedback designed for θ = 1.
    Synergistic,
    #[serde(rename = "fixed-mode")]
    /// The law (11) on V_{q0} without the q-logic (`fixed_mode`).
    FixedMode,
}

impl Law {
    /// Every law, in the order of the help texts.
    pub const ALL: [Law; 5] = [Law::Hybrid, Law::Nonhybrid, Law::Averaged, Law::Synergistic, Law::FixedMode];

    /// The name scenario files and the command line use.
    pub fn name(self) -> &'static str {
        match self {
            Law::Hybrid => "hybrid",
            Law::Nonhybrid => "nonhybrid",
            Law::Averaged => "averaged",
            Law::Synergistic => "synergistic",
            Law::FixedMode => fixed_mode::NAME,
        }
    }

    /// The law of a name, if any.
    pub fn parse(name: &str) -> Option<Law> {
        Law::ALL.into_iter().find(|l| l.name() == name)
    }

    /// Whether the law runs the q-logic (19): jumps of q when μ >= δ.
    pub fn has_logic(self) -> bool {
        !matches!(self, Law::Nonhybrid | Law::FixedMode)
    }

    /// Whether the law uses the family {V_q} (at its current q); otherwise it uses W alone.
    pub fn uses_family(self) -> bool {
        !matches!(self, Law::Nonhybrid)
    }

    /// Whether the law is the oscillatory, model-free law (11) (needs the fine step).
    pub fn is_oscillatory(self) -> bool {
        matches!(self, Law::Hybrid | Law::Nonhybrid | Law::FixedMode)
    }

    /// The names of every law, for messages.
    pub fn names() -> String {
        Law::ALL.iter().map(|l| l.name()).collect::<Vec<_>>().join(", ")
    }
}

impl std::fmt::Display for Law {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}
