//! The plants: driftless control-affine systems p' = Σ_i b_i(p) θ_i u_i on a manifold M ⊂ R^N
//! (eq. (16)), with unknown directions θ. Examples supply b_i; controllers never see them except
//! through what their law allows (the averaged and model-based laws).

use nalgebra::SVector;

use crate::math::lanes::Real;
use crate::math::manifold::Manifold;

/// How many per-input values [`PerInput`] holds without allocating: the paper's examples have at
/// most three inputs, and a run evaluates its inputs at every integrator stage.
pub const INLINE_INPUTS: usize = 4;

/// One value per input (u_i, w_i = θ_σ(i) u_i) or per oscillator (η_k): any number, inline up to
/// [`INLINE_INPUTS`] and on the heap beyond, so that a plant may have as many inputs as its
/// manifold needs (SE(3)'s six) while the paper's examples allocate nothing per stage.
pub type PerInput<T> = smallvec::SmallVec<[T; INLINE_INPUTS]>;

/// Runs `f` on a buffer of `n` default values: on the stack for up to [`INLINE_INPUTS`] (what
/// every integrator stage of the paper's examples takes, as fast as the fixed arrays were), on
/// the heap beyond.
#[inline(always)]
pub fn with_buffer<T: Copy + Default, R>(n: usize, f: impl FnOnce(&mut [T]) -> R) -> R {
    crate::math::scratch::with_scratch::<INLINE_INPUTS, T, R>(n, T::default(), f)
}

/// A plant p' = Σ_i b_i(p) θ_{σ(i)} u_i on M.
pub trait Plant<const N: usize>: Sync {
    /// The manifold M the plant evolves on.
    type M: Manifold<N>;

    /// The manifold M.
    fn manifold(&self) -> &Self::M;

    /// The number r of inputs.
    fn inputs(&self) -> usize;

    /// The number of unknown directions θ (usually r).
    fn directions(&self) -> usize {
        self.inputs()
    }

    /// The control vector field b_i(p) ∈ T_pM.
    fn b(&self, p: &SVector<f64, N>, i: usize) -> SVector<f64, N>;

    /// Σ_i b_i(p) w_i with w_i = θ_σ(i) u_i (eq. (16)), by [`drive_sum`]. A plant whose b_i share
    /// their work (the columns of one Jacobian) overrides it to compute them once, with the same
    /// sum.
    fn weighted(&self, p: &SVector<f64, N>, w: &[f64]) -> SVector<f64, N> {
        SVector::from(drive_sum(self.inputs(), w, |i| self.b(p, i).data.0[0]))
    }

    /// The unknown gain that multiplies input i: θ_{σ(i)}, or 1 if none (`None`).
    fn direction_of(&self, i: usize) -> Option<usize> {
        Some(i)
    }

    /// The ideal closed loop's flow (eq. (8)-(9)): -γ Σ_i θ_i² <∇V, b_i> b_i. A plant whose
    /// Lie-bracket average has another form (the nonholonomic vehicle) overrides it.
    fn averaged_flow(&self, p: &SVector<f64, N>, grad: &SVector<f64, N>, theta: &[i8], gamma: f64) -> SVector<f64, N> {
        (0..self.inputs()).fold(SVector::zeros(), |acc, i| {
            let th = self.direction_of(i).map_or(1.0, |k| theta[k] as f64);
            let b = self.b(p, i);
            acc - b * (gamma * th * th * grad.dot(&b))
        })
    }
}

/// The sum Σ_i b_i(p) θ_{σ(i)} u_i for given inputs (eq. (16)), by [`Plant::weighted`].
pub fn drive<const N: usize, P: Plant<N>>(plant: &P, p: &SVector<f64, N>, theta: &[i8], u: &[f64]) -> SVector<f64, N> {
    with_buffer(plant.inputs(), |w: &mut [f64]| {
        for (i, w) in w.iter_mut().enumerate() {
            *w = plant.direction_of(i).map_or(1.0, |k| theta[k] as f64) * u[i];
        }
        plant.weighted(p, w)
    })
}

/// Σ_i b_i w_i over the first `inputs` inputs, w_i = θ_σ(i) u_i, summed from zero input by input:
/// the one sum of the scalar path ([`drive`]) and the lanes' (`LaneModel::drive`), so that both
/// give the same bits (signed zeros included).
#[inline(always)]
pub fn drive_sum<R: Real, const N: usize>(inputs: usize, w: &[R], b: impl Fn(usize) -> [R; N]) -> [R; N] {
    let mut acc = [R::splat(0.0); N];
    for (i, &wi) in w.iter().enumerate().take(inputs) {
        let bi = b(i);
        for n in 0..N {
            acc[n] = acc[n] + bi[n] * wi;
        }
    }
    acc
}
