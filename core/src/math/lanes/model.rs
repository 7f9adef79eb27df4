//! An example's closed loop (12) written once over [`Real`], so that an ensemble steps many runs
//! in SIMD lanes with the scalar path's own operations: the lane model an example implements to
//! have its studies run in lanes (`Built::with_lanes` registers it).

use super::{Real, dot};
use crate::math::uncertainty::displacement::LANE_MAP;

/// The most inputs, and oscillators, of a run that steps in lanes: the lanes hold them in
/// fixed-size arrays inside the kernel. The lane models (the paper's examples) have at most three;
/// a run with more steps on the scalar path (`simulation::lanes`, where a job `takes` its lane), with the same results.
pub const LANE_INPUTS: usize = 4;

/// How many numbers of an example its lane formulas may read (p*, a centre, a radius, ...).
pub const MAX_CONSTANTS: usize = 8;

/// An example whose closed loop (12) can be stepped in lanes: its plant, family, pull and
/// retraction written once over [`Real`], operation for operation as its scalar code computes
/// them (`Plant::b` through `plant::drive`, `PotentialFamily::value_and_min` and `w`,
/// `Example::perturbation_toward`, `Manifold::retract`), so that lanes and scalar agree bit for
/// bit. Register it with `Built::with_lanes` instead of `Built::new`.
pub trait LaneModel<const N: usize>: Sized + 'static {
    /// The numbers of this example that the formulas read, e.g. p* (the rest zero).
    fn constants(&self) -> [f64; MAX_CONSTANTS];
    /// Σ_i b_i(p) w_i with w_i = θ_σ(i) u_i, as `plant::drive` sums it (from zero, input by input).
    fn drive<R: Real>(k: &[R; MAX_CONSTANTS], p: &[R; N], w: &[R; LANE_INPUTS]) -> [R; N];
    /// W(p).
    fn w<R: Real>(k: &[R; MAX_CONSTANTS], p: &[R; N]) -> R;
    /// (V_q(p), min_q' V_q'(p)), q per lane as a number.
    fn value_and_min<R: Real>(k: &[R; MAX_CONSTANTS], p: &[R; N], q: R) -> (R, R);
    /// The pull of amplitude a and radius r towards `toward` (zero where a = 0 or outside the ball).
    fn perturbation<R: Real>(k: &[R; MAX_CONSTANTS], p: &[R; N], a: R, r: R, toward: &[R; N]) -> [R; N];
    /// The retraction onto M.
    fn retract<R: Real>(p: &[R; N]) -> [R; N];
    /// Whether the runs watch a clearance at [`Self::watched`] (`Example::clearance_point`).
    const WATCHES: bool = false;
    /// The point of the plane whose clearance the runs watch, as `Example::clearance_point`
    /// computes it (for examples with an obstacle; never called where `WATCHES` is false).
    #[inline(always)]
    fn watched<R: Real>(_k: &[R; MAX_CONSTANTS], _p: &[R; N]) -> [R; 2] {
        [R::splat(0.0); 2]
    }
    /// Whether runs with measurement noise go into the lanes: the example's `Displacement` has a
    /// lane map (`Displacement::lane_map`) and [`Self::displace`] is its formula.
    const DISPLACES: bool = false;
    /// D(p, w) from the lane map of a held w, as `Displacement::apply` computes it (e.g.
    /// `displacement::circle_lanes`; never called where `DISPLACES` is false).
    #[inline(always)]
    fn displace<R: Real>(_m: &[R; LANE_MAP], p: &[R; N]) -> [R; N] {
        *p
    }
}

/// |z - centre| < radius per lane (or for one value): where the sampler's 1-Lipschitz bound shows
/// that a step's end needs no exact clearance (`Sampler::clear_ball`). Both paths decide with it.
#[inline(always)]
pub fn within<R: Real>(z: &[R; 2], centre: &[R; 2], radius: R) -> R::Mask {
    let d = [z[0] - centre[0], z[1] - centre[1]];
    dot(&d, &d).sqrt().lt(radius)
}
