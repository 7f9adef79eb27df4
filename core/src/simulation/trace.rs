//! What a run leaves behind for display and for its summary: the closed loop sampled at a display
//! rate (not every solver step), plus every jump of q and every switch of theta as an event.
//!
//! The layout is columnar (one `Vec` per quantity) because the recorder sends it to Rerun with
//! `send_columns`, one column per entity, and the summary reduces the same columns.

use crate::math::hybrid::Termination;

/// One closed-loop run of one controller, sampled for display.
#[derive(Debug, Clone, PartialEq)]
pub struct Trace {
    /// Controller name, also the entity prefix in the recording (`/hybrid/...`).
    pub controller: String,
    /// Continuous time t of each sample (seconds).
    pub t: Vec<f64>,
    /// Jump counter j of each sample: every jump of the closed loop, q-jumps and theta switches.
    pub j: Vec<i64>,
    /// The full state p ∈ R^N at each sample (ambient coordinates), for comparing runs.
    pub state: Vec<Vec<f64>>,
    /// The point drawn in the scene (2D scenes use z = 0).
    pub position: Vec<[f32; 3]>,
    /// Attitude of a rigid body (row-major rotation matrix), for examples that draw one.
    pub attitude: Option<Vec<[[f32; 3]; 3]>>,
    /// The vehicle's heading (a vector in scene coordinates) for examples with one (Section 4.5).
    pub heading: Option<Vec<[f32; 3]>>,
    /// The measured potential V = V_q(p) (hybrid) or W(p) (non-hybrid).
    pub v: Vec<f64>,
    /// Logic mode q (constant 1 for controllers without q-logic).
    pub q: Vec<f64>,
    /// Synergy gap mu(p, q) = V_q(p) - min_q' V_q'(p) of eq. (19).
    pub mu: Vec<f64>,
    /// theta_i over time, one column per input direction: `theta[i][sample]`.
    pub theta: Vec<Vec<f64>>,
    /// u_i over time, one column per input: `u[i][sample]`.
    pub u: Vec<Vec<f64>>,
    /// Distance to the target in the ambient space (chord, Frobenius, or Euclidean in the plane).
    pub distance: Vec<f64>,
    /// Magnitude |d(p)| of the adversarial perturbation.
    pub perturbation: Vec<f64>,
    /// Clearance to the obstacle's true shape (vehicle examples only).
    pub clearance: Option<Vec<f64>>,
    /// The smallest clearance met at any solver step (vehicle examples only).
    pub min_clearance: Option<f64>,
    /// How many times the vehicle entered the obstacle (checked at every solver step).
    pub collisions: usize,
    /// Jumps of q, switches of theta and entries into the obstacle, in order.
    pub events: Vec<Event>,
    /// Why the solver stopped.
    pub termination: Termination,
    /// Solver steps taken (flow steps, not samples).
    pub steps: u64,
}

/// A discrete event of the run, marked in the recording.
#[derive(Debug, Clone, PartialEq)]
pub struct Event {
    /// Time of the event (the jump happens at this t, from j to j + 1).
    pub t: f64,
    /// Jump counter after the event.
    pub j: i64,
    /// Where the state was when it happened, in scene coordinates.
    pub position: [f32; 3],
    /// What happened.
    pub kind: EventKind,
}

#[derive(Debug, Clone, PartialEq)]
/// The kinds of event.
pub enum EventKind {
    /// The q-logic of eq. (19) jumped: mu reached delta and q was reset to argmin V_q.
    QJump {
        /// q before.
        from: usize,
        /// q after.
        to: usize,
    },
    /// The unknown control directions switched (a jump of the automaton (14)).
    ThetaSwitch {
        /// θ before.
        from: Vec<i8>,
        /// θ after.
        to: Vec<i8>,
    },
    /// The vehicle entered the obstacle (its clearance became negative) during a flow; not a jump,
    /// so `j` is the jump counter at that time.
    Collision,
}

impl Trace {
    /// The samples after the first `samples` and the events after the first `events`, as a trace
    /// of their own (a live stream's next piece); the state column is left empty.
    pub fn since(&self, samples: usize, events: usize) -> Trace {
        let trace = self;
        let k = samples.min(trace.len());
        let cut = |v: &[f64]| v[k..].to_vec();
        Trace {
            controller: trace.controller.clone(),
            t: cut(&trace.t),
            j: trace.j[k..].to_vec(),
            state: trace.state[k.min(trace.state.len())..].to_vec(),
            position: trace.position[k..].to_vec(),
            attitude: trace.attitude.as_ref().map(|a| a[k..].to_vec()),
            heading: trace.heading.as_ref().map(|h| h[k..].to_vec()),
            v: cut(&trace.v),
            q: cut(&trace.q),
            mu: cut(&trace.mu),
            theta: trace.theta.iter().map(|c| cut(c)).collect(),
            u: trace.u.iter().map(|c| cut(c)).collect(),
            distance: cut(&trace.distance),
            perturbation: cut(&trace.perturbation),
            clearance: trace.clearance.as_ref().map(|c| cut(c)),
            min_clearance: trace.min_clearance,
            collisions: trace.collisions,
            events: trace.events[events.min(trace.events.len())..].to_vec(),
            termination: trace.termination.clone(),
            steps: trace.steps,
        }
    }

    /// An empty trace for `controller` with `inputs` columns of theta and u.
    pub fn new(controller: &str, inputs: usize, directions: usize) -> Self {
        Trace {
            controller: controller.to_string(),
            t: Vec::new(),
            j: Vec::new(),
            state: Vec::new(),
            position: Vec::new(),
            attitude: None,
            heading: None,
            v: Vec::new(),
            q: Vec::new(),
            mu: Vec::new(),
            theta: vec![Vec::new(); directions],
            u: vec![Vec::new(); inputs],
            distance: Vec::new(),
            perturbation: Vec::new(),
            clearance: None,
            min_clearance: None,
            collisions: 0,
            events: Vec::new(),
            termination: Termination::TimeReached,
            steps: 0,
        }
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// Whether the trace has no sample.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }
}
