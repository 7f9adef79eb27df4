//! The static picture every run of a scenario is drawn on (the manifold, the target, the bad point,
//! an obstacle), logged once under `/world/`. Examples describe it; the recorder draws it.

/// RGBA colour.
pub type Rgba = [u8; 4];

/// Whether the scenario is drawn in a 2D or a 3D view.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SceneDim {
    /// A 2D view (S1, the plane).
    Two,
    /// A 3D view (S2, SO(3)).
    Three,
}

/// One static element of the scene, logged at `/world/<name>`.
#[derive(Debug, Clone)]
pub enum SceneItem {
    /// A polyline (closed if the last point equals the first), e.g. the circle S1.
    Curve {
        /// The leaf under `/world/`.
        name: String,
        /// Its vertices.
        points: Vec<[f32; 3]>,
        /// Its colour.
        color: Rgba,
        /// Its width in scene units.
        width: f32,
        /// Drawn in dashes (e.g. the bounding ball, which is not a physical object).
        dashed: bool,
    },
    /// A labelled marker, e.g. the target p* or the bad point p#.
    Marker {
        /// The leaf under `/world/`.
        name: String,
        /// Where.
        position: [f32; 3],
        /// Its colour.
        color: Rgba,
        /// Its radius in scene units.
        radius: f32,
        /// The text shown beside it.
        label: String,
    },
    /// A translucent sphere centred at the origin, e.g. S2; must not hide the paths.
    Sphere {
        /// The leaf under `/world/`.
        name: String,
        /// Its radius.
        radius: f32,
        /// Its colour (translucent).
        color: Rgba,
    },
    /// A filled polygon in the plane (an obstacle's outline), points in order.
    Polygon {
        /// The leaf under `/world/`.
        name: String,
        /// Its vertices, in order.
        points: Vec<[f32; 3]>,
        /// Its fill colour.
        color: Rgba,
    },
}

/// How a figure (the report's SVG) projects the displayed points onto the page.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Projection {
    /// The plane (x, y), in a window around the scene's extent: S1, the vehicles' plane.
    Plane,
    /// The unit sphere seen orthographically along the y-axis, (x, z): S2, and SO(3)'s body
    /// z-axis; the target (0, 0, 1) at the top of the disk, the bad point at the bottom.
    SphereSide,
}

/// How the paper draws an example (Section 4): the report's figure "as in the paper" and the
/// recordings' tab of that name are laid out so.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PaperLayout {
    /// Fig. 1: the runs on the cylinder S1 × [0, T], time upwards.
    Cylinder,
    /// Figs. 2 and 5: both paths in the plane over the level sets of V_q.
    Plane,
    /// Fig. 3: both trajectories on one sphere.
    Sphere,
    /// Fig. 4: one sphere per column of R.
    Columns,
}

impl PaperLayout {
    /// The layout of an example as it draws itself: a rigid body in Fig. 4's columns, else by
    /// its projection (a sphere's side as Fig. 3, the plane as Figs. 2 and 5). The default of
    /// [`crate::example::StudyExample::paper_layout`].
    pub fn of(projection: Projection, rigid_body: bool) -> PaperLayout {
        match (rigid_body, projection) {
            (true, _) => PaperLayout::Columns,
            (false, Projection::SphereSide) => PaperLayout::Sphere,
            (false, Projection::Plane) => PaperLayout::Plane,
        }
    }
}

/// What the recordings' "as in the paper" tab shows beyond the runs themselves.
#[derive(Debug, Clone, PartialEq)]
pub struct PaperView {
    /// Its layout.
    pub layout: PaperLayout,
    /// The level sets of V_{q(0)} in the plane (for `Plane`, where the example has planar states),
    /// as polylines.
    pub level_sets: Vec<Vec<[f32; 3]>>,
    /// p(0) and p* in the state's coordinates (the columns of R for `Columns`; the target's line for `Cylinder`).
    pub initial: Vec<f64>,
    /// p*.
    pub target: Vec<f64>,
    /// p* as displayed.
    pub target_shown: [f32; 3],
    /// The example's space as its registration names it (`Built::new`'s manifold, e.g. "S2"),
    /// the title of the `Sphere` layout's view.
    pub space: String,
}

/// The two runs the paper draws in an example's figure, and in its colours: the hybrid law red,
/// and its baseline blue: the model-based synergistic feedback where the runs have it (Fig. 2),
/// else the non-hybrid law.
pub fn paper_pair(controllers: &[&str]) -> Vec<(String, Rgba)> {
    let has = |c: &str| controllers.contains(&c);
    let baseline = if has("synergistic") {
        Some("synergistic")
    } else if has("nonhybrid") {
        Some("nonhybrid")
    } else {
        None
    };
    has("hybrid").then(|| ("hybrid".to_string(), PAPER_RED)).into_iter().chain(baseline.map(|b| (b.to_string(), PAPER_BLUE))).collect()
}

