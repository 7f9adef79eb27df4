//! The tests of `math::uncertainty::automaton` (src/math/uncertainty/automaton.rs), from outside the crate: they use its public API (and `synseek_core::internals`).

use synseek_core::math::uncertainty::check_bounds;
use synseek_core::math::uncertainty::*;

fn params(r: usize) -> AutomatonParams {
    AutomatonParams { chi_1: 1.0, chi_2: 0.5, t_0: 1.0, theta0: vec![1; r], switching: vec![true; r] }
}

#[test]
fn the_bounds_hold_for_a_hundred_seeds() {
    for r in [1, 3] {
        let p = params(r);
        for seed in 1..=100 {
            let s = generate(&p, 60.0, seed);
            check_bounds(&s, p.chi_1, p.chi_2, p.t_0, 60.0).unwrap_or_else(|e| panic!("seed {seed}, r = {r}: {e}"));
            assert!(s.times.len() >= 20, "a 60 s schedule switches often: {}", s.times.len());
        }
    }
}

#[test]
fn zero_entries_occur_and_fixed_directions_never_switch() {
    let mut p = params(2);
    p.switching = vec![true, false];
    let s = generate(&p, 200.0, 7);
    assert!(s.values.iter().all(|v| v[1] == 1));
    assert!(s.values.iter().any(|v| v[0] == 0), "θ_1 = 0 happens: loss of control");
    assert!(s.values.iter().any(|v| v[0] == -1), "θ_1 = -1 happens: reversed control");
    assert!(s.values.windows(2).all(|w| w[0] != w[1]), "θ⁺ ∈ E \\ {{θ}}");
}

#[test]
fn the_same_seed_gives_the_same_schedule() {
    let p = params(3);
    assert_eq!(generate(&p, 30.0, 42), generate(&p, 30.0, 42));
    assert_ne!(generate(&p, 30.0, 42), generate(&p, 30.0, 43));
}
