//! Measurement noise: the perturbations d_1, d_2 and d_4 of the paper's Corollary "Robustness"
//! (the sets C, D, the flow map's argument, the jump map's argument), as a scenario's `[noise]`.
//!
//! Two perturbed copies of the state p ∈ M are made, each within its own budget of p (in the
//! example's distance: chord on S1 and S2, |R̃ - R|_F on SO(3), Euclidean in the plane for the
//! vehicles):
//!
//! - the **logic point** p̃_L, |p̃_L - p| <= `logic`: what the q-logic sees, μ(p̃_L, q) in the flow
//!   and jump sets of eq. (19) (d_1) and q⁺ ∈ argmin_q V_q(p̃_L) in the jump map (d_4);
//! - the **measured point** p̃_M, |p̃_M - p| <= `measurement`: where the law measures, V(p̃_M) in
//!   (11a) for the oscillatory laws, ∇V(p̃_M) for the averaged and model-based ones (d_2).
//!
//! **Held.** A perturbed point is p̃ = D(p, w) for a displacement w ∈ R^m (the example's
//! [`Displacement`](super::displacement): a rotation angle on S1, a rotation vector on S2, a body rotation vector on
//! SO(3), a shift in the plane), and w is held for `hold` seconds: on [k·hold, (k+1)·hold) the
//! same w_k. `hold` is a multiple of the solver's step, so the changes of w fall on step
//! boundaries: a step never straddles two w's (the closed loop takes a step's w from its start,
//! see `HybridSystem::begin_step`), and the guards of eq. (19) stay continuous within a step,
//! where the solver locates their crossings. Each D keeps the budget whatever p is: |w| <= r(b),
//! with r(b) = 2 asin(b/2) for a rotation of a unit sphere (chord 2 sin(α/2) <= 2 sin(|w|/2) for a
//! rotation by |w| about any axis), r(b) = 2 asin(b / (2√2)) on SO(3)
//! (|R exp(`[w]x`) - R|_F = 2√2 sin(|w|/2), exactly), and r(b) = b in the plane.
//!
//! **Kinds.**
//! - `uniform`: w_k uniform in the ball |w| <= r(b) of R^m (direction from m normals, radius
//!   r U^{1/m}); the draw of interval k is a pure function of (the run's seed, k), so every
//!   controller of a comparison, on any thread, sees the same realisation.
//! - `adversarial`: the worst case for the hysteresis. The logic jumps at p̃_L iff μ(p̃_L, q) >= δ,
//!   so the adversary that makes it jump whenever any point within the budget would is the
//!   maximiser of μ(·, q) over the ball: w_k = argmax_{|w| <= r(b)} μ(D(p, w), q), taken at the
//!   first instant of interval k from the state (p, q) there and held. Since μ = max(g, 0) with
//!   the smooth g(x) = V_q(x) - min_{q' ≠ q} V_q'(x), a maximiser of g is one of μ (where μ > 0
//!   somewhere in the ball; else every point is), and g has no flat plateau where a search would
//!   stall, so g is what is maximised. It is found numerically: g on a grid of the ball (w = 0, and radii r/3, 2r/3, r in every direction of a fixed set:
//!   ±1 on S1; 24 angles in the plane; the 26 directions of the cube's faces, edges and corners in
//!   R^3), then a compass search from the best grid point (steps r/4 halved to r/1000, kept in the
//!   ball). The measured point uses the same rule within its own budget (the adversary has one
//!   strategy: favour the switch). It is deterministic, so it too is identical across threads.

use std::sync::Arc;

use nalgebra::SVector;
use serde::{Deserialize, Serialize};

use super::Rng;
pub use super::displacement::{Displacement, LANE_MAP, UNMOVED};
use crate::math::lanes::Real;

/// Which noise: random in the ball, or the maximiser of μ over it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum NoiseKind {
    #[default]
    /// Uniform in the ball.
    Uniform,
    /// The maximiser of μ over the ball.
    Adversarial,
}

impl NoiseKind {
    /// The kind's name as scenario files write it.
    pub fn name(self) -> &'static str {
        match self {
            NoiseKind::Uniform => "uniform",
            NoiseKind::Adversarial => "adversarial",
        }
    }

    /// The kind named `name` ([`NoiseKind::name`]), if there is one.
    pub fn parse(name: &str) -> Option<NoiseKind> {
        [NoiseKind::Uniform, NoiseKind::Adversarial].into_iter().find(|k| k.name() == name)
    }
}

