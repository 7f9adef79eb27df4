//! The obstacle's true shape as the scenario file describes it (`[obstacle]`, `shape = "disk" |
//! "box" | "convex_polygon" | "compound"`), its checks, and its conversion to a parry shape placed
//! in the plane. The paper only tries a disk (Sections 4.2, 4.5); any of these is bounded, which is
//! all the construction of eq. (24) needs.

use nalgebra::Vector2;
use parry2d_f64::math::Pose;
use parry2d_f64::shape::{ConvexPolygon, SharedShape};
use serde::{Deserialize, Serialize};

use super::convert::{from_parry, pose, to_parry};

/// One obstacle shape, placed in the plane by its own fields.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "shape", rename_all = "snake_case", deny_unknown_fields)]
pub enum ShapeConfig {
    /// The disk {z : |z - center| <= radius} (the paper's obstacle).
    Disk {
        /// Its centre.
        center: [f64; 2],
        /// Its radius (> 0).
        radius: f64,
    },
    /// A rectangle with half extents (h_1, h_2) along its own axes, turned counter-clockwise by
    /// `rotation` radians about its centre.
    Box {
        /// Its centre.
        center: [f64; 2],
        /// (h_1, h_2), both > 0.
        half_extents: [f64; 2],
        /// Radians, counter-clockwise (default 0).
        #[serde(default)]
        rotation: f64,
    },
    /// The convex polygon with these vertices (at least 3, in any order, none inside the others'
    /// hull).
    ConvexPolygon {
        /// The vertices.
        points: Vec<[f64; 2]>,
    },
    /// The union of the parts (disks, boxes, convex polygons; not compounds), e.g. an L shape.
    Compound {
        /// The parts.
        parts: Vec<ShapeConfig>,
    },
}

/// A refused shape: the field (relative to the `[obstacle]` table) and why.
#[derive(Debug, Clone, PartialEq)]
pub struct ShapeError {
    /// The field refused (e.g. `radius`, `parts[1].points`).
    pub field: String,
    /// Why, and what is allowed.
    pub message: String,
}

fn refuse(field: impl Into<String>, message: impl Into<String>) -> Result<(), ShapeError> {
    Err(ShapeError { field: field.into(), message: message.into() })
}

fn finite(field: &str, v: &[f64]) -> Result<(), ShapeError> {
    match v.iter().position(|x| !x.is_finite()) {
        Some(i) => refuse(format!("{field}[{i}]"), format!("must be a finite number, got {}", v[i])),
        None => Ok(()),
    }
}

/// Points `v` at least this far apart (relative to the shape's size) count as distinct vertices.
const VERTEX_TOLERANCE: f64 = 1e-9;

impl ShapeConfig {
    /// Refuses degenerate shapes: non-positive radius or half extents, fewer than 3 polygon points
    /// or points that are not the vertices of a convex polygon, an empty compound, a nested one.
    pub fn validate(&self) -> Result<(), ShapeError> {
        self.validate_at("")
    }

