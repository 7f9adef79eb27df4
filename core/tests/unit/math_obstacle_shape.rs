//! The tests of `math::obstacle::shape` (src/math/obstacle/shape.rs), from outside the crate: they use its public API (and `synseek_core::internals`).

use nalgebra::Vector2;
use synseek_core::math::obstacle::*;

fn parse(text: &str) -> Result<ShapeConfig, toml::de::Error> {
    toml::from_str(text)
}

#[test]
fn the_scenario_syntax_parses_and_refuses_unknown_keys() {
    let b = parse("shape = \"box\"\ncenter = [1.0, 2.0]\nhalf_extents = [0.5, 0.25]").unwrap();
    assert_eq!(b, ShapeConfig::Box { center: [1.0, 2.0], half_extents: [0.5, 0.25], rotation: 0.0 });
    let c = parse("shape = \"compound\"\n[[parts]]\nshape = \"disk\"\ncenter = [0.0, 0.0]\nradius = 1.0").unwrap();
    assert!(matches!(c, ShapeConfig::Compound { ref parts } if parts.len() == 1));
    assert!(parse("shape = \"disk\"\ncenter = [0.0, 0.0]\nradius = 1.0\nradiu = 2.0").is_err());
    assert!(parse("shape = \"triangle\"\npoints = []").is_err());
}

#[test]
fn degenerate_shapes_are_refused_with_their_field() {
    let field = |s: ShapeConfig| s.validate().unwrap_err().field;
    assert_eq!(field(ShapeConfig::Disk { center: [0.0, 0.0], radius: 0.0 }), "radius");
    assert_eq!(field(ShapeConfig::Box { center: [0.0, 0.0], half_extents: [1.0, -1.0], rotation: 0.0 }), "half_extents[1]");
    assert_eq!(field(ShapeConfig::ConvexPolygon { points: vec![[0.0, 0.0], [1.0, 0.0]] }), "points");
    assert_eq!(field(ShapeConfig::ConvexPolygon { points: vec![[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]] }), "points");
    // A non-convex quadrilateral: (0.2, 0.2) lies inside the triangle of the others.
    assert_eq!(field(ShapeConfig::ConvexPolygon { points: vec![[0.0, 0.0], [1.0, 0.0], [0.2, 0.2], [0.0, 1.0]] }), "points[2]");
    assert_eq!(field(ShapeConfig::Compound { parts: vec![] }), "parts");
    let nested = ShapeConfig::Compound { parts: vec![ShapeConfig::Compound { parts: vec![] }] };
    assert_eq!(field(nested), "parts[0].shape");
    let bad_part = ShapeConfig::Compound { parts: vec![ShapeConfig::Disk { center: [0.0, f64::NAN], radius: 1.0 }] };
    assert_eq!(field(bad_part), "parts[0].center[1]");
}

#[test]
fn a_rotated_box_outline_has_the_rotated_corners() {
    let b = ShapeConfig::Box { center: [1.0, 0.0], half_extents: [2.0, 1.0], rotation: std::f64::consts::FRAC_PI_2 };
    let o = &b.outlines(0)[0];
    // A quarter turn maps the corner (2, 1) to (-1, 2), then shifted by the centre.
    assert!(o.iter().any(|v| (v - Vector2::new(0.0, 2.0)).norm() < 1e-12), "{o:?}");
    assert_eq!(o.len(), 4);
}
