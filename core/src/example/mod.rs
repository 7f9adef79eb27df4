//! The paper's examples as data plus a thin constructor: each supplies its manifold and b_i (the
//! plant), its synergistic family, its target and bad point, and how to draw it. No controller code
//! is written per example.
//!
//! Two traits: [`Example`] is what a run needs (any user system implements it and runs with
//! `simulation::run`); [`StudyExample`] adds what the studies, the report and the figures need of a
//! built-in (registered) example, with defaults only where one follows from the rest (`start_of`,
//! `paper_layout`), so that a forgotten piece is a compile error.

mod circle;
pub mod custom;
mod holonomic;
pub(crate) mod nonholonomic;
pub mod scene;
mod so3;
mod sphere;
mod vehicle;

pub use circle::{Circle, CirclePlant};
pub use holonomic::{Holonomic, HolonomicPlant};
pub use nonholonomic::{Nonholonomic, NonholonomicPlant};
pub use so3::{AttitudePlant, RigidBody};
pub use sphere::{Sphere2, SpherePlant};
pub use vehicle::Vehicle;

use nalgebra::SVector;

use crate::example::scene::{PaperLayout, Projection, Scene};
use crate::math::controller::EsInput;
use crate::math::perturbation::Perturbation;
use crate::math::plant::Plant;
use crate::math::rng::Rng;
use crate::math::synergy::PotentialFamily;
use crate::math::uncertainty::displacement::Displacement;

/// One of the paper's examples, instantiated from a scenario.
pub trait Example<const N: usize>: Sync {
    /// The plant p' = Σ_i b_i(p) θ_i u_i.
    type Plant: Plant<N>;
    /// The synergistic family {V_q} (and W).
    type Family: PotentialFamily<N>;

    /// The plant.
    fn plant(&self) -> &Self::Plant;
    /// The synergistic family.
    fn family(&self) -> &Self::Family;

    /// p(0).
    fn initial(&self) -> SVector<f64, N>;
    /// p*.
    fn target(&self) -> SVector<f64, N>;
    /// p#, the bad critical point where continuous laws can be trapped.
    fn bad_point(&self) -> SVector<f64, N>;

    /// Distance to the target in the ambient space (chord on spheres, Frobenius on SO(3)).
    fn distance(&self, p: &SVector<f64, N>) -> f64 {
        (p - self.target()).norm()
    }

    /// The point drawn in the scene for state p.
    fn display(&self, p: &SVector<f64, N>) -> [f32; 3];

    /// The attitude drawn for state p, for examples that draw a rigid body.
    fn attitude(&self, _p: &SVector<f64, N>) -> Option<[[f32; 3]; 3]> {
        None
    }

    /// The direction the vehicle faces (a vector in scene coordinates, drawn as an arrow at
    /// `display(p)`), for examples with a heading: the nonholonomic vehicle's ψ.
    fn heading(&self, _p: &SVector<f64, N>) -> Option<[f32; 3]> {
        None
    }

    /// The static picture.
    fn scene(&self) -> Scene;

    /// The adversarial perturbation d(p) with amplitude a and radius r (NOTES), towards p#.
    fn perturbation(&self, p: &SVector<f64, N>, amplitude: f64, radius: f64) -> SVector<f64, N> {
        self.perturbation_toward(p, amplitude, radius, &self.bad_point())
    }

    /// The same pull towards another point of M (`perturbation.toward`, e.g. a critical point of
    /// V_q rather than of W): by default the ambient pull projected on T_pM. An example whose pull
    /// lives elsewhere (the vehicles, in the plane) overrides it.
    fn perturbation_toward(&self, p: &SVector<f64, N>, amplitude: f64, radius: f64, toward: &SVector<f64, N>) -> SVector<f64, N> {
        Perturbation { amplitude, radius, toward: *toward }.at(self.plant().manifold(), p)
    }

    /// Clearance between the vehicle and the obstacle's true shape (negative when penetrating),
    /// for examples with an obstacle.
    fn clearance(&self, _p: &SVector<f64, N>) -> Option<f64> {
        None
    }

    /// The point z of the plane at which `clearance` is measured, for examples with an obstacle
    /// whose clearance is 1-Lipschitz in z (a distance to a set, less the vehicle's radius): the
    /// solver then skips the exact query while the bound shows that a step's end is neither
    /// closer than the closest so far nor in the obstacle. `None` (the default): every step
    /// computes it.
    fn clearance_point(&self, _p: &SVector<f64, N>) -> Option<[f64; 2]> {
        None
    }

