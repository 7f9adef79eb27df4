//! The tests of `math::manifold::sampler` (src/math/manifold/sampler.rs), from outside the crate: they use its public API (and `synseek_core::internals`).

use synseek_core::math::manifold::sampler::*;
use synseek_core::math::rng::Rng;

/// Pearson's χ² statistic of `values` in [lo, hi) binned against a density's cell masses.
fn chi_square(values: &[f64], lo: f64, hi: f64, bins: usize, mass: impl Fn(f64, f64) -> f64) -> f64 {
    let mut counts = vec![0.0; bins];
    let w = (hi - lo) / bins as f64;
    for v in values {
        let k = (((v - lo) / w) as usize).min(bins - 1);
        counts[k] += 1.0;
    }
    let n = values.len() as f64;
    (0..bins)
        .map(|k| {
            let expected = n * mass(lo + k as f64 * w, lo + (k + 1) as f64 * w);
            (counts[k] - expected).powi(2) / expected
        })
        .sum()
}

// 20 bins: 19 degrees of freedom, whose 99.9% quantile is 43.82; a correct sampler fails this
// once in a thousand seeds, a wrong density (e.g. uniform angles on SO(3)) fails it always.
const CHI2_19_999: f64 = 43.82;

#[test]
fn circle_angles_are_uniform() {
    let mut rng = Rng::new(5);
    let a: Vec<f64> = (0..20_000)
        .map(|_| {
            let p = sphere(&mut rng, 2);
            p[1].atan2(p[0])
        })
        .collect();
    let pi = std::f64::consts::PI;
    let stat = chi_square(&a, -pi, pi, 20, |x0, x1| (x1 - x0) / (2.0 * pi));
    assert!(stat < CHI2_19_999, "χ² = {stat}");
}

#[test]
fn sphere_heights_are_uniform_archimedes() {
    // On S2 the z-coordinate of a uniform point is uniform on [-1, 1] (Archimedes).
    let mut rng = Rng::new(6);
    let z: Vec<f64> = (0..20_000).map(|_| sphere(&mut rng, 3)[2]).collect();
    let stat = chi_square(&z, -1.0, 1.0, 20, |a, b| (b - a) / 2.0);
    assert!(stat < CHI2_19_999, "χ² = {stat}");
}

#[test]
fn rotation_angles_follow_the_haar_density() {
    // The rotation angle of a Haar rotation has density (1 - cos t) / π on [0, π].
    let mut rng = Rng::new(7);
    let angles: Vec<f64> = (0..20_000)
        .map(|_| {
            let r = rotation(&mut rng);
            let trace = r[0] + r[4] + r[8];
            ((trace - 1.0) / 2.0).clamp(-1.0, 1.0).acos()
        })
        .collect();
    let pi = std::f64::consts::PI;
    let cdf = |t: f64| (t - t.sin()) / pi;
    let stat = chi_square(&angles, 0.0, pi, 20, |a, b| cdf(b) - cdf(a));
    assert!(stat < CHI2_19_999, "χ² = {stat}");
}
