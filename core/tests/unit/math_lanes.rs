//! The tests of `math::lanes` (src/math/lanes/mod.rs), from outside the crate: they use its public API (and `synseek_core::internals`).

use synseek_core::math::lanes::*;

/// Each lane is the scalar operation on that lane's values, bit for bit (NaN and signed zeros
/// included).
#[test]
fn every_lane_is_the_scalar_operation() {
    let xs = [1.5, -0.0, 0.0, f64::NAN, 1e300, -3.25, 7e-310, f64::INFINITY];
    let ys = [0.1, 0.0, -0.0, 2.0, 1e10, -0.0, 3.0, 1.0];
    let (a, b) = (Lanes(xs), Lanes(ys));
    let same = |l: Lanes<8>, f: &dyn Fn(f64, f64) -> f64| (0..8).all(|i| l.0[i].to_bits() == f(xs[i], ys[i]).to_bits());
    assert!(same(a + b, &|x, y| x + y));
    assert!(same(a - b, &|x, y| x - y));
    assert!(same(a * b, &|x, y| x * y));
    assert!(same(a / b, &|x, y| x / y));
    assert!(same(-a, &|x, _| -x));
    assert!(same(a.sqrt(), &|x, _| x.sqrt()));
    assert!(same(a.abs(), &|x, _| x.abs()));
    assert!(same(a.min(b), &|x, y| x.min(y)));
    assert!(same(a.max(b), &|x, y| x.max(y)));
    let n = Lanes([-1022.0, -1.0, 0.0, 1.0, 52.0, 1023.0, -537.0, 512.0]);
    for l in 0..8 {
        assert_eq!(n.pow2i().0[l], 2f64.powi(n.0[l] as i32), "2^{}", n.0[l]);
    }
    assert!(same(Lanes::select(a.lt(b), a, b), &|x, y| if x < y { x } else { y }));
}

/// `floor` is `f64::floor` on both sides of integers, at the ends of its fast range and beyond.
#[test]
fn floor_is_the_libm_floor() {
    let big = 4_503_599_627_370_496.0f64;
    for v in [0.0, 0.5, 1.0, 1.0 - f64::EPSILON / 2.0, 2.5, 3.5, 1e9 + 0.5, big - 1.0, big - 0.5, big, big * 2.0 + 2.0, -0.5, -3.0, f64::NAN] {
        for x in [v, v + 1e-9, (v * 7.0).max(0.0)] {
            assert_eq!(floor(x).to_bits(), x.floor().to_bits(), "floor({x})");
        }
    }
}

/// `dot` is nalgebra's dot product and squared norm, bit for bit, on vectors whose order of
/// summation matters (1 + 1e-16 + ... rounds differently in another order).
#[test]
fn dot_sums_as_nalgebra_does() {
    use nalgebra::{Vector2, Vector3};
    let (a, b) = ([1.0, 1e-16, -1e-16, 3e-17], [1.0, 1.0, 1.0, 1.0]);
    assert_eq!(dot(&[a[0], a[1]], &[b[0], b[1]]), Vector2::new(a[0], a[1]).dot(&Vector2::new(b[0], b[1])));
    assert_eq!(dot(&[a[0], a[1], a[2]], &[b[0], b[1], b[2]]), Vector3::new(a[0], a[1], a[2]).dot(&Vector3::new(1.0, 1.0, 1.0)));
    let v = Vector3::new(0.3, 1e-9, 0.7);
    assert_eq!(dot(&[0.3, 1e-9, 0.7], &[0.3, 1e-9, 0.7]), v.norm_squared());
}
