//! The plants: driftless control-affine systems p' = Σ_i b_i(p) θ_i u_i on a manifold M ⊂ R^N
//! (eq. (16)), with unknown directions θ. Examples supply b_i; controllers never see them except
//! through what their law allows (the averaged and model-based laws).

use nalgebra::SVector;

use crate::math::manifold::Manifold;

/// The most inputs a plant may have (the examples have at most 3).
pub const MAX_INPUTS: usize = 4;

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

/// The sum Σ_i b_i(p) θ_{σ(i)} u_i for given inputs.
pub fn drive<const N: usize, P: Plant<N>>(plant: &P, p: &SVector<f64, N>, theta: &[i8], u: &[f64]) -> SVector<f64, N> {
    (0..plant.inputs()).fold(SVector::zeros(), |acc, i| {
        let th = plant.direction_of(i).map_or(1.0, |k| theta[k] as f64);
        acc + plant.b(p, i) * (th * u[i])
    })
}
