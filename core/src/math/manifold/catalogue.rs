//! The manifolds a scenario file can name for a system of its own: R^n, the unit sphere S^n
//! (n >= 1), SO(3), the torus T^k = S1 × ... × S1, and products of these (`"S2 x R1"`), each
//! embedded as the paper's examples are (S^n ⊂ R^(n+1), SO(3) as vec(R) ⊂ R^9 column by column,
//! a product by stacking its factors' coordinates, T^k ⊂ R^(2k)).
//!
//! Projection and retraction act on each factor's block alone (T_p(M1 × M2) = T M1 × T M2), with
//! the same operations as [`UnitSphere`](super::UnitSphere) and [`SO3`], so a
//! catalogued S2 or SO(3) steps bit for bit as the built-in examples' manifolds.

use nalgebra::SVector;

use super::{Manifold, SO3};
use crate::math::rng::Rng;

/// One factor of a catalogued manifold.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Factor {
    /// R^n: no constraint.
    Euclidean(usize),
    /// The unit sphere S^n ⊂ R^(n+1).
    Sphere(usize),
    /// SO(3) as vec(R) ⊂ R^9 (column-major).
    Rotations,
}

impl Factor {
    /// Its ambient coordinates.
    pub fn ambient(&self) -> usize {
        match *self {
            Factor::Euclidean(n) => n,
            Factor::Sphere(n) => n + 1,
            Factor::Rotations => 9,
        }
    }

    /// Its dimension.
    pub fn dim(&self) -> usize {
        match *self {
            Factor::Euclidean(n) | Factor::Sphere(n) => n,
            Factor::Rotations => 3,
        }
    }

    fn name(&self) -> String {
        match *self {
            Factor::Euclidean(n) => format!("R{n}"),
            Factor::Sphere(n) => format!("S{n}"),
            Factor::Rotations => "SO3".into(),
        }
    }
}

/// A manifold of the catalogue: its factors, in the order of their coordinates.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Catalogued {
    factors: Vec<Factor>,
}

/// The largest n of R^n, S^n and T^k a scenario may name (an ambient space beyond the compiled
/// dimensions is refused by the caller anyway).
const MAX_N: usize = 64;

impl Catalogued {
    /// Reads a name: `R3`, `S2`, `SO3`, `T2` (also written `R^3`, `S^2`, `SO(3)`, `T^2`), or a
    /// product of these joined by `x` or `×` (`S1 x S1`, `S2xR1`).
    pub fn parse(text: &str) -> Result<Catalogued, String> {
        let mut factors = Vec::new();
        for part in text.split(['x', '×']) {
            let p: String = part.chars().filter(|c| !c.is_whitespace() && !matches!(c, '^' | '(' | ')')).collect();
            let number = |digits: &str| -> Result<usize, String> {
                let n: usize =
                    digits.parse().map_err(|_| format!("`{}` is not a manifold of the catalogue: R<n>, S<n>, SO3 or T<k>, or a product of these joined by x (e.g. \"S2 x R1\")", part.trim()))?;
                if n == 0 || n > MAX_N {
                    return Err(format!("`{}`: the dimension must be in 1..={MAX_N}", part.trim()));
                }
                Ok(n)
            };
            if p == "SO3" {
                factors.push(Factor::Rotations);
            } else if let Some(d) = p.strip_prefix('R') {
                factors.push(Factor::Euclidean(number(d)?));
            } else if let Some(d) = p.strip_prefix('S') {
                factors.push(Factor::Sphere(number(d)?));
            } else if let Some(d) = p.strip_prefix('T') {
                factors.extend(std::iter::repeat_n(Factor::Sphere(1), number(d)?));
            } else {
                number("")?;
            }
        }
        Ok(Catalogued { factors })
    }

    /// The factors, in the order of their coordinates.
    pub fn factors(&self) -> &[Factor] {
        &self.factors
    }

    /// The ambient dimension N (the state's coordinates p1..pN).
    pub fn ambient(&self) -> usize {
        self.factors.iter().map(Factor::ambient).sum()
    }

    /// The dimension of M.
    pub fn dim(&self) -> usize {
        self.factors.iter().map(Factor::dim).sum()
    }

