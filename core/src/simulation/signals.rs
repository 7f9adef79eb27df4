//! The signals of a run, declared once: the state p, q, θ_i, V, μ, u_i, |d|, the distance and the
//! clearance, each with the entity leaf it is recorded under (`/<controller>/<leaf>`), its column
//! in an exported hybrid arc, its legend label, unit and meaning. The recording, the live stream
//! and the export read this list; a new signal is one entry here and its field in [`Trace`].

use std::borrow::Cow;

use super::trace::Trace;

/// Leaf of the state's series: `/<controller>/state`, one component per state coordinate.
pub const STATE: &str = "state";
/// Leaves of the signals that views and plots name (the others are only listed here).
pub const V: &str = "V";
/// The logic mode's leaf.
pub const Q: &str = "q";
/// The distance's leaf.
pub const DISTANCE: &str = "distance";
/// The clearance's leaf.
pub const CLEARANCE: &str = "clearance";
/// The leaf of θ, one component per direction θ_i.
pub const THETA: &str = "theta";
/// The leaf of the law's inputs, one component per u_i.
pub const U: &str = "u";

/// Which value of a run a signal is (indices 0-based).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Signal {
    /// Component i of the state p (the example's ambient coordinates).
    State(usize),
    /// The logic mode q.
    Q,
    /// The unknown direction θ_i.
    Theta(usize),
    /// The measured potential.
    V,
    /// The synergy gap μ of (19).
    Mu,
    /// Input u_i of the law.
    U(usize),
    /// |d(p)|.
    Perturbation,
    /// The distance to the target.
    Distance,
    /// The vehicle's clearance to the obstacle.
    Clearance,
}

/// A signal as every consumer names and draws it.
#[derive(Debug, Clone, PartialEq)]
pub struct SignalInfo {
    /// Which value it is.
    pub signal: Signal,
    /// The entity's leaf under `/<controller>/`, e.g. `V`; the components of an indexed signal
    /// (state, θ, u) share one entity, `state`, `theta` or `u`, in the order of [`Signal::index`],
    /// so that a recording sends one row per sample for all of them (a row's id and its two
    /// timelines cost more than a value).
    pub leaf: String,
    /// Its column in an exported arc, e.g. `theta_1`.
    pub column: String,
    /// Its label in a plot's legend, after the controller's name, e.g. `θ1`.
    pub label: String,
    /// Its unit.
    pub unit: &'static str,
    /// What it is.
    pub meaning: String,
    /// Piecewise constant (drawn as steps): q and θ.
    pub step: bool,
}

impl Signal {
    /// Its values, one per sample of `trace` (the state's component gathered from its rows).
    pub fn values<'a>(&self, trace: &'a Trace) -> Cow<'a, [f64]> {
        match *self {
            Signal::State(i) => Cow::Owned(trace.state.iter().map(|x| x.get(i).copied().unwrap_or(f64::NAN)).collect()),
            Signal::Q => Cow::Borrowed(&trace.q),
            Signal::Theta(i) => Cow::Borrowed(&trace.theta[i]),
            Signal::V => Cow::Borrowed(&trace.v),
            Signal::Mu => Cow::Borrowed(&trace.mu),
            Signal::U(i) => Cow::Borrowed(&trace.u[i]),
            Signal::Perturbation => Cow::Borrowed(&trace.perturbation),
            Signal::Distance => Cow::Borrowed(&trace.distance),
            Signal::Clearance => Cow::Borrowed(trace.clearance.as_deref().unwrap_or(&[])),
        }
    }

    /// The component index of an indexed signal (state, θ, u).
    pub fn index(&self) -> Option<usize> {
        match *self {
            Signal::State(i) | Signal::Theta(i) | Signal::U(i) => Some(i),
            _ => None,
        }
    }
}

/// Every signal of a run with `states` state components, `directions` θ_i, `inputs` u_i, and a
/// clearance if `clearance`, in the order of an exported arc's columns.
pub fn signals(states: usize, directions: usize, inputs: usize, clearance: bool) -> Vec<SignalInfo> {
    let one = |signal, leaf: String, column: String, label: String, meaning: String, step| SignalInfo { signal, leaf, column, label, unit: "1", meaning, step };
    let named = |signal, name: &str, label: &str, meaning: &str, step| one(signal, name.into(), name.into(), label.into(), meaning.into(), step);
    let mut out: Vec<SignalInfo> = (0..states)
        .map(|i| one(Signal::State(i), STATE.into(), format!("x{}", i + 1), format!("x{}", i + 1), format!("state component {} (the example's ambient coordinates)", i + 1), false))
        .collect();
    out.push(named(Signal::Q, Q, "q", "logic mode q of the q-logic (19)", true));
    out.extend((0..directions).map(|i| {
        let k = i + 1;
        one(Signal::Theta(i), THETA.into(), format!("theta_{k}"), format!("θ{k}"), format!("unknown control direction θ_{k} ∈ {{-1, 0, 1}} (automaton (14))"), true)
    }));
    out.push(named(Signal::V, V, "V", "measured potential V_q(p) (hybrid) or W(p) (non-hybrid)", false));
    out.push(named(Signal::Mu, "mu", "μ", "synergy gap μ(p, q) of (19)", false));
    out.extend((0..inputs).map(|i| {
        let k = i + 1;
        one(Signal::U(i), U.into(), format!("u_{k}"), format!("u{k}"), format!("input u_{k} of the law (11)"), false)
    }));
    out.push(named(Signal::Perturbation, "perturbation", "|d|", "|d(p)|, magnitude of the adversarial pull towards p#", false));
    out.push(named(Signal::Distance, DISTANCE, "distance", "distance to the target (chord on S1/S2, |R - I|_F on SO(3), Euclidean in the plane)", false));
    if clearance {
        out.push(named(Signal::Clearance, CLEARANCE, "clearance", "distance between the vehicle's disk and the obstacle's true shape", false));
    }
    out
}

/// The signals of `trace` (its numbers of state components, directions and inputs).
pub fn of_trace(trace: &Trace) -> Vec<SignalInfo> {
    signals(trace.state.first().map_or(0, Vec::len), trace.theta.len(), trace.u.len(), trace.clearance.is_some())
}
