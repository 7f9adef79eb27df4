//! A run as a hybrid arc (Sec. 2.2 of the paper: a function on a hybrid time domain
//! `E = ∪_j ([t_j, t_{j+1}], j)`): one row per sample `(t, j)` with the state and the signals, in
//! HyEQ's HybridArc convention: at every jump two rows share `t`, the pre-jump row with `j` and the
//! post-jump row with `j + 1` (x(t, j) ∈ D and x(t, j + 1) ∈ G(x(t, j))). The solver's sampler
//! records exactly these rows (see `simulation::Sampler::jump`), and so does the recording.

use serde::Serialize;

use crate::simulation::signals::of_trace;
use crate::simulation::trace::Trace;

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

/// One run's hybrid arc as a table of rows (the export's form of `hybrid::HybridArc`).
#[derive(Debug, Clone, PartialEq)]
pub struct ArcTable {
    /// The scenario's name.
    pub scenario: String,
    /// The scenario's seed.
    pub seed: u64,
    /// The id of the recording the run is (or would be) in: the scenario, the seed and a digest of
    /// the rest (see `record::RecordOptions::recording_id`).
    pub recording_id: String,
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

/// A value as the recording stores it: non-finite values are NaN (see `record::series::send_series`).
fn stored(v: f64) -> f64 {
    if v.is_finite() { v } else { f64::NAN }
}

impl ArcTable {
    /// The arc of a run of `scenario` with `seed` (in the recording `recording_id`), straight from
    /// its trace.
    pub fn from_trace(scenario: &str, seed: u64, recording_id: &str, trace: &Trace) -> ArcTable {
        let columns = of_trace(trace).into_iter().map(|s| Column { values: s.signal.values(trace).iter().copied().map(stored).collect(), name: s.column, unit: s.unit, meaning: s.meaning }).collect();
        ArcTable {
            scenario: scenario.to_string(),
            seed,
            recording_id: recording_id.to_string(),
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

    /// `t` of row `k` in seconds: `t_ns / 1e9`, correctly rounded (the nanoseconds are exact in
    /// an f64 below 2^53 ns, about 104 days), so it equals the CSV's nine-decimal `t` parsed.
    pub fn t(&self, k: usize) -> f64 {
        self.t_ns[k] as f64 / 1e9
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
            recording_id: self.recording_id.clone(),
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