    fn validate_at(&self, at: &str) -> Result<(), ShapeError> {
        let f = |name: &str| format!("{at}{name}");
        match self {
            ShapeConfig::Disk { center, radius } => {
                finite(&f("center"), center)?;
                if !(radius.is_finite() && *radius > 0.0) {
                    return refuse(f("radius"), format!("must be a finite number > 0, got {radius}"));
                }
            }
            ShapeConfig::Box { center, half_extents, rotation } => {
                finite(&f("center"), center)?;
                finite(&f("rotation"), &[*rotation])?;
                for (i, h) in half_extents.iter().enumerate() {
                    if !(h.is_finite() && *h > 0.0) {
                        return refuse(format!("{}[{i}]", f("half_extents")), format!("must be a finite number > 0, got {h}"));
                    }
                }
            }
            ShapeConfig::ConvexPolygon { points } => {
                if points.len() < 3 {
                    return refuse(f("points"), format!("a convex polygon needs at least 3 points, got {}", points.len()));
                }
                for (k, p) in points.iter().enumerate() {
                    finite(&format!("{}[{k}]", f("points")), p)?;
                }
                let Some(hull) = ConvexPolygon::from_convex_hull(&points.iter().map(|p| to_parry(&Vector2::from(*p))).collect::<Vec<_>>()) else {
                    return refuse(f("points"), "the points span no area (all on one line)");
                };
                let size = points.iter().map(|p| p[0].abs().max(p[1].abs())).fold(1.0, f64::max);
                for (k, p) in points.iter().enumerate() {
                    let on_hull = hull.points().iter().any(|v| (from_parry(*v) - Vector2::from(*p)).norm() <= VERTEX_TOLERANCE * size);
                    if !on_hull {
                        return refuse(
                            format!("{}[{k}]", f("points")),
                            format!("{p:?} is not a vertex of the convex hull of the points: give the vertices of a convex polygon (for a non-convex obstacle use shape = \"compound\")"),
                        );
                    }
                }
                if hull.points().len() < points.len() {
                    return refuse(f("points"), "two points coincide: give each vertex once");
                }
            }
            ShapeConfig::Compound { parts } => {
                if !at.is_empty() {
                    return refuse(format!("{at}shape"), "a compound's parts must be disks, boxes or convex polygons, not compounds");
                }
                if parts.is_empty() {
                    return refuse(f("parts"), "a compound needs at least one part");
                }
                for (k, part) in parts.iter().enumerate() {
                    part.validate_at(&format!("{}[{k}].", f("parts")))?;
                }
            }
        }
        Ok(())
    }

    /// The parry shape and its placement in the plane (call [`ShapeConfig::validate`] first:
    /// parry panics on an empty or nested compound).
    pub fn to_parry(&self) -> (Pose, SharedShape) {
        match self {
            ShapeConfig::Disk { center, radius } => (pose(&Vector2::from(*center), 0.0), SharedShape::ball(*radius)),
            ShapeConfig::Box { center, half_extents, rotation } => (pose(&Vector2::from(*center), *rotation), SharedShape::cuboid(half_extents[0], half_extents[1])),
            ShapeConfig::ConvexPolygon { points } => {
                let pts: Vec<_> = points.iter().map(|p| to_parry(&Vector2::from(*p))).collect();
                (Pose::IDENTITY, SharedShape::convex_hull(&pts).expect("validated: the points span an area"))
            }
            ShapeConfig::Compound { parts } => (Pose::IDENTITY, SharedShape::compound(parts.iter().map(ShapeConfig::to_parry).collect())),
        }
    }

    /// The true outline, one closed polygon (vertices in counter-clockwise order, not repeated) per
    /// part; a disk as a regular polygon with `disk_vertices` vertices.
    pub fn outlines(&self, disk_vertices: usize) -> Vec<Vec<Vector2<f64>>> {
        match self {
            ShapeConfig::Disk { center, radius } => {
                let c = Vector2::from(*center);
                let n = disk_vertices.max(3);
                vec![
                    (0..n)
                        .map(|k| {
                            let a = std::f64::consts::TAU * k as f64 / n as f64;
                            c + Vector2::new(a.cos(), a.sin()) * *radius
                        })
                        .collect(),
                ]
            }
            ShapeConfig::Box { center, half_extents, rotation } => {
                let m = pose(&Vector2::from(*center), *rotation);
                let [hx, hy] = *half_extents;
                vec![[(-hx, -hy), (hx, -hy), (hx, hy), (-hx, hy)].iter().map(|&(x, y)| from_parry(m.transform_point(to_parry(&Vector2::new(x, y))))).collect()]
            }
            ShapeConfig::ConvexPolygon { .. } => {
                let (_, shape) = self.to_parry();
                let hull = shape.as_convex_polygon().expect("a convex polygon");
                vec![hull.points().iter().map(|v| from_parry(*v)).collect()]
            }
            ShapeConfig::Compound { parts } => parts.iter().flat_map(|p| p.outlines(disk_vertices)).collect(),
        }
    }
}
