//! The tests of `simulation::defaults` (src/simulation/defaults.rs), from outside the crate: they use its public API (and `synseek_core::internals`).

#[test]
fn epsilon_is_one_over_the_root_of_four_pi() {
    assert_eq!(synseek_core::simulation::defaults::EPSILON, 1.0 / (4.0 * std::f64::consts::PI).sqrt());
}
