//! The static picture every run of a scenario is drawn on (the manifold, the target, the bad point,
//! an obstacle), logged once under `/world/`. Examples describe it; the recorder draws it.

/// RGBA colour.
pub type Rgba = [u8; 4];

/// Whether the scenario is drawn in a 2D or a 3D view.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SceneDim {
    Two,
    Three,
}

/// One static element of the scene, logged at `/world/<name>`.
#[derive(Debug, Clone)]
pub enum SceneItem {
    /// A polyline (closed if the last point equals the first), e.g. the circle S1.
    Curve { name: String, points: Vec<[f32; 3]>, color: Rgba, width: f32, dashed: bool },
    /// A labelled marker, e.g. the target p* or the bad point p#.
    Marker { name: String, position: [f32; 3], color: Rgba, radius: f32, label: String },
    /// A translucent sphere centred at the origin, e.g. S2; must not hide the paths.
    Sphere { name: String, radius: f32, color: Rgba },
    /// A filled polygon in the plane (an obstacle's outline), points in order.
    Polygon { name: String, points: Vec<[f32; 3]>, color: Rgba },
}

/// The static scene of a scenario.
#[derive(Debug, Clone)]
pub struct Scene {
    pub dim: SceneDim,
    pub items: Vec<SceneItem>,
    /// Draw a rigid body (a box with body axes) at each run's attitude.
    pub rigid_body: bool,
}

/// Colour of each controller's path, the same in every view and series.
pub fn controller_color(controller: &str) -> Rgba {
    match controller {
        "hybrid" => [220, 50, 47, 255],       // red, as in the paper's figures
        "nonhybrid" => [38, 139, 210, 255],   // blue, as in the paper's figures
        "averaged" => [133, 153, 0, 255],     // green: the ideal reference
        "synergistic" => [108, 113, 196, 255], // violet: the model-based baseline
        _ => [147, 161, 161, 255],
    }
}
