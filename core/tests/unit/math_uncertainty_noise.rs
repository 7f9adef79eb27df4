//! The tests of `math::uncertainty::noise` (src/math/uncertainty/noise.rs), from outside the crate: they use its public API (and `synseek_core::internals`).

use nalgebra::SVector;
use nalgebra::{Vector2, Vector3};
use std::sync::Arc;
use synseek_core::math::manifold::rotation::hat;
use synseek_core::math::manifold::rotation::{unvec, vec};
use synseek_core::math::manifold::sampler;
use synseek_core::math::manifold::{Manifold, SO3, UnitSphere};
use synseek_core::math::obstacle::Diffeomorphism;
use synseek_core::math::synergy::{CircleFamily, PotentialFamily, SphereFamily, mu};
use synseek_core::math::uncertainty::Rng;
use synseek_core::math::uncertainty::displacement::{BodyRotation, CircleRotation, PlaneShift, SphereRotation, TorusRotations, body_lanes, sphere_lanes};
use synseek_core::math::uncertainty::noise::*;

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
