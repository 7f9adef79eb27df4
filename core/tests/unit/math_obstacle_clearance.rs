//! The tests of `math::obstacle::clearance` (src/math/obstacle/clearance.rs), from outside the crate: they use its public API (and `synseek_core::internals`).

use nalgebra::Vector2;
use synseek_core::math::obstacle::ShapeConfig;
use synseek_core::math::obstacle::*;

fn disk() -> Obstacle {
    Obstacle::new(ShapeConfig::Disk { center: [0.5, -0.25], radius: 1.0 }, 0.05)
}

/// An L: a 2 x 0.5 bar along e1 and a 0.5 x 1.5 bar up from its left end, touching it.
fn l_shape() -> Obstacle {
    Obstacle::new(
        ShapeConfig::Compound {
            parts: vec![ShapeConfig::Box { center: [0.0, 0.0], half_extents: [1.0, 0.25], rotation: 0.0 }, ShapeConfig::Box { center: [-0.75, 1.0], half_extents: [0.25, 0.75], rotation: 0.0 }],
        },
        0.05,
    )
}

#[test]
fn disk_clearance_is_the_closed_form() {
    let o = disk();
    assert!((o.center - Vector2::new(0.5, -0.25)).norm() < 1e-12 && (o.radius - 1.0).abs() < 1e-12);
    for k in 0..60 {
        let a = 0.37 * k as f64;
        let r = 1.06 + 0.05 * k as f64;
        let z = o.center + Vector2::new(a.cos(), a.sin()) * r;
        let closed = (z - o.center).norm() - 1.0 - 0.05;
        assert!((o.clearance(&z) - closed).abs() < 1e-9, "r = {r}: {} vs {closed}", o.clearance(&z));
    }
}

#[test]
fn penetration_is_detected_with_the_right_depth() {
    let o = disk();
    // Centre outside, disk overlapping: |z - z_O| - d0 - r_v < 0.
    let z = o.center + Vector2::new(1.02, 0.0);
    assert!((o.clearance(&z) - (1.02 - 1.0 - 0.05)).abs() < 1e-9);
    assert!(o.penetrates(&z) && !o.contains(&z));
    // Centre inside: the same closed form holds.
    let z = o.center + Vector2::new(0.0, 0.7);
    assert!((o.clearance(&z) - (0.7 - 1.0 - 0.05)).abs() < 1e-9);
    assert!(o.penetrates(&z) && o.contains(&z));
    assert!(!o.penetrates(&(o.center + Vector2::new(0.0, 1.2))));
}

#[test]
fn bounding_balls_contain_every_vertex() {
    let boxed = ShapeConfig::Box { center: [2.0, -1.0], half_extents: [1.5, 0.3], rotation: 0.7 };
    for config in [boxed, l_shape().config] {
        let o = Obstacle::new(config.clone(), 0.05);
        for v in config.outlines(0).iter().flatten() {
            assert!((v - o.center).norm() <= o.radius + 1e-12, "{v:?} outside the ball ({:?}, {})", o.center, o.radius);
        }
    }
    // For a box the ball is the circumscribed one: centre the box's, radius |h|.
    let o = Obstacle::new(ShapeConfig::Box { center: [2.0, -1.0], half_extents: [1.5, 0.3], rotation: 0.7 }, 0.05);
    assert!((o.center - Vector2::new(2.0, -1.0)).norm() < 1e-12);
    assert!((o.radius - (1.5f64.hypot(0.3))).abs() < 1e-12);
}

/// The clearance is 1-Lipschitz in z (a distance to the shape less r_v outside, minus r_v and
/// the deepest part's depth inside, continuous across the boundary), which the solver's skip
/// of the exact query rests on (`Sampler::clear_ball`): |c(a) - c(b)| <= |a - b| for pairs of
/// points all around, into and through each shape, up to rounding.
#[test]
fn the_clearance_is_one_lipschitz() {
    let boxed = Obstacle::new(ShapeConfig::Box { center: [2.0, -1.0], half_extents: [1.5, 0.3], rotation: 0.7 }, 0.05);
    let hexagon = Obstacle::new(
        ShapeConfig::ConvexPolygon {
            points: (0..6)
                .map(|k| {
                    let a = k as f64;
                    [a.cos(), a.sin()]
                })
                .collect(),
        },
        0.1,
    );
    let mut rng = synseek_core::math::rng::Rng::new(3);
    for o in [disk(), l_shape(), boxed, hexagon] {
        let mut worst = f64::NEG_INFINITY;
        for _ in 0..20_000 {
            let a = o.center + Vector2::new(rng.uniform() - 0.5, rng.uniform() - 0.5) * (4.0 * o.radius);
            // Both near and far partners, so that short steps (the solver's) are covered.
            let scale = if rng.uniform() < 0.5 { 1e-3 } else { o.radius };
            let b = a + Vector2::new(rng.uniform() - 0.5, rng.uniform() - 0.5) * scale;
            worst = worst.max((o.clearance(&a) - o.clearance(&b)).abs() - (a - b).norm());
        }
        assert!(worst <= 1e-12, "{:?}: |c(a) - c(b)| exceeds |a - b| by {worst}", o.config);
    }
}

#[test]
fn compound_clearance_and_penetration_near_the_inner_edge() {
    let o = l_shape();
    // Outside, above the horizontal bar: distance to its top edge y = 0.25.
    let z = Vector2::new(0.5, 0.6);
    assert!((o.clearance(&z) - (0.6 - 0.25 - 0.05)).abs() < 1e-9, "{}", o.clearance(&z));
    // In the inner corner of the L, 0.1 from both bars.
    let z = Vector2::new(-0.4, 0.35);
    assert!((o.clearance(&z) - (0.1 - 0.05)).abs() < 1e-9, "{}", o.clearance(&z));
    // Inside the horizontal bar, 0.05 below the internal edge where the bars meet: a
    // penetration at least as deep as the bar's own depth.
    let z = Vector2::new(-0.75, 0.2);
    assert!(o.contains(&z) && o.penetrates(&z));
    assert!(o.clearance(&z) <= -(0.05 + 0.05) + 1e-9, "{}", o.clearance(&z));
}