/// A scenario's `[noise]` table (absent: no noise).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NoiseConfig {
    #[serde(default)]
    /// `uniform` or `adversarial`.
    pub kind: NoiseKind,
    /// Budget of the logic point p̃_L (d_1, d_4), in the example's distance.
    #[serde(default)]
    pub logic: f64,
    /// Budget of the measured point p̃_M (d_2).
    #[serde(default)]
    pub measurement: f64,
    /// Seconds each displacement is held (a multiple of the solver step; default one sample
    /// period, 1 / solver.samples_per_second).
    #[serde(default)]
    pub hold: Option<f64>,
}

/// The validated noise of a run: kind, budgets as displacement radii, hold, seed.
#[derive(Debug, Clone, PartialEq)]
pub struct NoiseSettings {
    /// `uniform` or `adversarial`.
    pub kind: NoiseKind,
    /// The logic point's budget (d_1, d_4), or its held displacement.
    pub logic: f64,
    /// The measured point's budget (d_2), or its held displacement.
    pub measurement: f64,
    /// Seconds each displacement is held.
    pub hold: f64,
    /// The run's seed (the θ schedule's), from which the noise's own stream is derived.
    pub seed: u64,
}

/// The pair of displacements held on one interval.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Held {
    /// The logic point's budget (d_1, d_4), or its held displacement.
    pub logic: [f64; 3],
    /// The measured point's budget (d_2), or its held displacement.
    pub measurement: [f64; 3],
}

/// The seed of interval k's uniform draw: SplitMix64 of the run's seed, a constant and k.
/// t / hold with the rounding slack of [`NoiseSettings::interval`]: the interval index is its floor,
/// for one run and for an ensemble's lanes alike.
#[inline(always)]
pub(crate) fn interval_position<R: Real>(t: R, hold: R) -> R {
    t / hold + R::splat(1e-9)
}

