//! Level sets {x : f(x) = c} of a function of the plane sampled on a grid, by marching squares:
//! in every cell the level crosses the edges whose ends lie on either side of c, at the point
//! found by linear interpolation along the edge. The figures draw the level sets of V_q of the
//! planar examples with it (the paper's Figs. 2 and 5).

/// A function sampled on the grid `xs` × `ys`: `values[k * xs.len() + i]` = `f(xs[i], ys[k])`; NaN
/// where it has no value (inside an obstacle), and cells touching a NaN are left out.
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    /// The abscissae, increasing.
    pub xs: Vec<f64>,
    /// The ordinates, increasing.
    pub ys: Vec<f64>,
    /// The samples, row by row.
    pub values: Vec<f64>,
}

/// A piece of a level set: a segment from one cell edge to another.
pub type Segment = [(f64, f64); 2];

impl Grid {
    /// `n` × `n` points evenly over [x0, x1] × [y0, y1], with `f` at each.
    pub fn sample(x: (f64, f64), y: (f64, f64), n: usize, f: impl Fn(&[f64], &[f64]) -> Vec<f64>) -> Grid {
        let axis = |(a, b): (f64, f64)| (0..n).map(|k| a + (b - a) * k as f64 / (n - 1) as f64).collect::<Vec<_>>();
        let (xs, ys) = (axis(x), axis(y));
        let values = f(&xs, &ys);
        Grid { xs, ys, values }
    }

    fn at(&self, i: usize, k: usize) -> f64 {
        self.values[k * self.xs.len() + i]
    }

    /// The segments of the level set f = `level`.
    pub fn level_set(&self, level: f64) -> Vec<Segment> {
        let mut segments = Vec::new();
        for k in 0..self.ys.len().saturating_sub(1) {
            for i in 0..self.xs.len().saturating_sub(1) {
                // The cell's corners, counter-clockwise from the lower left.
                let corners = [(i, k), (i + 1, k), (i + 1, k + 1), (i, k + 1)];
                let f: Vec<f64> = corners.iter().map(|&(a, b)| self.at(a, b)).collect();
                if f.iter().any(|v| !v.is_finite()) {
                    continue;
                }
                // Where the level crosses each edge (corner c to corner c + 1).
                let crossings: Vec<(f64, f64)> = (0..4)
                    .filter_map(|c| {
                        let (d, e) = (c, (c + 1) % 4);
                        let (fa, fb) = (f[d] - level, f[e] - level);
                        if (fa < 0.0) == (fb < 0.0) {
                            return None;
                        }
                        let s = fa / (fa - fb);
                        let (pa, pb) = (self.point(corners[d]), self.point(corners[e]));
                        Some((pa.0 + s * (pb.0 - pa.0), pa.1 + s * (pb.1 - pa.1)))
                    })
                    .collect();
                match crossings.len() {
                    2 => segments.push([crossings[0], crossings[1]]),
                    4 => {
                        // A saddle: the cell's mean decides which corners the level separates.
                        let mean = f.iter().sum::<f64>() / 4.0;
                        if (mean < level) == (f[0] < level) {
                            segments.push([crossings[0], crossings[3]]);
                            segments.push([crossings[1], crossings[2]]);
                        } else {
                            segments.push([crossings[0], crossings[1]]);
                            segments.push([crossings[2], crossings[3]]);
                        }
                    }
                    _ => {}
                }
            }
        }
        // A grid point exactly on the level gives segments of no length; nothing to draw.
        let tiny = 1e-12 * self.xs.iter().chain(&self.ys).fold(1.0_f64, |m, v| m.max(v.abs()));
        segments.retain(|[a, b]| (a.0 - b.0).abs() + (a.1 - b.1).abs() > tiny);
        segments
    }

    fn point(&self, (i, k): (usize, usize)) -> (f64, f64) {
        (self.xs[i], self.ys[k])
    }

    /// `count` levels evenly between the grid's smallest value and its `upper` quantile (V grows
    /// fast far away; the quantile keeps the levels where the paths are).
    pub fn levels(&self, count: usize, upper: f64) -> Vec<f64> {
        let mut v: Vec<f64> = self.values.iter().copied().filter(|v| v.is_finite()).collect();
        if v.is_empty() || count == 0 {
            return Vec::new();
        }
        v.sort_by(f64::total_cmp);
        let lo = v[0];
        let hi = v[((v.len() - 1) as f64 * upper.clamp(0.0, 1.0)) as usize];
        (1..=count).map(|k| lo + (hi - lo) * k as f64 / (count + 1) as f64).collect()
    }
}

/// Joins segments that share ends into polylines (a dashed line needs the whole curve; a cell's
/// segment alone is shorter than a dash). Ends match to 1e-9 of the grid's scale.
pub fn polylines(segments: &[Segment]) -> Vec<Vec<(f64, f64)>> {
    use std::collections::HashMap;
    let scale = segments.iter().flat_map(|s| s.iter()).fold(1e-300_f64, |m, p| m.max(p.0.abs()).max(p.1.abs()));
    let key = |p: &(f64, f64)| ((p.0 / scale * 1e9).round() as i64, (p.1 / scale * 1e9).round() as i64);
    let mut at: HashMap<(i64, i64), Vec<usize>> = HashMap::new();
    for (k, s) in segments.iter().enumerate() {
        for p in s {
            at.entry(key(p)).or_default().push(k);
        }
    }
    let mut used = vec![false; segments.len()];
    let mut lines = Vec::new();
    for start in 0..segments.len() {
        if used[start] {
            continue;
        }
        used[start] = true;
        let mut line = std::collections::VecDeque::from(vec![segments[start][0], segments[start][1]]);
        // Grow at the back, then at the front.
        for back in [true, false] {
            loop {
                let end = if back { *line.back().expect("two points") } else { *line.front().expect("two points") };
                let next = at.get(&key(&end)).and_then(|ks| ks.iter().copied().find(|k| !used[*k]));
                let Some(k) = next else { break };
                used[k] = true;
                let [a, b] = segments[k];
                let other = if key(&a) == key(&end) { b } else { a };
                if back { line.push_back(other) } else { line.push_front(other) }
            }
        }
        lines.push(line.into_iter().collect());
    }
    lines
}
