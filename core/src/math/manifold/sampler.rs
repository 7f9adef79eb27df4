//! Initial states drawn uniformly for Monte Carlo studies: the Haar (uniform) measure on S1, S2
//! and SO(3), in the form a scenario file takes (`p0`, row-major for SO(3)).

use nalgebra::{Quaternion, UnitQuaternion};

use crate::math::rng::Rng;

/// A uniform point of S^{n-1} (a normalised Gaussian vector; uniform by rotation invariance).
pub fn sphere(rng: &mut Rng, n: usize) -> Vec<f64> {
    loop {
        let v: Vec<f64> = (0..n).map(|_| rng.normal()).collect();
        let norm = v.iter().map(|x| x * x).sum::<f64>().sqrt();
        if norm > 1e-9 {
            return v.iter().map(|x| x / norm).collect();
        }
    }
}

/// A Haar-uniform rotation (a uniform unit quaternion: a uniform point of S3), as 9 numbers row
/// by row.
pub fn rotation(rng: &mut Rng) -> Vec<f64> {
    let q = sphere(rng, 4);
    let r = UnitQuaternion::from_quaternion(Quaternion::new(q[0], q[1], q[2], q[3])).to_rotation_matrix();
    let m = r.matrix();
    (0..3).flat_map(|i| (0..3).map(move |j| m[(i, j)])).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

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
}