/// A unit sphere's 5 latitudes and 6 meridians (z up), as polylines: the wireframe of Figs. 3 and 4.
pub fn sphere_wireframe() -> Vec<Vec<[f32; 3]>> {
    let tau = std::f32::consts::TAU;
    let mut lines: Vec<Vec<[f32; 3]>> = (1..6)
        .map(|k| {
            let z = -1.0 + 2.0 * k as f32 / 6.0;
            let r = (1.0 - z * z).sqrt();
            (0..=72).map(|i| [r * (tau * i as f32 / 72.0).cos(), r * (tau * i as f32 / 72.0).sin(), z]).collect()
        })
        .collect();
    lines.extend((0..6).map(|k| {
        let a = tau * k as f32 / 12.0;
        (0..=72)
            .map(|i| {
                let b = tau * i as f32 / 72.0;
                [b.cos() * a.cos(), b.cos() * a.sin(), b.sin()]
            })
            .collect()
    }));
    lines
}

/// The cylinder S1 × [0, `height`] of Fig. 1 (z up): 5 rings, and 8 rulings.
pub fn cylinder_wireframe(height: f32) -> (Vec<Vec<[f32; 3]>>, Vec<Vec<[f32; 3]>>) {
    let tau = std::f32::consts::TAU;
    let ring = |h: f32| (0..=72).map(|k| [(tau * k as f32 / 72.0).cos(), (tau * k as f32 / 72.0).sin(), h]).collect::<Vec<_>>();
    let rings = (0..=4).map(|k| ring(height * k as f32 / 4.0)).collect();
    let rulings = (0..8)
        .map(|k| {
            let a = tau * k as f32 / 8.0;
            vec![[a.cos(), a.sin(), 0.0], [a.cos(), a.sin(), height]]
        })
        .collect();
    (rings, rulings)
}

/// The paper's red (its hybrid law).
pub const PAPER_RED: Rgba = [220, 50, 47, 255];
/// The paper's blue (the law it compares with).
pub const PAPER_BLUE: Rgba = [38, 139, 210, 255];

/// The static scene of a scenario.
#[derive(Debug, Clone)]
pub struct Scene {
    /// Whether the scene is drawn in 2D or 3D.
    pub dim: SceneDim,
    /// The static elements.
    pub items: Vec<SceneItem>,
    /// Draw a rigid body (a box with body axes) at each run's attitude.
    pub rigid_body: bool,
}

impl Scene {
    /// The points its items are drawn through (curves' and polygons' vertices, markers), for the
    /// extent of a view.
    pub fn points(&self) -> impl Iterator<Item = [f32; 3]> + '_ {
        self.items.iter().flat_map(|item| match item {
            SceneItem::Curve { points, .. } | SceneItem::Polygon { points, .. } => points.clone(),
            SceneItem::Marker { position, .. } => vec![*position],
            SceneItem::Sphere { .. } => Vec::new(),
        })
    }
}

/// The square (x0, x1, y0, y1) around the finite ones of `points` in the plane, `margin` times
/// their extent wide, and at least `2 min_half`.
pub fn square_window(points: impl Iterator<Item = [f32; 3]>, margin: f64, min_half: f64) -> (f64, f64, f64, f64) {
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for p in points.filter(|p| p[0].is_finite() && p[1].is_finite()) {
        (x0, x1, y0, y1) = (x0.min(p[0] as f64), x1.max(p[0] as f64), y0.min(p[1] as f64), y1.max(p[1] as f64));
    }
    let (cx, cy) = ((x0 + x1) / 2.0, (y0 + y1) / 2.0);
    let half = ((x1 - x0).max(y1 - y0) / 2.0 * margin).max(min_half);
    (cx - half, cx + half, cy - half, cy + half)
}

/// Colour of each controller's path, the same in every view and series.
pub fn controller_color(controller: &str) -> Rgba {
    match controller {
        "hybrid" => PAPER_RED,
        "nonhybrid" => PAPER_BLUE,
        "averaged" => [133, 153, 0, 255],      // green: the ideal reference
        "synergistic" => [108, 113, 196, 255], // violet: the model-based baseline
        "fixed-mode" => [211, 54, 130, 255],   // magenta: the ablation of the q-logic
        _ => [147, 161, 161, 255],
    }
}
