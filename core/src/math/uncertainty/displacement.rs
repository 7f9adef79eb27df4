//! How measurement noise moves a point: p̃ = D(p, w) for a displacement w ∈ R^m, m <= 3
//! (`noise`'s module doc). [`Displacement`] is what an example's space implements; the
//! built-in spaces' are [`CircleRotation`] (S1), [`TorusRotations`] (S1 × ... × S1),
//! [`SphereRotation`] (S2), [`BodyRotation`] (SO(3)) and [`PlaneShift`] (the vehicles' plane).
//! A user's manifold writes its own (e.g. a rotation of S3 in three of its tangent directions);
//! the registration checks it on the example's own points ([`check`]).

use std::fmt::Debug;

use nalgebra::{SVector, Vector2, Vector3};

use super::Rng;
use crate::math::lanes::{Real, dot};
use crate::math::manifold::exp_as_lanes;
use crate::math::manifold::rotation::hat;
use crate::math::obstacle::Diffeomorphism;

/// How an example displaces a point of its space by a noise vector w ∈ R^m.
///
/// The contract, which [`check`] tests at registration: D(p, 0) = p; D(p, w) stays on the
/// example's manifold; and every |w| <= [`radius`](Self::radius)(b) keeps D(p, w) within
/// [`distance`](Self::distance) b of p, whatever p is (the budget of `[noise]`).
pub trait Displacement: Debug + Send + Sync {
    /// m, the dimension of w: 1, 2 or 3 (w is held as `[f64; 3]`, the entries past m zero).
    fn dim(&self) -> usize;

    /// How many leading coordinates of the state D reads and moves (the rest, e.g. a heading,
    /// stay as they are); a state with fewer is refused at registration.
    fn coordinates(&self) -> usize;

    /// r(b): the largest |w| whose D(p, w) is within distance b of p for every p.
    fn radius(&self, budget: f64) -> f64;

    /// D(p, w), in place on `p` (the whole state; only its first [`coordinates`](Self::coordinates) move).
    fn apply(&self, p: &mut [f64], w: &[f64; 3]);

    /// The example's distance between p and q (what the budget bounds): by default the
    /// Euclidean distance of the whole states (the chord on spheres, Frobenius on SO(3)).
    fn distance(&self, p: &[f64], q: &[f64]) -> f64 {
        let d: Vec<f64> = p.iter().zip(q).map(|(a, b)| a - b).collect();
        nalgebra::DVectorView::from_slice(&d, d.len()).norm()
    }

    /// The numbers D(·, w) reads ([`LANE_MAP`] of them) for a lane formula, worked out once per
    /// held w (see the built-ins); `None` (the default): runs with noise on this space are
    /// stepped one at a time, not in SIMD lanes.
    fn lane_map(&self, _w: &[f64; 3]) -> Option<[f64; LANE_MAP]> {
        None
    }
}

impl dyn Displacement + '_ {
    /// D(p, w) of a state.
    pub fn displaced<const N: usize>(&self, p: &SVector<f64, N>, w: &[f64; 3]) -> SVector<f64, N> {
        let mut out = *p;
        self.apply(out.as_mut_slice(), w);
        out
    }

    /// [`Displacement::distance`] of two states.
    pub fn between<const N: usize>(&self, p: &SVector<f64, N>, q: &SVector<f64, N>) -> f64 {
        self.distance(p.as_slice(), q.as_slice())
    }

    /// A w uniform in the ball |w| <= r of R^m.
    pub(crate) fn uniform(&self, rng: &mut Rng, r: f64) -> [f64; 3] {
        let m = self.dim();
        let mut w = [0.0; 3];
        if r <= 0.0 {
            return w;
        }
        if m == 1 {
            w[0] = r * (2.0 * rng.uniform() - 1.0);
            return w;
        }
        let dir = loop {
            let v: Vec<f64> = (0..m).map(|_| rng.normal()).collect();
            let n = v.iter().map(|x| x * x).sum::<f64>().sqrt();
            if n > 1e-9 {
                break v.into_iter().map(|x| x / n).collect::<Vec<_>>();
            }
        };
        let rad = r * rng.uniform().powf(1.0 / m as f64);
        for (k, d) in dir.iter().enumerate() {
            w[k] = rad * d;
        }
        w
    }

    /// The fixed directions of the adversary's grid (unit vectors of R^m).
    fn directions(&self) -> Vec<[f64; 3]> {
        match self.dim() {
            1 => vec![[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0]],
            2 => (0..24)
                .map(|k| {
                    let a = std::f64::consts::TAU * k as f64 / 24.0;
                    [a.cos(), a.sin(), 0.0]
                })
                .collect(),
            _ => {
                let mut d = Vec::new();
                for x in -1..=1 {
                    for y in -1..=1 {
                        for z in -1..=1 {
                            if (x, y, z) != (0, 0, 0) {
                                let v = Vector3::new(x as f64, y as f64, z as f64).normalize();
                                d.push([v[0], v[1], v[2]]);
                            }
                        }
                    }
                }
                d
            }
        }
    }

    /// argmax_{|w| <= r} f(w) by the grid and compass search described in the module doc.
    pub fn maximise(&self, r: f64, f: &dyn Fn(&[f64; 3]) -> f64) -> [f64; 3] {
        let mut best = ([0.0; 3], f(&[0.0; 3]));
        if r <= 0.0 {
            return best.0;
        }
        let m = self.dim();
        for d in self.directions() {
            for frac in [1.0 / 3.0, 2.0 / 3.0, 1.0] {
                let w = [d[0] * r * frac, d[1] * r * frac, d[2] * r * frac];
                let v = f(&w);
                if v > best.1 {
                    best = (w, v);
                }
            }
        }
        let clamp = |mut w: [f64; 3]| {
            let n = (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]).sqrt();
            if n > r {
                for x in w.iter_mut() {
                    *x *= r / n;
                }
            }
            w
        };
        let mut step = r / 4.0;
        while step > r * 1e-3 {
            let mut moved = false;
            for k in 0..m {
                for sign in [1.0, -1.0] {
                    let mut w = best.0;
                    w[k] += sign * step;
                    let w = clamp(w);
                    let v = f(&w);
                    if v > best.1 {
                        best = (w, v);
                        moved = true;
                    }
                }
            }
            if !moved {
                step /= 2.0;
            }
        }
        best.0
    }
}

