//! The synergistic family on the sphere S2 (Section 4.3): W(p) = 1 - <p, p*>,
//! Φ_q(p) = exp((3/2 - q) W(p) [p*_⊥]x) p, V_q = W ∘ Φ_q, with p*_⊥ ⊥ p* a unit vector.
//! δ-gap for δ ∈ (0, 1).

use nalgebra::{RealField, SVector, Vector3};

use super::{PotentialFamily, c};

/// {V_1, V_2} on S2 with target p* and rotation axis p*_⊥.
#[derive(Debug, Clone, Copy)]
pub struct SphereFamily {
    pub target: Vector3<f64>,
    pub perp: Vector3<f64>,
}

/// exp(a [k]x) p by Rodrigues' formula, for a unit axis k.
pub fn rodrigues<T: RealField + Copy>(k: &Vector3<f64>, a: T, p: &SVector<T, 3>) -> SVector<T, 3> {
    let k: SVector<T, 3> = k.map(c::<T>);
    let (s, co) = (a.sin(), a.cos());
    p * co + k.cross(p) * s + k * (k.dot(p) * (T::one() - co))
}

impl SphereFamily {
    /// Φ_q(p).
    pub fn phi_q<T: RealField + Copy>(&self, p: &SVector<T, 3>, q: usize) -> SVector<T, 3> {
        rodrigues(&self.perp, c::<T>(1.5 - q as f64) * self.w(p), p)
    }
}

impl PotentialFamily<3> for SphereFamily {
    fn v_q<T: RealField + Copy>(&self, p: &SVector<T, 3>, q: usize) -> T {
        self.w(&self.phi_q(p, q))
    }

    fn w<T: RealField + Copy>(&self, p: &SVector<T, 3>) -> T {
        T::one() - p.dot(&self.target.map(c::<T>))
    }

    fn delta_range(&self) -> (f64, f64) {
        (0.0, 1.0)
    }
}