    /// How measurement noise displaces a point of this example's space (`uncertainty::noise`),
    /// checked at registration (`displacement::check`); `None`: the example refuses `[noise]`
    /// and `sweep noise`.
    fn displacement(&self) -> Option<std::sync::Arc<dyn Displacement>> {
        None
    }

    /// The state drawn at point `xy` of the plane, for examples drawn in the plane: the report's
    /// level sets of V_q are computed through it. By default a state of R^2 that `display` shows
    /// at `xy` itself (so a user's planar system has them without writing this); `None` otherwise.
    fn from_display(&self, xy: [f64; 2]) -> Option<SVector<f64, N>> {
        if N != 2 {
            return None;
        }
        let p = SVector::<f64, N>::from_column_slice(&xy);
        let shown = self.display(&p);
        ((shown[0] as f64 - xy[0]).abs() + (shown[1] as f64 - xy[1]).abs() < 1e-5 * (1.0 + xy[0].abs() + xy[1].abs())).then_some(p)
    }

    /// How the law (11) drives each input: by default input i by oscillator i.
    fn es_inputs(&self) -> Vec<EsInput> {
        (0..self.plant().inputs()).map(|i| EsInput::Dither { oscillator: i, quadrature: false }).collect()
    }
}

/// What the studies (Monte Carlo, the eps-sweep), the report and its figures need to know about
/// an example beyond running it. Every registered example implements it (the registration
/// requires it), with defaults for [`StudyExample::start_of`] and [`StudyExample::paper_layout`]. (Its ensembles in SIMD lanes come with its lane model,
/// `math::lanes::model::LaneModel`, registered by `Built::with_lanes`.)
pub trait StudyExample<const N: usize>: Example<N> {
    /// A uniformly drawn start for Monte Carlo studies (global practical stability is checked
    /// by sampling), as the scenario file writes it.
    fn draw_initial(&self, rng: &mut Rng) -> Initial;

    /// How the report's figure projects the displayed points.
    fn projection(&self) -> Projection;

    /// How the eps-sweep measures the distance between the ES run and the averaged run.
    fn tracking_metric(&self) -> TrackingMetric;

    /// State `p` as the scenario file writes `p0` (a study's ball is centred at p* or p# in
    /// these coordinates, where the starts are drawn): the state itself unless the file writes
    /// it otherwise (the vehicles: their position in the plane).
    fn start_of(&self, p: &SVector<f64, N>) -> Vec<f64> {
        p.as_slice().to_vec()
    }

    /// How the report's figure and the recordings' "as in the paper" tab lay the example out
    /// (Section 4): by default as it draws itself ([`PaperLayout::of`]); the circle is drawn
    /// lifted by time (Fig. 1).
    fn paper_layout(&self) -> PaperLayout {
        drawn_as_itself(self)
    }
}

/// The layout of an example drawn as it draws itself (its projection, and a body frame if it has
/// an attitude): the default of [`StudyExample::paper_layout`], for an override's other cases.
pub fn drawn_as_itself<const N: usize, E: StudyExample<N> + ?Sized>(example: &E) -> PaperLayout {
    PaperLayout::of(example.projection(), example.attitude(&example.initial()).is_some())
}

/// A drawn initial state, as scenario values.
#[derive(Debug, Clone, PartialEq)]
pub struct Initial {
    /// `p0` as the scenario file writes it.
    pub p0: Vec<f64>,
    /// A heading ψ(0) (the nonholonomic vehicle), `psi0` in the scenario file.
    pub psi0: Option<Vec<f64>>,
}

/// The distance the eps-sweep measures between two runs at equal times.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TrackingMetric {
    /// The ambient distance of the states (chord on spheres, Frobenius on SO(3)).
    State,
    /// The Euclidean distance of the displayed points (the vehicles' positions in the plane).
    Display,
}

impl TrackingMetric {
    /// The words the eps-sweep's result file uses for the metric.
    pub fn describe(self) -> &'static str {
        match self {
            TrackingMetric::State => "ambient distance of the states (chord, Frobenius)",
            TrackingMetric::Display => "Euclidean distance of the vehicle positions in the plane",
        }
    }
}

/// `[x, y, 0]` or `[x, y, z]` for display.
pub(crate) fn point3(p: &[f64]) -> [f32; 3] {
    [p[0] as f32, p[1] as f32, p.get(2).copied().unwrap_or(0.0) as f32]
}