fn interval_seed(seed: u64, k: u64) -> u64 {
    let mut z = seed ^ 0x6e6f_6973_655f_7631; // "noise_v1"
    z = z.wrapping_add(k.wrapping_mul(0x9E37_79B9_7F4A_7C15));
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

impl NoiseSettings {
    /// The interval index of time t: k with k·hold <= t < (k+1)·hold (a rounding slack of 1e-9
    /// hold, so that t on a step boundary that equals (k+1)·hold is in interval k+1).
    pub fn interval(&self, t: f64) -> u64 {
        crate::math::lanes::floor(interval_position(t, self.hold)).max(0.0) as u64
    }

    /// The uniform draw of interval k: a pure function of (seed, k).
    pub fn uniform(&self, d: &dyn Displacement, k: u64) -> Held {
        let mut rng = Rng::new(interval_seed(self.seed, k));
        let logic = d.uniform(&mut rng, d.radius(self.logic));
        let measurement = d.uniform(&mut rng, d.radius(self.measurement));
        Held { logic, measurement }
    }

    /// The adversarial pair at (p, q): the maximisers of `gap` = g(·) = V_q - min_{q' ≠ q} V_q' (see
    /// the module doc) over each ball.
    pub fn adversarial<const N: usize>(&self, d: &dyn Displacement, p: &SVector<f64, N>, gap: &dyn Fn(&SVector<f64, N>) -> f64) -> Held {
        let f = |w: &[f64; 3]| gap(&d.displaced(p, w));
        let logic = d.maximise(d.radius(self.logic), &f);
        let measurement = if self.measurement == self.logic { logic } else { d.maximise(d.radius(self.measurement), &f) };
        Held { logic, measurement }
    }
}

/// The noise of one run as the closed loop uses it: the held displacements of the intervals met
/// so far (the last few; a step and its root finding touch at most two) and the interval of the
/// current flow step.
#[derive(Debug)]
pub struct HeldNoise {
    /// Kind, budgets, hold and seed.
    pub settings: NoiseSettings,
    /// How the example displaces its points.
    pub displacement: Arc<dyn Displacement>,
    cache: std::cell::RefCell<[(u64, Held); 4]>,
    step: std::cell::Cell<u64>,
}

impl HeldNoise {
    /// The held noise of a run, before its first interval.
    pub fn new(settings: NoiseSettings, displacement: Arc<dyn Displacement>) -> Self {
        let empty = (u64::MAX, Held { logic: [0.0; 3], measurement: [0.0; 3] });
        HeldNoise { settings, displacement, cache: std::cell::RefCell::new([empty; 4]), step: std::cell::Cell::new(0) }
    }

    /// A flow step starts at t: its stages all use the displacement of t's interval.
    pub fn begin_step(&self, t: f64) {
        self.step.set(self.settings.interval(t));
    }

    /// The interval of the current flow step.
    pub fn step_interval(&self) -> u64 {
        self.step.get()
    }

    /// The displacements of interval k if they were computed already.
    pub fn cached(&self, k: u64) -> Option<Held> {
        self.cache.borrow().iter().find(|(i, _)| *i == k).map(|(_, h)| *h)
    }

    /// The displacements of interval k; an adversarial pair is computed at the first request, from
    /// the state p there and `gap` = g(·) of the module doc for the current q.
    pub fn held<const N: usize>(&self, k: u64, p: &SVector<f64, N>, gap: &dyn Fn(&SVector<f64, N>) -> f64) -> Held {
        if let Some(h) = self.cached(k) {
            return h;
        }
        let h = match self.settings.kind {
            NoiseKind::Uniform => self.settings.uniform(&*self.displacement, k),
            NoiseKind::Adversarial => self.settings.adversarial(&*self.displacement, p, gap),
        };
        let mut cache = self.cache.borrow_mut();
        // Replace the oldest interval (an empty slot has index u64::MAX, so it goes first).
        let slot = (0..4).min_by_key(|&i| if cache[i].0 == u64::MAX { 0 } else { cache[i].0.wrapping_add(1) }).unwrap_or(0);
        cache[slot] = (k, h);
        h
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::manifold::rotation::hat;
    use crate::math::manifold::rotation::{unvec, vec};
    use crate::math::manifold::sampler;
    use crate::math::manifold::{Manifold, SO3, UnitSphere};
    use crate::math::obstacle::Diffeomorphism;
    use crate::math::synergy::{CircleFamily, PotentialFamily, SphereFamily, mu};
    use crate::math::uncertainty::displacement::{BodyRotation, CircleRotation, PlaneShift, SphereRotation, TorusRotations, body_lanes, sphere_lanes};
    use nalgebra::{Vector2, Vector3};

    fn settings(kind: NoiseKind, b: f64) -> NoiseSettings {
        NoiseSettings { kind, logic: b, measurement: b / 2.0, hold: 0.02, seed: 7 }
    }

    fn chart() -> Diffeomorphism {
        Diffeomorphism { center: Vector2::zeros(), d0: 1.0 }
    }

    /// The spaces of the tests: each built-in displacement.
    #[derive(Debug, Clone, Copy)]
    enum Space {
        Circle,
        Torus(usize),
        Sphere,
        Body,
        Plane,
    }

    fn displacement(s: Space) -> Arc<dyn Displacement> {
        match s {
            Space::Circle => Arc::new(CircleRotation),
            Space::Torus(k) => Arc::new(TorusRotations(k)),
            Space::Sphere => Arc::new(SphereRotation),
            Space::Body => Arc::new(BodyRotation),
            Space::Plane => Arc::new(PlaneShift(chart())),
        }
    }

    /// Random points of each example's space, as states.
    fn points<const N: usize>(d: Space, n: usize, rng: &mut Rng) -> Vec<SVector<f64, N>> {
        (0..n)
            .map(|_| match d {
                Space::Circle | Space::Sphere => SVector::from_column_slice(&sampler::sphere(rng, N)),
                Space::Torus(k) => {
                    let mut p = SVector::<f64, N>::zeros();
                    for i in 0..k {
                        p.as_mut_slice()[2 * i..2 * i + 2].copy_from_slice(&sampler::sphere(rng, 2));
                    }
                    p
                }
                Space::Body => {
                    let r = sampler::rotation(rng);
                    SVector::from_column_slice(&vec(&nalgebra::Matrix3::from_row_slice(&r)).as_slice()[..N])
                }
                Space::Plane => {
                    let c = chart();
                    // Some close to the bounding ball, where D must shorten w.
                    let rad = 1.0 + 0.002 + 3.0 * rng.uniform().powi(3);
                    let a = std::f64::consts::TAU * rng.uniform();
                    let m = c.phi(&Vector2::new(rad * a.cos(), rad * a.sin()));
                    let mut p = SVector::<f64, N>::zeros();
                    p.as_mut_slice()[..3].copy_from_slice(m.as_slice());
                    if N == 5 {
                        p[3] = 1.0;
                    }
                    p
                }
            })
            .collect()
    }

    /// Whatever p and whichever kind, the perturbed point is within its budget of p (and on M);
    /// uniform draws fill the ball (some come within 10% of its edge).
    fn budget_is_never_exceeded<const N: usize>(space: Space, check_manifold: &dyn Fn(&SVector<f64, N>) -> f64) {
        let mut rng = Rng::new(3);
        let d = &*displacement(space);
        for b in [0.0, 0.01, 0.1, 0.5] {
            let s = settings(NoiseKind::Uniform, b);
            let mut largest: f64 = 0.0;
            for (i, p) in points::<N>(space, 200, &mut rng).iter().enumerate() {
                let h = s.uniform(d, i as u64);
                // An adversary with an arbitrary objective: the farthest point, which must still be
                // within the budget.
                let far = d.maximise(d.radius(b), &|w| d.between(p, &d.displaced(p, w)));
                for w in [h.logic, far] {
                    let q = d.displaced(p, &w);
                    let dist = d.between(p, &q);
                    assert!(dist <= b + 1e-12, "{d:?}: {dist} > budget {b}");
                    assert!(check_manifold(&q) < 1e-12, "{d:?}: off M");
                }
                let dm = d.between(p, &d.displaced(p, &h.measurement));
                assert!(dm <= b / 2.0 + 1e-12, "{d:?}: measurement {dm} > {}", b / 2.0);
                largest = largest.max(d.between(p, &d.displaced(p, &h.logic)));
            }
            if b > 0.0 && !matches!(space, Space::Sphere) {
                assert!(largest > 0.9 * b, "{d:?}: the draws reach the edge of the ball ({largest} vs {b})");
            }
        }
    }

    #[test]
    fn the_budget_is_never_exceeded_on_every_space() {
        budget_is_never_exceeded::<2>(Space::Circle, &|q| Manifold::<2>::distance_to(&UnitSphere, q));
        budget_is_never_exceeded::<3>(Space::Sphere, &|q| Manifold::<3>::distance_to(&UnitSphere, q));
        budget_is_never_exceeded::<9>(Space::Body, &|q| SO3.distance_to(q));
        let on_torus = |q: &SVector<f64, 4>| (q[0].hypot(q[1]) - 1.0).abs() + (q[2].hypot(q[3]) - 1.0).abs();
        budget_is_never_exceeded::<4>(Space::Torus(2), &on_torus);
        budget_is_never_exceeded::<3>(Space::Plane, &|q| (q[1].hypot(q[2]) - 1.0).abs());
        budget_is_never_exceeded::<5>(Space::Plane, &|q| (q[1].hypot(q[2]) - 1.0).abs() + (q[3] - 1.0).abs());
    }

    /// The adversary's μ against a brute-force search of the ball (a fine grid, 2000 points on S1
    /// and 80 x 80 in the plane): never more than 1e-3 below the best the grid finds.
    #[test]
    fn the_adversary_finds_the_maximum_of_mu_over_the_ball() {
        let circle = CircleFamily { target: Vector2::new(0.0, 1.0) };
        let s = settings(NoiseKind::Adversarial, 0.2);
        let mut rng = Rng::new(11);
        let d = &*displacement(Space::Circle);
        for p in points::<2>(Space::Circle, 100, &mut rng) {
            for q in 1..=2 {
                let m = |x: &SVector<f64, 2>| mu(&circle, x, q);
                let g = |x: &SVector<f64, 2>| circle.v_q(x, q) - circle.v_q(x, 3 - q);
                let h = s.adversarial(d, &p, &g);
                let r = d.radius(0.2);
                let brute = (0..=2000).map(|k| m(&d.displaced(&p, &[r * (2.0 * k as f64 / 2000.0 - 1.0), 0.0, 0.0]))).fold(f64::MIN, f64::max);
                assert!(m(&d.displaced(&p, &h.logic)) >= brute - 1e-3, "p = {p:?}, q = {q}");
            }
        }
        let sphere = SphereFamily { target: Vector3::z(), perp: Vector3::y() };
        let d = &*displacement(Space::Sphere);
        for p in points::<3>(Space::Sphere, 40, &mut rng) {
            let m = |x: &SVector<f64, 3>| mu(&sphere, x, 1);
            let g = |x: &SVector<f64, 3>| sphere.v_q(x, 1) - sphere.v_q(x, 2);
            let h = s.adversarial(d, &p, &g);
            // The rotations about axes ⊥ p move p; brute force over that disk, 80 x 80.
            let e1 = if p.x.abs() < 0.9 { Vector3::x() } else { Vector3::y() };
            let e1 = (e1 - p * p.dot(&e1)).normalize();
            let e2 = p.cross(&e1);
            let r = d.radius(0.2);
            let mut brute = f64::MIN;
            for i in 0..=80 {
                for j in 0..=80 {
                    let (a, b) = (r * (2.0 * i as f64 / 80.0 - 1.0), r * (2.0 * j as f64 / 80.0 - 1.0));
                    if a.hypot(b) <= r {
                        let w = e1 * a + e2 * b;
                        brute = brute.max(m(&d.displaced(&p, &[w[0], w[1], w[2]])));
                    }
                }
            }
            assert!(m(&d.displaced(&p, &h.logic)) >= brute - 1e-3, "p = {p:?}: {} vs {brute}", m(&d.displaced(&p, &h.logic)));
        }
    }

    /// The uniform draw of an interval is a function of (seed, k) alone: the same in any order of
    /// asking, different for another seed or interval.
    #[test]
    fn uniform_draws_depend_on_seed_and_interval_only() {
        let d = &SphereRotation as &dyn Displacement;
        let s = settings(NoiseKind::Uniform, 0.1);
        let forward: Vec<Held> = (0..50).map(|k| s.uniform(d, k)).collect();
        let backward: Vec<Held> = (0..50).rev().map(|k| s.uniform(d, k)).collect();
        assert!(forward.iter().eq(backward.iter().rev()));
        assert_ne!(forward[0], forward[1]);
        let other = NoiseSettings { seed: 8, ..s.clone() };
        assert_ne!(other.uniform(d, 0), forward[0]);
        // Interval boundaries: t = k hold belongs to interval k.
        assert_eq!(s.interval(0.0), 0);
        assert_eq!(s.interval(0.019999), 0);
        assert_eq!(s.interval(3.0 * 0.02), 3);
        assert_eq!(s.interval(0.1 + 0.2 - 0.1), 10);
    }

    /// The lane formulas that `apply` calls are the products nalgebra computes, bit for bit
    /// (its Rodrigues on S2, R E on SO(3)), on random points and displacements, exact zeros among
    /// their entries; and a w of length 0 leaves the point as it is, -0 included.
    #[test]
    fn the_lane_formulas_are_nalgebras_products() {
        let mut rng = Rng::new(11);
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        for i in 0..2000 {
            let w = [rng.normal() * 0.3, rng.normal() * 0.3, if i % 7 == 0 { 0.0 } else { rng.normal() * 0.3 }];
            let v = Vector3::new(w[0], w[1], w[2]);
            let (a, k) = (v.norm(), v / v.norm());
            let mut x = Vector3::from_column_slice(&sampler::sphere(&mut rng, 3));
            if i % 5 == 0 {
                x[1] = 0.0;
            }
            let rodrigues = x * a.cos() + k.cross(&x) * a.sin() + k * (k.dot(&x) * (1.0 - a.cos()));
            let lanes = sphere_lanes(&SphereRotation.lane_map(&w).unwrap(), &[x[0], x[1], x[2]]);
            assert_eq!(bits(&lanes), bits(rodrigues.as_slice()), "S2, w = {w:?}");
            let r = nalgebra::Matrix3::from_row_slice(&sampler::rotation(&mut rng));
            let p = vec(&r);
            let kx = hat(&k);
            let e = nalgebra::Matrix3::identity() + kx * a.sin() + kx * kx * (1.0 - a.cos());
            let product = vec(&(unvec(&p) * e));
            let lanes = body_lanes(&BodyRotation.lane_map(&w).unwrap(), &p.data.0[0]);
            assert_eq!(bits(&lanes), bits(product.as_slice()), "SO(3), w = {w:?}");
        }
        let p = [-0.0, 1.0, 0.0];
        assert_eq!(bits(&sphere_lanes(&SphereRotation.lane_map(&[0.0; 3]).unwrap(), &p)), bits(&p));
        assert_eq!(SphereRotation.lane_map(&[0.0; 3]), Some(UNMOVED));
        assert!(TorusRotations(2).lane_map(&[0.1; 3]).is_none());
    }
}
