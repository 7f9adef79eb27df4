//! An example of any dimension N behind one object-safe trait, so that scenarios, studies, the
//! report and the benchmarks hold "a built example" without matching on which one it is. The
//! blanket implementation for [`Typed`] is the only place the const generic N is erased.

use std::any::Any;
use std::fmt::Debug;

use super::lanes::{LaneChoice, RunMany};
use super::reference::{Overhead, overhead};
use super::{RunOutput, RunSettings, run_watched};
use crate::error::InputError;
use crate::example::scene::{PaperLayout, Projection, Scene};
use crate::example::{Initial, StudyExample, TrackingMetric};
use crate::math::controller::{EsInput, Law};
use crate::math::lanes::model::LaneModel;
use crate::math::uncertainty::Rng;
use crate::simulation::trace::Trace;

/// A built example, whatever its dimension.
pub trait Runnable: Send + Sync + Debug {
    /// Runs `law`, calling `watch` with the trace so far (as `simulation::run` runs, after the
    /// checks a prepared scenario has passed).
    fn run_watched(&self, law: Law, settings: &RunSettings, watch: Option<&mut dyn FnMut(&Trace)>) -> RunOutput;
    /// Runs `law` from every job (each an example of this one's type with its settings), in SIMD
    /// lanes where the example has a lane model and `lanes` is wider than one, else one after
    /// another; the outputs, in job order, are those of `run_watched` bit for bit (wall-clock
    /// seconds aside: a run in lanes reports its span in the ensemble).
    fn run_many(&self, law: Law, jobs: &[(&dyn Runnable, &RunSettings)], lanes: LaneChoice) -> Vec<RunOutput>;
    /// Whether this example steps its runs in SIMD lanes (`StudyExample::lanes`).
    fn has_lanes(&self) -> bool;
    /// The static picture (see [`crate::example::Example::scene`]).
    fn scene(&self) -> Scene;
    /// How the law (11) drives each input (see [`crate::example::Example::es_inputs`]).
    fn es_inputs(&self) -> Vec<EsInput>;
    /// A Monte Carlo start (see [`StudyExample::draw_initial`]).
    fn draw_initial(&self, rng: &mut Rng) -> Initial;
    /// The figure's projection (see [`StudyExample::projection`]).
    fn projection(&self) -> Projection;
    /// The paper's layout of the example (see [`StudyExample::paper_layout`]).
    fn paper_layout(&self) -> PaperLayout;
    /// The eps-sweep's distance (see [`StudyExample::tracking_metric`]).
    fn tracking_metric(&self) -> TrackingMetric;
    /// Whether runs measure a clearance to an obstacle: the example reports one at its start.
    fn has_obstacle(&self) -> bool;
    /// Whether runs draw a rigid body: the example reports an attitude at its start.
    fn has_rigid_body(&self) -> bool;
    /// |Q|, the family's number of logic modes.
    fn modes(&self) -> usize;
    /// The point drawn in the scene for state `p` (see [`crate::example::Example::display`]).
    fn display(&self, p: &[f64]) -> [f32; 3];
    /// Checks `settings` for `law` as [`super::run`] does (see [`super::validate::validate`]).
    fn validate(&self, law: Law, settings: &RunSettings) -> Result<(), InputError>;
    /// The solver against a plain RK4 loop over the same closed loop (the benchmark).
    fn solver_overhead(&self, law: Law, settings: &RunSettings, repeats: usize) -> Overhead;
    /// The initial state p(0) in the state's coordinates (`perturbation.toward` is built as one).
    fn initial_state(&self) -> Vec<f64>;
    /// An estimate of the Lipschitz constant of μ along `trace` (the largest difference quotient of μ along the run's samples).
    fn mu_lipschitz(&self, trace: &Trace) -> f64;
    /// The target p* in the state's coordinates.
    fn target_state(&self) -> Vec<f64>;
    /// The bad critical point p# in the state's coordinates.
    fn bad_state(&self) -> Vec<f64>;
    /// A state as the scenario file writes `p0` (see [`StudyExample::start_of`]).
    fn start_of(&self, state: &[f64]) -> Vec<f64>;
    /// V_q at the states drawn at the grid's points (`xs` by `ys`, row k is `ys[k]`), for examples
    /// drawn in the plane (see [`Example::from_display`](crate::example::Example::from_display));
    /// `None` for the others. A point with no state (inside an obstacle) is NaN.
    fn potential_grid(&self, q: usize, xs: &[f64], ys: &[f64]) -> Option<Vec<f64>>;
    /// The typed example, for code that knows which it is (`downcast_ref::<Typed<N, E>>()`).
    fn as_any(&self) -> &dyn Any;
}

/// An example `E` on R^N, erased to [`Runnable`], with its ensembles in SIMD lanes if it has a
/// lane model (`Built::with_lanes`).
#[derive(Clone)]
pub struct Typed<const N: usize, E> {
    /// The example.
    pub example: E,
    lanes: Option<RunMany<N, E>>,
}

impl<const N: usize, E: Debug> Debug for Typed<N, E> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Typed").field("example", &self.example).field("lanes", &self.lanes.is_some()).finish()
    }
}

impl<const N: usize, E: StudyExample<N>> Typed<N, E> {
    /// `example`, its runs each on the scalar solver.
    pub fn new(example: E) -> Self {
        Typed { example, lanes: None }
    }
}

