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
