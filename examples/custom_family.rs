//! A synergistic family of one's own on the circle S1, checked and then used by the crate's
//! controller: W(p) = 1 - <p*, p> tilted both ways, V_q(p) = W(p) (1 + k_q <p*⊥, p>) with
//! k_1 = k, k_2 = -k and p*⊥ = p* turned by a quarter. For 0 < k < 1 each V_q is positive
//! definite with respect to p* (item 1 of Definition 6); neither V_q is critical at W's maximum
//! -p*, and each V_q's own maximum lies where the other is lower, so the q-logic can leave it.
//! `synergy::verify` finds Δ* (item 4); for k = 0.9 it finds critical points with μ = 0 (local
//! extrema where the other mode is no better), which is no synergistic family at all.
//!
//! The plant is the circle's of Section 4.1, p' = θ u S p, with θ ∈ {-1, 0, 1} unknown and
//! switching; the run starts at -p* with the adversarial pull there.
//!
//! cargo run --release --example custom_family [-- OUT.rrd]

use std::f64::consts::PI;

use synseek::example::scene::{Scene, SceneDim, SceneItem};
use synseek::example::{CirclePlant, Example};
use synseek::io::record::{RecordOptions, write_recording};
use synseek::math::controller::Law;
use synseek::math::manifold::UnitSphere;
use synseek::math::synergy::{PotentialFamily, verify};
use synseek::nalgebra::{RealField, SVector, Vector2};
use synseek::simulation::{RunSettings, run};

/// {V_1, V_2}: W tilted by ±k along p*⊥.
#[derive(Clone, Copy)]
struct Tilted {
    target: Vector2<f64>,
    k: f64,
    /// Δ* as found by `verify` (the upper end of the δ range).
    gap: f64,
}

impl Tilted {
    /// The family with Δ* found from 90 starts around the circle.
    fn new(target: Vector2<f64>, k: f64) -> (Self, verify::SynergyGap<2>) {
        let mut f = Tilted { target, k, gap: 0.0 };
        let starts: Vec<Vector2<f64>> = (0..90)
            .map(|i| {
                let a = 0.01 + 2.0 * PI * i as f64 / 90.0;
                Vector2::new(a.cos(), a.sin())
            })
            .collect();
        let gap = verify::synergy_gap_on(&f, &UnitSphere, &target, &starts);
        f.gap = gap.delta_star;
        (f, gap)
    }
}

impl PotentialFamily<2> for Tilted {
    fn v_q<T: RealField + Copy>(&self, p: &SVector<T, 2>, q: usize) -> T {
        let k: T = synseek::math::synergy::c(if q == 1 { self.k } else { -self.k });
        let (t0, t1): (T, T) = (synseek::math::synergy::c(self.target[0]), synseek::math::synergy::c(self.target[1]));
        // p*⊥ = (-p*_2, p*_1).
        self.w(p) * (T::one() + k * (p[1] * t0 - p[0] * t1))
    }
    fn w<T: RealField + Copy>(&self, p: &SVector<T, 2>) -> T {
        let (t0, t1): (T, T) = (synseek::math::synergy::c(self.target[0]), synseek::math::synergy::c(self.target[1]));
        T::one() - (t0 * p[0] + t1 * p[1])
    }
    fn delta_range(&self) -> (f64, f64) {
        (0.0, self.gap)
    }
}

struct TiltedCircle {
    family: Tilted,
}

impl Example<2> for TiltedCircle {
    type Plant = CirclePlant;
    type Family = Tilted;
    fn plant(&self) -> &CirclePlant {
        &CirclePlant
    }
    fn family(&self) -> &Tilted {
        &self.family
    }
    fn initial(&self) -> SVector<f64, 2> {
        -self.family.target
    }
    fn target(&self) -> SVector<f64, 2> {
        self.family.target
    }
    fn bad_point(&self) -> SVector<f64, 2> {
        -self.family.target
    }
    fn display(&self, p: &SVector<f64, 2>) -> [f32; 3] {
        [p[0] as f32, p[1] as f32, 0.0]
    }
    fn scene(&self) -> Scene {
        let circle = (0..=256)
            .map(|k| {
                let a = 2.0 * PI * k as f64 / 256.0;
                [a.cos() as f32, a.sin() as f32, 0.0]
            })
            .collect();
        let (t, b) = (self.display(&self.target()), self.display(&self.bad_point()));
        Scene {
            dim: SceneDim::Two,
            items: vec![
                SceneItem::Curve { name: "S1".into(), points: circle, color: [140, 140, 140, 255], width: 0.01, dashed: false },
                SceneItem::Marker { name: "target".into(), position: t, color: [255, 200, 0, 255], radius: 0.05, label: "p* (target)".into() },
                SceneItem::Marker { name: "bad_point".into(), position: b, color: [60, 60, 60, 255], radius: 0.05, label: "-p* (W's maximum)".into() },
            ],
            rigid_body: false,
        }
    }
}

fn main() -> anyhow::Result<()> {
    let out = std::env::args().nth(1).unwrap_or_else(|| "recordings/custom_family.rrd".into());
    let target = Vector2::new(0.0, 1.0);
    let (_, bad) = Tilted::new(target, 0.9);
    println!("k = 0.9: Δ* = {:.3} from {} critical points: not synergistic", bad.delta_star, bad.points.len());
    let (family, gap) = Tilted::new(target, 0.5);
    for c in &gap.points {
        println!("k = 0.5: V_{} is critical at angle {:+.4} rad with μ = {:.4}", c.q, c.p[1].atan2(c.p[0]), c.mu);
    }
    let delta = 0.25;
    anyhow::ensure!(gap.allows(delta) && !bad.allows(delta), "δ = {delta} against Δ* = {} and {}", gap.delta_star, bad.delta_star);
    println!("k = 0.5: Δ* = {:.4}, so δ = {delta} is allowed", gap.delta_star);

    // The circle's settings of Section 4.1 (the builder's defaults: γ = 1, κ = 4, ε = 1/sqrt(4π),
    // T = 1, θ from (14) with seed 1), its δ and the pull of NOTES towards p#.
    let example = TiltedCircle { family };
    let settings = RunSettings::builder(25.0).delta(delta).perturbation(3.0, 0.3).build(&example)?;
    let traces: Vec<_> = [Law::Hybrid, Law::Nonhybrid, Law::Averaged].into_iter().map(|law| run(&example, law, &settings).map(|o| o.trace)).collect::<Result<_, _>>()?;
    for tr in &traces {
        println!("{:9}: final distance {:.3}, {}", tr.controller, tr.distance.last().copied().unwrap_or(f64::NAN), tr.termination);
    }
    if let Some(dir) = std::path::Path::new(&out).parent() {
        std::fs::create_dir_all(dir)?;
    }
    write_recording(out.as_ref(), "custom_family", &example.scene(), &traces, &RecordOptions::default())?;
    println!("wrote {out}");
    Ok(())
}