/// Refuses a displacement that breaks [`Displacement`]'s contract at the example's own points
/// `points` (its start and target, say), with budgets 0.01 and 0.1 and w along the axes of R^m
/// and their diagonal at the radius: m out of 1..=3, more coordinates than the state has, a
/// point moved by w = 0, off the manifold (`off`, the distance to it, above 1e-9), or beyond its
/// budget. The message says which.
pub fn check<const N: usize>(d: &dyn Displacement, points: &[SVector<f64, N>], off: &dyn Fn(&SVector<f64, N>) -> f64) -> Result<(), String> {
    let m = d.dim();
    if !(1..=3).contains(&m) {
        return Err(format!("its displacement has m = {m} noise coordinates; 1, 2 or 3 are allowed"));
    }
    if d.coordinates() > N {
        return Err(format!("its displacement moves {} coordinates, but the state has {N}", d.coordinates()));
    }
    let mut axes: Vec<[f64; 3]> = (0..m).map(|k| std::array::from_fn(|i| if i == k { 1.0 } else { 0.0 })).collect();
    let diagonal = 1.0 / (m as f64).sqrt();
    axes.push(std::array::from_fn(|i| if i < m { diagonal } else { 0.0 }));
    for p in points {
        // w = 0 leaves p where it is, up to the rounding of a chart's round trip.
        let still = d.between(p, &d.displaced(p, &[0.0; 3]));
        if !(still <= 1e-9) {
            return Err(format!("its displacement moves the point {:?} by {still:e} with w = 0", p.as_slice()));
        }
        for budget in [0.01, 0.1] {
            let r = d.radius(budget);
            if !(r.is_finite() && r > 0.0) {
                return Err(format!("its displacement's radius for a budget of {budget} is {r}; it must be a finite number > 0"));
            }
            for axis in &axes {
                for sign in [1.0, -1.0] {
                    let w = axis.map(|x| sign * r * x);
                    let q = d.displaced(p, &w);
                    let (moved, away) = (d.between(p, &q), off(&q));
                    if !(away <= 1e-9) {
                        return Err(format!("its displacement by w = {w:?} leaves the manifold (distance {away:e}) from {:?}", p.as_slice()));
                    }
                    if !(moved <= budget * (1.0 + 1e-9)) {
                        return Err(format!("its displacement by |w| = radius({budget}) = {r} moves {:?} by {moved}, beyond the budget {budget}", p.as_slice()));
                    }
                }
            }
        }
    }
    Ok(())
}

/// S1 ⊂ R^2: p̃ = exp(w S) p, m = 1.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CircleRotation;

/// A torus T^k = S1 × ... × S1 ⊂ R^{2k} (k <= 3; e.g. a two-link arm's joints): each circle
/// turned by its own angle, p̃_i = exp(w_i S) p_i, m = k.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TorusRotations(pub usize);

/// S2 ⊂ R^3: p̃ = exp(`[w]x`) p, m = 3.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SphereRotation;

/// SO(3) as vec(R) ∈ R^9: R̃ = R exp(`[w]x`), m = 3.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyRotation;