impl<const N: usize, E: StudyExample<N> + LaneModel<N>> Typed<N, E> {
    /// `example`, its studies' runs stepped in SIMD lanes (`simulation::lanes`).
    pub fn with_lanes(example: E) -> Self {
        Typed { example, lanes: Some(super::lanes::run_ensemble::<N, E>) }
    }
}

impl<const N: usize, E> Runnable for Typed<N, E>
where
    E: StudyExample<N> + Debug + Send + Sync + 'static,
{
    fn run_watched(&self, law: Law, settings: &RunSettings, watch: Option<&mut dyn FnMut(&Trace)>) -> RunOutput {
        run_watched(&self.example, law, settings, watch)
    }
    fn run_many(&self, law: Law, jobs: &[(&dyn Runnable, &RunSettings)], lanes: LaneChoice) -> Vec<RunOutput> {
        if lanes.width > 1
            && let Some(run_many) = self.lanes
        {
            // Every job an example of this type (else each runs alone).
            let typed: Option<Vec<(&E, &RunSettings)>> = jobs.iter().map(|(r, s)| r.as_any().downcast_ref::<Self>().map(|t| (&t.example, *s))).collect();
            if let Some(typed) = typed {
                return run_many(law, &typed, lanes);
            }
        }
        jobs.iter().map(|(r, s)| r.run_watched(law, s, None)).collect()
    }
    fn has_lanes(&self) -> bool {
        self.lanes.is_some()
    }
    fn scene(&self) -> Scene {
        self.example.scene()
    }
    fn es_inputs(&self) -> Vec<EsInput> {
        self.example.es_inputs()
    }
    fn draw_initial(&self, rng: &mut Rng) -> Initial {
        self.example.draw_initial(rng)
    }
    fn projection(&self) -> Projection {
        self.example.projection()
    }
    fn paper_layout(&self) -> PaperLayout {
        self.example.paper_layout()
    }
    fn tracking_metric(&self) -> TrackingMetric {
        self.example.tracking_metric()
    }
    fn has_obstacle(&self) -> bool {
        self.example.clearance(&self.example.initial()).is_some()
    }
    fn has_rigid_body(&self) -> bool {
        self.example.attitude(&self.example.initial()).is_some()
    }
    fn modes(&self) -> usize {
        crate::math::synergy::PotentialFamily::modes(self.example.family())
    }
    fn display(&self, p: &[f64]) -> [f32; 3] {
        self.example.display(&nalgebra::SVector::<f64, N>::from_column_slice(p))
    }
    fn validate(&self, law: Law, settings: &RunSettings) -> Result<(), InputError> {
        super::validate::validate(&self.example, law, settings)
    }
    fn solver_overhead(&self, law: Law, settings: &RunSettings, repeats: usize) -> Overhead {
        overhead(&self.example, law, settings, repeats)
    }
    fn initial_state(&self) -> Vec<f64> {
        self.example.initial().as_slice().to_vec()
    }
    fn mu_lipschitz(&self, trace: &Trace) -> f64 {
        lipschitz_along(&self.example, &trace.state, &trace.q)
    }
    fn target_state(&self) -> Vec<f64> {
        self.example.target().as_slice().to_vec()
    }
    fn bad_state(&self) -> Vec<f64> {
        self.example.bad_point().as_slice().to_vec()
    }
    fn start_of(&self, state: &[f64]) -> Vec<f64> {
        self.example.start_of(&nalgebra::SVector::<f64, N>::from_column_slice(state))
    }
    fn potential_grid(&self, q: usize, xs: &[f64], ys: &[f64]) -> Option<Vec<f64>> {
        use crate::math::synergy::PotentialFamily as _;
        let e = &self.example;
        // Planar at all: the target has a state in the plane.
        let t = e.display(&e.target());
        e.from_display([t[0] as f64, t[1] as f64])?;
        Some(ys.iter().flat_map(|&y| xs.iter().map(move |&x| e.from_display([x, y]).map_or(f64::NAN, |p| e.family().v_q(&p, q)))).collect())
    }
    fn as_any(&self) -> &dyn Any {
        self
    }
}

/// At every sample (`states` with their modes `q`) of a run, the difference quotient |μ(D(x, w), q) - μ(x, q)| / |D(x, w) - x|
/// for displacements w of 10^-4 along the axes of R^m (both signs), the largest over the run: an
/// estimate of the Lipschitz constant of μ(·, q) where the run goes (0 for an example without a
/// displacement).
pub fn lipschitz_along<const N: usize, E: crate::example::Example<N>>(e: &E, states: &[Vec<f64>], q: &[f64]) -> f64 {
    let Some(d) = e.displacement() else { return 0.0 };
    let mut l: f64 = 0.0;
    let dirs: Vec<[f64; 3]> = match d.dim() {
        1 => vec![[1.0, 0.0, 0.0]],
        2 => vec![[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.7071, 0.7071, 0.0]],
        _ => vec![[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
    };
    for (x, q) in states.iter().zip(q) {
        let x = nalgebra::SVector::<f64, N>::from_column_slice(x);
        let q = *q as usize;
        let m0 = crate::math::synergy::mu(e.family(), &x, q);
        for w in &dirs {
            for sign in [1e-4, -1e-4] {
                let y = d.displaced(&x, &[w[0] * sign, w[1] * sign, w[2] * sign]);
                let dist = d.between(&x, &y);
                if dist > 0.0 {
                    l = l.max((crate::math::synergy::mu(e.family(), &y, q) - m0).abs() / dist);
                }
            }
        }
    }
    l
}
