//! The two laws that measure a gradient rather than a value: the averaged closed loop's inputs
//! (eq. (9)), which also know θ, and the model-based synergistic feedback, designed for θ = 1.

use nalgebra::SVector;

use crate::math::plant::Plant;

/// u_i = -γ <∇V, θ_i b_i(p)> of eq. (9) into `u` (one per input), for `grad` = ∇V at the
/// measured point. (The averaged flow itself is the plant's, `Plant::averaged_flow`: it differs
/// from Σ b_i θ_i u_i for the nonholonomic vehicle.)
pub fn averaged_inputs<const N: usize, P: Plant<N>>(plant: &P, p: &SVector<f64, N>, grad: &SVector<f64, N>, theta: &[i8], gamma: f64, u: &mut [f64]) {
    for (i, ui) in u.iter_mut().enumerate().take(plant.inputs()) {
        let th = plant.direction_of(i).map_or(1.0, |k| theta[k] as f64);
        *ui = -gamma * th * grad.dot(&plant.b(p, i));
    }
}

/// u_i = -γ <∇V_q, b_i(p)>: the synergistic feedback designed as if θ = 1, applied to the true
/// switching plant.
pub fn synergistic_inputs<const N: usize, P: Plant<N>>(plant: &P, p: &SVector<f64, N>, grad: &SVector<f64, N>, gamma: f64, u: &mut [f64]) {
    for (i, ui) in u.iter_mut().enumerate().take(plant.inputs()) {
        *ui = -gamma * grad.dot(&plant.b(p, i));
    }
}