/// The vehicles: z̃ = z + w in the plane (z = φ^-1 of the first three coordinates), p̃ = φ(z̃)
/// with the other coordinates (the heading) unchanged, m = 2. A z̃ inside the ball φ is not
/// defined on is pulled back along w to just outside it (closer, so within the budget).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlaneShift(pub Diffeomorphism);

/// r(b) of a rotation of a unit sphere: 2 asin(b/2) (chord 2 sin(α/2) <= 2 sin(|w|/2) for a
/// rotation by |w| about any axis).
fn sphere_radius(budget: f64) -> f64 {
    2.0 * (budget / 2.0).min(1.0).asin()
}

/// The lane map of a rotation vector w of R^3: [1, k, cos a, sin a, 1 - cos a] with a = |w|,
/// k = w / a ([`UNMOVED`] where a = 0).
fn rotation_map(w: &[f64; 3]) -> [f64; LANE_MAP] {
    let v = Vector3::new(w[0], w[1], w[2]);
    let a = v.norm();
    let mut m = UNMOVED;
    if a > 0.0 {
        let k = v / a;
        m[0] = 1.0;
        m[1..7].copy_from_slice(&[k[0], k[1], k[2], a.cos(), a.sin(), 1.0 - a.cos()]);
    }
    m
}

impl Displacement for CircleRotation {
    fn dim(&self) -> usize {
        1
    }
    fn coordinates(&self) -> usize {
        2
    }
    fn radius(&self, budget: f64) -> f64 {
        sphere_radius(budget)
    }
    fn apply(&self, p: &mut [f64], w: &[f64; 3]) {
        let m = self.lane_map(w).expect("S1 has a lane map");
        let q = circle_lanes(&m, &[p[0], p[1]]);
        p[..2].copy_from_slice(&q);
    }
    /// [1, cos w, sin w].
    fn lane_map(&self, w: &[f64; 3]) -> Option<[f64; LANE_MAP]> {
        let (s, c) = w[0].sin_cos();
        let mut m = [0.0; LANE_MAP];
        m[..3].copy_from_slice(&[1.0, c, s]);
        Some(m)
    }
}

impl Displacement for TorusRotations {
    fn dim(&self) -> usize {
        self.0
    }
    fn coordinates(&self) -> usize {
        2 * self.0
    }
    /// The chord is sqrt(Σ 4 sin²(w_i / 2)); 4 sin²(√s / 2) is concave in s = w_i², so over
    /// |w| = r it is largest for equal w_i: sqrt(k) 2 sin(r / (2 sqrt(k))) <= b.
    fn radius(&self, budget: f64) -> f64 {
        let rk = (self.0 as f64).sqrt();
        2.0 * rk * (budget / (2.0 * rk)).min(1.0).asin()
    }
    fn apply(&self, p: &mut [f64], w: &[f64; 3]) {
        for (i, wi) in w.iter().enumerate().take(self.0) {
            let (s, c) = wi.sin_cos();
            let q = exp_as_lanes(c, s, &[p[2 * i], p[2 * i + 1]]);
            p[2 * i..2 * i + 2].copy_from_slice(&q);
        }
    }
}

impl Displacement for SphereRotation {
    fn dim(&self) -> usize {
        3
    }
    fn coordinates(&self) -> usize {
        3
    }
    fn radius(&self, budget: f64) -> f64 {
        sphere_radius(budget)
    }
    fn apply(&self, p: &mut [f64], w: &[f64; 3]) {
        let q = sphere_lanes(&rotation_map(w), &[p[0], p[1], p[2]]);
        p[..3].copy_from_slice(&q);
    }
    fn lane_map(&self, w: &[f64; 3]) -> Option<[f64; LANE_MAP]> {
        Some(rotation_map(w))
    }
}

impl Displacement for BodyRotation {
    fn dim(&self) -> usize {
        3
    }
    fn coordinates(&self) -> usize {
        9
    }
    /// |R exp(`[w]x`) - R|_F = 2√2 sin(|w|/2), exactly.
    fn radius(&self, budget: f64) -> f64 {
        2.0 * (budget / (2.0 * std::f64::consts::SQRT_2)).min(1.0).asin()
    }
    fn apply(&self, p: &mut [f64], w: &[f64; 3]) {
        let m = self.lane_map(w).expect("SO(3) has a lane map");
        let q = body_lanes(&m, &p[..9].try_into().expect("vec(R) has nine entries"));
        p[..9].copy_from_slice(&q);
    }
    /// \[1, E\] with E = exp(`[w]x`) column by column, by Rodrigues: E = I + sin a `[k]x` + (1 - cos a) `[k]x²`.
    fn lane_map(&self, w: &[f64; 3]) -> Option<[f64; LANE_MAP]> {
        let v = Vector3::new(w[0], w[1], w[2]);
        let a = v.norm();
        let mut m = UNMOVED;
        if a > 0.0 {
            let kx = hat(&(v / a));
            let e = nalgebra::Matrix3::identity() + kx * a.sin() + kx * kx * (1.0 - a.cos());
            m[0] = 1.0;
            m[1..].copy_from_slice(e.as_slice());
        }
        Some(m)
    }
}