    /// The name, factors joined by " x " (a torus as its circles).
    pub fn name(&self) -> String {
        self.factors.iter().map(Factor::name).collect::<Vec<_>>().join(" x ")
    }

    /// Each factor with the range of its coordinates.
    fn blocks(&self) -> impl Iterator<Item = (Factor, std::ops::Range<usize>)> + '_ {
        self.factors.iter().scan(0, |start, f| {
            let r = *start..*start + f.ambient();
            *start = r.end;
            Some((*f, r))
        })
    }

    /// Projects v onto T_pM in place (p, v: the whole state).
    pub fn project_slices(&self, p: &[f64], v: &mut [f64]) {
        for (f, r) in self.blocks() {
            match f {
                Factor::Euclidean(_) => {}
                Factor::Sphere(_) => {
                    let (p, v) = (&p[r.clone()], &mut v[r]);
                    // v - <p, v> p, summed left to right as `UnitSphere` sums it.
                    let d = p.iter().zip(v.iter()).fold(0.0, |acc, (a, b)| acc + a * b);
                    for (vn, pn) in v.iter_mut().zip(p) {
                        *vn -= pn * d;
                    }
                }
                Factor::Rotations => {
                    let out = SO3::project_tangent_lanes(&nine(&p[r.clone()]), &nine(&v[r.clone()]));
                    v[r].copy_from_slice(&out);
                }
            }
        }
    }

    /// Retracts p onto M in place.
    pub fn retract_slice(&self, p: &mut [f64]) {
        for (f, r) in self.blocks() {
            match f {
                Factor::Euclidean(_) => {}
                Factor::Sphere(_) => {
                    let block = &mut p[r];
                    let norm = block.iter().fold(0.0, |acc, x| acc + x * x).sqrt();
                    for x in block.iter_mut() {
                        *x /= norm;
                    }
                }
                Factor::Rotations => {
                    let out = SO3::retract_lanes(&nine(&p[r.clone()]));
                    p[r].copy_from_slice(&out);
                }
            }
        }
    }

    /// How far p is from M: the largest of its blocks' distances (a sphere's | |p| - 1 |, SO(3)'s
    /// Frobenius distance to its retraction).
    pub fn distance_slices(&self, p: &[f64]) -> f64 {
        let mut back = p.to_vec();
        self.retract_slice(&mut back);
        back.iter().zip(p).map(|(a, b)| (a - b) * (a - b)).sum::<f64>().sqrt()
    }

    /// A start drawn for a Monte Carlo study: uniform (Haar) on each sphere and SO(3), and on
    /// each R^n uniform in the box `center ± spread` (the target's block by default).
    pub fn draw(&self, rng: &mut Rng, center: &[f64], spread: f64) -> Vec<f64> {
        let mut p = Vec::with_capacity(self.ambient());
        for (f, r) in self.blocks() {
            match f {
                Factor::Euclidean(_) => p.extend(center[r].iter().map(|c| c + spread * (2.0 * rng.uniform() - 1.0))),
                Factor::Sphere(n) => p.extend(super::sampler::sphere(rng, n + 1)),
                Factor::Rotations => {
                    let rows = super::sampler::rotation(rng);
                    // The sampler gives R row by row; the state is vec(R), column by column.
                    p.extend((0..9).map(|k| rows[3 * (k % 3) + k / 3]));
                }
            }
        }
        p
    }
}

fn nine(s: &[f64]) -> [f64; 9] {
    s.try_into().expect("an SO(3) block has nine coordinates")
}

impl<const N: usize> Manifold<N> for Catalogued {
    fn project_tangent(&self, p: &SVector<f64, N>, v: &SVector<f64, N>) -> SVector<f64, N> {
        let mut out = *v;
        self.project_slices(p.as_slice(), out.as_mut_slice());
        out
    }

    fn retract(&self, p: &SVector<f64, N>) -> SVector<f64, N> {
        let mut out = *p;
        self.retract_slice(out.as_mut_slice());
        out
    }

    fn distance_to(&self, p: &SVector<f64, N>) -> f64 {
        self.distance_slices(p.as_slice())
    }
}
