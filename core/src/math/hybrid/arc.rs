//! A hybrid arc as data (HyEQ's `HybridArc`): the rows (t, j, x, d) of a solution, with both the
//! pre-jump row (t, j) and the post-jump row (t, j + 1) at every jump, so that a plot over t shows the
//! discontinuities and a plot over j the jumps.

use super::{HybridTime, Observer, State, Termination};

/// One row of a hybrid arc: the hybrid time and the state there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArcRow<const N: usize, Dsc> {
    /// (t, j).
    pub time: HybridTime,
    /// (x, d).
    pub state: State<N, Dsc>,
}

/// An observer that keeps every row of the solution: the initial state, the end of every flow
/// step, and the state before and after every jump (a row is not repeated when the last flow step
/// already ended at the pre-jump state, nor between two jumps at the same t).
///
/// ```
/// use nalgebra::Vector1;
/// use synseek_core::math::hybrid::{HybridArc, SolverOptions, State, simulate};
/// use synseek_core::math::hybrid::test_models::DecayTimer;
///
/// // x' = -x from 1, reset to 1 when x falls to 0.5: jumps at t = k ln 2.
/// let opts = SolverOptions { step: 0.01, t_end: 2.0, ..Default::default() };
/// let mut arc = HybridArc::new();
/// simulate(&DecayTimer { level: 0.5 }, State { x: Vector1::new(1.0), d: 0 }, &opts, &mut arc);
/// let jumps: Vec<_> = arc.jumps().collect();
/// assert_eq!(jumps.len(), 2);
/// for (k, (before, after)) in jumps.iter().enumerate() {
///     assert!((before.time.t - (k as f64 + 1.0) * 2f64.ln()).abs() < 1e-9);
///     assert_eq!((before.time.t, before.time.j + 1), (after.time.t, after.time.j));
///     assert!((before.state.x[0] - 0.5).abs() < 1e-9 && after.state.x[0] == 1.0);
/// }
/// assert_eq!(arc.rows().last().unwrap().time.t, 2.0);
/// ```
#[derive(Debug, Clone)]
pub struct HybridArc<const N: usize, Dsc> {
    rows: Vec<ArcRow<N, Dsc>>,
    termination: Option<Termination>,
}

impl<const N: usize, Dsc> Default for HybridArc<N, Dsc> {
    fn default() -> Self {
        HybridArc { rows: Vec::new(), termination: None }
    }
}

impl<const N: usize, Dsc: Copy + PartialEq> HybridArc<N, Dsc> {
    /// An empty arc, to pass to [`simulate`](super::simulate).
    pub fn new() -> Self {
        Self::default()
    }

    /// Every row, in the order of the hybrid time domain.
    pub fn rows(&self) -> &[ArcRow<N, Dsc>] {
        &self.rows
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.rows.len()
    }

    /// Whether no row was kept (the arc was not simulated yet).
    pub fn is_empty(&self) -> bool {
        self.rows.is_empty()
    }

    /// Why the solution stopped, once it has.
    pub fn termination(&self) -> Option<&Termination> {
        self.termination.as_ref()
    }

    /// Every jump as its (pre-jump, post-jump) rows, in order.
    pub fn jumps(&self) -> impl Iterator<Item = (&ArcRow<N, Dsc>, &ArcRow<N, Dsc>)> {
        self.rows.windows(2).filter(|w| w[1].time.j == w[0].time.j + 1).map(|w| (&w[0], &w[1]))
    }

    fn push(&mut self, time: HybridTime, s: &State<N, Dsc>) {
        let row = ArcRow { time, state: *s };
        if self.rows.last() != Some(&row) {
            self.rows.push(row);
        }
    }
}

impl<const N: usize, Dsc: Copy + PartialEq> Observer<N, Dsc> for HybridArc<N, Dsc> {
    fn start(&mut self, time: HybridTime, s: &State<N, Dsc>) {
        self.rows.clear();
        self.termination = None;
        self.push(time, s);
    }

    fn flow_step(&mut self, time: HybridTime, s: &State<N, Dsc>) {
        self.push(time, s);
    }

    fn jump(&mut self, time: HybridTime, before: &State<N, Dsc>, after: &State<N, Dsc>) {
        self.push(time, before);
        self.push(HybridTime { t: time.t, j: time.j + 1 }, after);
    }

    fn finish(&mut self, time: HybridTime, s: &State<N, Dsc>, why: &Termination) {
        self.push(time, s);
        self.termination = Some(why.clone());
    }
}
