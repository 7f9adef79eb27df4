//! A run as a hybrid arc (Sec. 2.2 of the paper: a function on a hybrid time domain
//! `E = ∪_j ([t_j, t_{j+1}], j)`): one row per sample `(t, j)` with the state and the signals, in
//! HyEQ's HybridArc convention: at every jump two rows share `t`, the pre-jump row with `j` and the
//! post-jump row with `j + 1` (x(t, j) ∈ D and x(t, j + 1) ∈ G(x(t, j))). The solver's sampler
//! records exactly these rows (see `simulation::Sampler::jump`), and so does the recording.

use serde::Serialize;

use crate::trace::Trace;

/// One exported column: its name, unit and meaning, and one value per row.
#[derive(Debug, Clone, PartialEq)]
pub struct Column {
    /// The column's header, e.g. `x1`, `theta_2`, `V`.
    pub name: String,
    /// Its unit (`1`: dimensionless, as the paper's quantities are).
    pub unit: &'static str,
    /// What it is, for the sidecar.
    pub meaning: String,
    /// One value per row.
    pub values: Vec<f64>,
}

/// One run's hybrid arc.
#[derive(Debug, Clone, PartialEq)]
pub struct HybridArc {
    /// The scenario's name.
    pub scenario: String,
    /// The scenario's seed.
    pub seed: u64,
    /// The controller of the run.
    pub controller: String,
    /// Continuous time of each row in nanoseconds, as the recording's timeline `t` holds it (so a
    /// run and its recording export the same digits).
    pub t_ns: Vec<i64>,
    /// The jump counter of each row.
    pub j: Vec<i64>,
    /// The state, then q, θ_i, V, μ, u_i, |d|, the distance and the clearance (where they exist).
    pub columns: Vec<Column>,
}

/// Where a column comes from in a recording: `/<controller>/<leaf>` (see `record::run`).
#[derive(Debug, Clone, PartialEq)]
pub struct Leaf {
    /// The entity's leaf under `/<controller>/`, e.g. `theta/1`.
    pub leaf: String,
    /// The exported column's name.
    pub name: String,
    /// Its unit.
    pub unit: &'static str,
    /// What it is.
    pub meaning: String,
}

/// The columns of a run with `states` state components, `directions` θ_i, `inputs` u_i, and a
/// clearance if `clearance`, in the exported order.
pub fn leaves(states: usize, directions: usize, inputs: usize, clearance: bool) -> Vec<Leaf> {
    let leaf = |leaf: String, name: String, meaning: String| Leaf { leaf, name, unit: "1", meaning };
    let mut out: Vec<Leaf> = (1..=states)
        .map(|i| leaf(format!("{}/{i}", crate::record::STATE), format!("x{i}"), format!("state component {i} (the example's ambient coordinates)")))
        .collect();
    out.push(leaf("q".into(), "q".into(), "logic mode q of the q-logic (19)".into()));
    out.extend((1..=directions).map(|i| leaf(format!("theta/{i}"), format!("theta_{i}"), format!("unknown control direction θ_{i} ∈ {{-1, 0, 1}} (automaton (14))"))));
    out.push(leaf("V".into(), "V".into(), "measured potential V_q(p) (hybrid) or W(p) (non-hybrid)".into()));
    out.push(leaf("mu".into(), "mu".into(), "synergy gap μ(p, q) of (19)".into()));
    out.extend((1..=inputs).map(|i| leaf(format!("u/{i}"), format!("u_{i}"), format!("input u_{i} of the law (11)"))));
    out.push(leaf("perturbation".into(), "perturbation".into(), "|d(p)|, magnitude of the adversarial pull towards p#".into()));
    out.push(leaf("distance".into(), "distance".into(), "distance to the target (chord on S1/S2, |R - I|_F on SO(3), Euclidean in the plane)".into()));
    if clearance {
        out.push(leaf("clearance".into(), "clearance".into(), "distance between the vehicle's disk and the obstacle's true shape".into()));
    }
    out
}

/// A value as the recording stores it: non-finite values are NaN (see `record::run::send_series`).
fn stored(v: f64) -> f64 {
    if v.is_finite() { v } else { f64::NAN }
}

