//! Why a hybrid solution stopped: the end of its hybrid time domain as far as we computed it.

use serde::Serialize;

/// The cause that ended a simulated solution (HyEQ's termination reasons, plus the guards that
/// keep a numerical solution honest).
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "snake_case", tag = "cause")]
pub enum Termination {
    /// t reached `t_end`.
    TimeReached,
    /// j reached `j_max`.
    JumpsReached,
    /// The state left C ∪ D: neither flow nor jump is possible (a maximal, non-complete solution).
    LeftDomain {
        /// When.
        t: f64,
    },
    /// A component of the state became NaN or infinite, or exceeded the divergence bound.
    NonFinite {
        /// When.
        t: f64,
    },
    /// More than `zeno_jumps` jumps within `zeno_window` seconds of t: the jumps accumulate.
    Zeno {
        /// When.
        t: f64,
        /// The guard's jump count.
        jumps: usize,
        /// The guard's window (s).
        window: f64,
    },
    /// The user interrupted the run (SIGINT/SIGTERM); what was computed is kept.
    Interrupted {
        /// When.
        t: f64,
    },
}

impl Termination {
    /// The name used in tables and summaries.
    pub fn name(&self) -> &'static str {
        match self {
            Termination::TimeReached => "time reached",
            Termination::JumpsReached => "jumps reached",
            Termination::LeftDomain { .. } => "left C u D",
            Termination::NonFinite { .. } => "non-finite state",
            Termination::Zeno { .. } => "Zeno guard",
            Termination::Interrupted { .. } => "interrupted",
        }
    }

    /// Whether the run ended as planned (horizon or jump budget reached).
    pub fn is_normal(&self) -> bool {
        matches!(self, Termination::TimeReached | Termination::JumpsReached)
    }
}

impl std::fmt::Display for Termination {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Termination::TimeReached | Termination::JumpsReached => write!(f, "{}", self.name()),
            Termination::LeftDomain { t } => write!(f, "left C u D at t = {t:.6}"),
            Termination::NonFinite { t } => write!(f, "non-finite or divergent state at t = {t:.6}"),
            Termination::Zeno { t, jumps, window } => {
                write!(f, "Zeno guard at t = {t:.6}: more than {jumps} jumps within {window:e} s")
            }
            Termination::Interrupted { t } => write!(f, "interrupted at t = {t:.6}"),
        }
    }
}
