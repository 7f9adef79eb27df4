//! The tests of `math::uncertainty::bounds` (src/math/uncertainty/bounds.rs), from outside the crate: they use its public API (and `synseek_core::internals`).

use synseek_core::internals::{ROUNDING, check_dwell};
use synseek_core::math::uncertainty::Schedule;
use synseek_core::math::uncertainty::*;

#[test]
fn switches_closer_than_the_dwell_time_are_refused_with_their_window() {
    let s = Schedule { times: vec![1.0, 1.4, 3.0], values: vec![vec![1], vec![-1], vec![1], vec![-1]] };
    let err = check_bounds(&s, 1.0, 0.5, 1.0, 5.0).unwrap_err();
    assert!(matches!(err, BoundViolation::DwellTime { t1, t2, .. } if t1 == 1.0 && t2 == 1.4));
    assert!(err.to_string().contains("(15a)"));
}

#[test]
fn the_one_pass_dwell_check_finds_the_worst_pair_of_the_quadratic_one() {
    let mut rng = synseek_core::math::uncertainty::Rng::new(3);
    for _ in 0..200 {
        let n = 2 + rng.below(30);
        let mut t = 0.0;
        let times: Vec<f64> = (0..n)
            .map(|_| {
                t += 0.05 + rng.uniform();
                t
            })
            .collect();
        let s = Schedule { values: vec![vec![1]; n + 1], times: times.clone() };
        let chi_1 = 0.5 + 2.0 * rng.uniform();
        let mut worst = 0.0f64;
        for a in 0..n {
            for b in a + 1..n {
                worst = worst.max((b - a) as f64 - chi_1 * (times[b] - times[a]));
            }
        }
        match check_dwell(&s, chi_1) {
            Ok(()) => assert!(worst <= ROUNDING, "missed an excess of {worst}"),
            Err(BoundViolation::DwellTime { t1, t2, switches, .. }) => {
                let excess = (switches - 1) as f64 - chi_1 * (t2 - t1);
                assert!((excess - worst).abs() < 1e-12, "{excess} vs {worst}");
            }
            Err(other) => panic!("{other}"),
        }
    }
}

#[test]
fn too_long_without_control_is_refused_with_its_window() {
    // θ = 0 on [1, 4]: 3 s with a zero entry; χ2 = 1/2, T_0 = 1 allow 0.5 * 3 + 1 = 2.5 s.
    let s = Schedule { times: vec![1.0, 4.0], values: vec![vec![1], vec![0], vec![-1]] };
    let err = check_bounds(&s, 1.0, 0.5, 1.0, 6.0).unwrap_err();
    match err {
        BoundViolation::ActivationTime { t1, t2, zero_time, .. } => {
            assert_eq!((t1, t2), (1.0, 4.0));
            assert!((zero_time - 3.0).abs() < 1e-12);
        }
        other => panic!("{other}"),
    }
    // 2 s with a zero entry is within 0.5 * 2 + 1 = 2 s: accepted.
    let ok = Schedule { times: vec![1.0, 3.0], values: vec![vec![1], vec![0], vec![-1]] };
    check_bounds(&ok, 1.0, 0.5, 1.0, 6.0).unwrap();
}