impl HybridArc {
    /// The arc of a run of `scenario` with `seed`, straight from its trace.
    pub fn from_trace(scenario: &str, seed: u64, trace: &Trace) -> HybridArc {
        let states = trace.state.first().map_or(0, Vec::len);
        let mut columns = Vec::new();
        for l in leaves(states, trace.theta.len(), trace.u.len(), trace.clearance.is_some()) {
            let values: Vec<f64> = match l.leaf.split_once('/') {
                Some(("state", i)) => {
                    let i: usize = i.parse::<usize>().expect("a 1-based index") - 1;
                    trace.state.iter().map(|x| x.get(i).copied().unwrap_or(f64::NAN)).collect()
                }
                Some(("theta", i)) => trace.theta[i.parse::<usize>().expect("a 1-based index") - 1].clone(),
                Some(("u", i)) => trace.u[i.parse::<usize>().expect("a 1-based index") - 1].clone(),
                _ => match l.leaf.as_str() {
                    "q" => trace.q.clone(),
                    "V" => trace.v.clone(),
                    "mu" => trace.mu.clone(),
                    "perturbation" => trace.perturbation.clone(),
                    "distance" => trace.distance.clone(),
                    "clearance" => trace.clearance.clone().unwrap_or_default(),
                    other => unreachable!("leaf {other} has no trace column"),
                },
            };
            columns.push(Column { name: l.name, unit: l.unit, meaning: l.meaning, values: values.into_iter().map(stored).collect() });
        }
        HybridArc {
            scenario: scenario.to_string(),
            seed,
            controller: trace.controller.clone(),
            // rerun's own conversion of the timeline, so that both ways give the same nanoseconds.
            t_ns: rerun::TimeColumn::new_duration_secs("t", trace.t.iter().copied()).times_raw().to_vec(),
            j: trace.j.clone(),
            columns,
        }
    }

    /// Number of rows (samples).
    pub fn rows(&self) -> usize {
        self.t_ns.len()
    }

    /// Number of jumps: rows whose `j` is one more than the row before.
    pub fn jumps(&self) -> usize {
        self.j.windows(2).filter(|w| w[1] > w[0]).count()
    }

    /// `t` of row `k` in seconds.
    pub fn t(&self, k: usize) -> f64 {
        self.t_ns[k] as f64 * 1e-9
    }

    /// What the sidecar file says about the arc.
    pub fn sidecar(&self) -> Sidecar {
        let mut columns = vec![
            ColumnInfo { name: "t".into(), unit: "s", meaning: "continuous time t of the hybrid time domain (to the nanosecond)".into() },
            ColumnInfo { name: "j".into(), unit: "1", meaning: "jump counter j (jumps of q and switches of θ)".into() },
        ];
        columns.extend(self.columns.iter().map(|c| ColumnInfo { name: c.name.clone(), unit: c.unit, meaning: c.meaning.clone() }));
        Sidecar {
            scenario: self.scenario.clone(),
            controller: self.controller.clone(),
            seed: self.seed,
            recording_id: crate::record::RecordOptions { seed: self.seed, ..Default::default() }.recording_id(&self.scenario),
            rows: self.rows(),
            jumps: self.jumps(),
            convention: "HyEQ hybrid arc: one row per sample (t, j); at every jump two rows share t, the pre-jump row with j and the post-jump row with j + 1; the paper's quantities are dimensionless (unit 1), t is in seconds; non-finite values are NaN",
            columns,
        }
    }
}

/// The description written beside an exported arc (`<scenario>.<controller>.arc.json`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Sidecar {
    /// The scenario's name.
    pub scenario: String,
    /// The controller of the run.
    pub controller: String,
    /// The scenario's seed.
    pub seed: u64,
    /// The id of the recording the run is written to.
    pub recording_id: String,
    /// Number of rows.
    pub rows: usize,
    /// Number of jumps (row pairs at one t).
    pub jumps: usize,
    /// How the rows are laid out.
    pub convention: &'static str,
    /// Every column, `t` and `j` first.
    pub columns: Vec<ColumnInfo>,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
/// One column as the sidecar describes it.
pub struct ColumnInfo {
    /// The column's header.
    pub name: String,
    /// Its unit.
    pub unit: &'static str,
    /// What it is.
    pub meaning: String,
}
