//! The tests of `math::level_sets` (src/math/level_sets.rs), from outside the crate: they use its public API (and `synseek_core::internals`).

use synseek_core::math::level_sets::*;

/// f = x² + y²: the level c is the circle of radius √c; every segment's ends lie on it up to the
/// interpolation's error (second order in the spacing), and the segments add up to its length.
#[test]
fn the_level_sets_of_a_paraboloid_are_its_circles() {
    let n = 81;
    let grid = Grid::sample((-2.0, 2.0), (-2.0, 2.0), n, |xs, ys| ys.iter().flat_map(|y| xs.iter().map(move |x| x * x + y * y)).collect());
    let h = 4.0 / (n - 1) as f64;
    for r in [0.5_f64, 1.0, 1.7] {
        let segments = grid.level_set(r * r);
        let mut length = 0.0;
        for [a, b] in &segments {
            for p in [a, b] {
                assert!(((p.0 * p.0 + p.1 * p.1).sqrt() - r).abs() < h * h, "r = {r}: {p:?}");
            }
            length += ((a.0 - b.0).powi(2) + (a.1 - b.1).powi(2)).sqrt();
        }
        let circumference = 2.0 * std::f64::consts::PI * r;
        assert!((length - circumference).abs() < 0.01 * circumference, "r = {r}: length {length} vs {circumference}");
    }
    assert!(grid.level_set(100.0).is_empty(), "a level above every value has no set");
    // Each circle is one closed polyline.
    let lines = polylines(&grid.level_set(1.0));
    assert_eq!(lines.len(), 1, "{} pieces", lines.len());
    let (first, last) = (lines[0][0], *lines[0].last().unwrap());
    assert!((first.0 - last.0).abs() < 1e-12 && (first.1 - last.1).abs() < 1e-12, "closed");
}

#[test]
fn cells_without_values_are_left_out_and_levels_lie_inside_the_range() {
    let grid = Grid::sample((-1.0, 1.0), (-1.0, 1.0), 21, |xs, ys| ys.iter().flat_map(|y| xs.iter().map(move |x| if x * x + y * y < 0.25 { f64::NAN } else { *x })).collect());
    for [a, b] in grid.level_set(0.0) {
        for p in [a, b] {
            assert!(p.0.abs() < 1e-12 && p.1.abs() >= 0.5 - 0.1, "{p:?} is on x = 0 outside the hole");
        }
    }
    let levels = grid.levels(4, 1.0);
    assert_eq!(levels.len(), 4);
    assert!(levels.iter().all(|l| *l > -1.0 && *l < 1.0));
}