impl Displacement for PlaneShift {
    fn dim(&self) -> usize {
        2
    }
    fn coordinates(&self) -> usize {
        3
    }
    fn radius(&self, budget: f64) -> f64 {
        budget
    }
    fn apply(&self, p: &mut [f64], w: &[f64; 3]) {
        let chart = &self.0;
        let z = chart.phi_inv(&Vector3::new(p[0], p[1], p[2]));
        let mut dz = Vector2::new(w[0], w[1]);
        let outside = |d: &Vector2<f64>| (z + d - chart.center).norm() > chart.d0 * (1.0 + 1e-9);
        if !outside(&dz) {
            // Shorten along w: s = 0 is outside (z is), s = 1 is not.
            let (mut lo, mut hi) = (0.0, 1.0);
            for _ in 0..60 {
                let mid = 0.5 * (lo + hi);
                if outside(&(dz * mid)) { lo = mid } else { hi = mid }
            }
            dz *= lo;
        }
        let m = chart.phi(&(z + dz));
        p[..3].copy_from_slice(m.as_slice());
    }
    /// The distance in the plane, |z(p) - z(q)|.
    fn distance(&self, p: &[f64], q: &[f64]) -> f64 {
        let z = |x: &[f64]| self.0.phi_inv(&Vector3::new(x[0], x[1], x[2]));
        (z(p) - z(q)).norm()
    }
}

/// How many numbers a displacement's lane map holds ([`Displacement::lane_map`]): a flag (1:
/// displace, 0: leave p as it is) and, at most, SO(3)'s E.
pub const LANE_MAP: usize = 10;

/// The lane map of a point left as it is (a budget of 0, or w = 0 where the formula would divide
/// by |w|).
pub const UNMOVED: [f64; LANE_MAP] = [0.0; LANE_MAP];

/// `moved` where the map's flag is 1, else p (so that p comes back bit for bit, -0 included).
#[inline(always)]
fn keep_unmoved<R: Real, const N: usize>(m: &[R; LANE_MAP], p: &[R; N], moved: [R; N]) -> [R; N] {
    let on = m[0].eq(R::splat(1.0));
    std::array::from_fn(|n| R::select(on, moved[n], p[n]))
}

/// D(p, w) on S1, exp(w S) p = (c p1 + s p2, -s p1 + c p2), from the lane map [1, c, s].
#[inline(always)]
pub fn circle_lanes<R: Real>(m: &[R; LANE_MAP], p: &[R; 2]) -> [R; 2] {
    keep_unmoved(m, p, exp_as_lanes(m[1], m[2], p))
}

/// D(p, w) on S2 by Rodrigues, x cos a + (k × x) sin a + k (<k, x> (1 - cos a)), summed in that
/// order with nalgebra's cross and dot products, from the lane map [1, k, cos a, sin a, 1 - cos a].
#[inline(always)]
pub fn sphere_lanes<R: Real>(m: &[R; LANE_MAP], x: &[R; 3]) -> [R; 3] {
    let (k, ca, sa, omc) = ([m[1], m[2], m[3]], m[4], m[5], m[6]);
    let cross = [k[1] * x[2] - k[2] * x[1], k[2] * x[0] - k[0] * x[2], k[0] * x[1] - k[1] * x[0]];
    let along = dot(&k, x) * omc;
    keep_unmoved(m, x, std::array::from_fn(|i| (x[i] * ca + cross[i] * sa) + k[i] * along))
}

/// D(R, w) on SO(3), vec(R E), from the lane map [1, E] (E column by column): each entry
/// (R E)_ij = (R_i0 E_0j + R_i1 E_1j) + R_i2 E_2j, in the order of nalgebra's 3 × 3 product.
#[inline(always)]
pub fn body_lanes<R: Real>(m: &[R; LANE_MAP], p: &[R; 9]) -> [R; 9] {
    let e = |k: usize, j: usize| m[1 + k + 3 * j];
    let moved = std::array::from_fn(|n| {
        let (i, j) = (n % 3, n / 3);
        (p[i] * e(0, j) + p[i + 3] * e(1, j)) + p[i + 6] * e(2, j)
    });
    keep_unmoved(m, p, moved)
}
