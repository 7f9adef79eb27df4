//! The textbook bouncing ball as a plain hybrid system, written as a HyEQ user writes it:
//! x = (h, v), F(x) = (v, -g) on C = {h >= 0}, G(x) = (h, -e v) on D = {h <= 0, v <= 0}.
//! It bounces 20 times, each impact is compared with its closed form, and the hybrid arc is
//! written to a recording on both timelines (t and j).
//!
//! cargo run --release --example bouncing_ball [-- OUT.rrd]

use synseek::math::hybrid::test_models::TextbookBall;
use synseek::math::hybrid::{HybridArc, HybridSystem, SolverOptions, State, Termination, simulate};
use synseek::nalgebra::Vector2;

struct Ball {
    gravity: f64,
    restitution: f64,
}

impl HybridSystem<2> for Ball {
    type Discrete = ();
    fn flow_map(&self, _t: f64, x: &Vector2<f64>, _d: &()) -> Vector2<f64> {
        Vector2::new(x[1], -self.gravity)
    }
    fn jump_map(&self, _t: f64, s: &State<2, ()>) -> State<2, ()> {
        State { x: Vector2::new(s.x[0], -self.restitution * s.x[1]), d: () }
    }
    /// C = {h >= 0}.
    fn flow_guard(&self, _t: f64, s: &State<2, ()>) -> f64 {
        s.x[0]
    }
    /// D = {h <= 0, v <= 0}.
    fn jump_guard(&self, _t: f64, s: &State<2, ()>) -> f64 {
        (-s.x[0]).min(-s.x[1])
    }
}

fn main() -> anyhow::Result<()> {
    let out = std::env::args().nth(1).unwrap_or_else(|| "recordings/bouncing_ball.rrd".into());
    let (g, e, h0) = (9.81, 0.8, 1.0);
    let ball = Ball { gravity: g, restitution: e };
    let opts = SolverOptions { step: 1e-3, t_end: 10.0, j_max: 20, ..Default::default() };
    let mut arc = HybridArc::new();
    let end = simulate(&ball, State { x: Vector2::new(h0, 0.0), d: () }, &opts, &mut arc);
    anyhow::ensure!(end.termination == Termination::JumpsReached, "stopped early: {}", end.termination);

    // The closed form (t_1 = sqrt(2 h0 / g), then flights of 2 e^k v_1 / g) is the solver's test
    // model's, for the same ball.
    let closed_form = TextbookBall { gravity: g, restitution: e }.impact_times(h0, 20);
    let mut worst = 0.0f64;
    for (k, ((before, after), exact)) in arc.jumps().zip(closed_form).enumerate() {
        let err = (before.time.t - exact).abs();
        worst = worst.max(err);
        println!("impact {:2}: t = {:.12} s (closed form {exact:.12}, error {err:.1e}), rebound {:.6} m/s", k + 1, before.time.t, after.state.x[1]);
    }
    println!("20 bounces, largest impact-time error {worst:.1e} s");

    if let Some(dir) = std::path::Path::new(&out).parent() {
        std::fs::create_dir_all(dir)?;
    }
    synseek::io::record::write_arc(out.as_ref(), "bouncing_ball", &arc, &["h", "v"])?;
    println!("wrote {out} ({} rows)", arc.len());
    Ok(())
}
