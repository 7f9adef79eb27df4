//! The vehicles around an obstacle (Sections 4.2 and 4.5, issue 4): for seeds 1 to 5 of the θ
//! generator the hybrid law and the averaged flow reach z* clear of the obstacle; the adversarial
//! pull traps the non-hybrid law behind the obstacle; the model-based synergistic feedback, designed
//! for θ = 1, does not reach z* (Fig. 2); a shape the paper did not try (an L) works from its file.

use std::path::Path;

use synseek::math::controller::Law;
use synseek::simulation::scenario::{self, Prepared};
use synseek::simulation::summary::{RunSummary, summarize};

use super::prepared;

fn verdict(p: &Prepared, law: Law) -> (RunSummary, [f32; 3]) {
    let out = p.run(law);
    let last = *out.trace.position.last().expect("samples");
    (summarize(&out.trace, p.config.t_end, p.config.tolerance, out.wall_seconds), last)
}

fn seeded(name: &str, seed: u64) -> Prepared {
    prepared(name, &[&format!("seed={seed}")])
}

#[test]
fn hybrid_and_averaged_reach_the_target_clear_of_the_obstacle_for_seeds_1_to_5() {
    for name in ["holonomic", "nonholonomic"] {
        for seed in 1..=5 {
            let p = seeded(name, seed);
            for law in [Law::Hybrid, Law::Averaged] {
                let (s, _) = verdict(&p, law);
                let clearance = s.min_clearance.expect("vehicles report clearance");
                assert!(s.final_distance <= 0.3, "{name} seed {seed} {law}: final distance {}", s.final_distance);
                assert!(clearance > 0.0 && s.collisions == Some(0), "{name} seed {seed} {law}: clearance {clearance}");
                assert!(s.success, "{name} seed {seed} {law}");
            }
        }
    }
}

/// z# = (0, -2) is 4 from z*: a trapped run ends near it, behind the obstacle (z_2 < 0).
#[test]
fn the_pull_traps_the_nonhybrid_law_behind_the_obstacle() {
    for seed in 1..=5 {
        let p = seeded("nonholonomic", seed);
        let (s, last) = verdict(&p, Law::Nonhybrid);
        assert!(s.final_distance >= 2.0, "seed {seed}: final distance {}", s.final_distance);
        assert!(last[1] < -1.0, "seed {seed}: ends at {last:?}, not behind the obstacle");
        assert!(s.min_clearance.expect("clearance") > 0.0);
    }
}

/// Without the pull the non-hybrid law escapes too: it is the perturbation that traps it.
#[test]
fn without_the_pull_the_nonhybrid_law_escapes() {
    let p = prepared("nonholonomic", &["perturbation.amplitude=0"]);
    let (s, _) = verdict(&p, Law::Nonhybrid);
    assert!(s.final_distance <= 0.3, "final distance {}", s.final_distance);
}

/// Fig. 2: the vanilla synergistic feedback assumes θ = 1 and fails on the switching plant (on our
/// defaults it ends 3.5 to 4 away for seeds 1 to 5; nothing was tuned for it).
#[test]
fn the_model_based_synergistic_feedback_does_not_reach_the_target() {
    for seed in 1..=5 {
        let p = seeded("holonomic", seed);
        let (s, _) = verdict(&p, Law::Synergistic);
        assert!(!s.success && s.final_distance > 1.0, "seed {seed}: final distance {}", s.final_distance);
    }
}

#[test]
fn the_l_shape_scenario_runs_from_its_file_and_its_hybrid_run_succeeds() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/scenarios/l-shape.toml");
    let p = scenario::prepare(scenario::load(None, Some(&path), &[]).expect("loads")).expect("valid");
    assert!(!scenario::builtin_names().contains(&p.name()), "not a built-in: `run all` stays the five examples");
    let (s, last) = verdict(&p, Law::Hybrid);
    assert!(s.success && s.final_distance <= 0.3, "final distance {}", s.final_distance);
    assert!(s.min_clearance.expect("clearance") > 0.0 && s.collisions == Some(0));
    let target: Vec<f64> = p.config.system["target"].as_array().unwrap().iter().map(|v| v.as_float().unwrap()).collect();
    assert!((last[0] as f64 - target[0]).hypot(last[1] as f64 - target[1]) < 0.5, "ends at {last:?}");
}

#[test]
fn the_summary_json_has_clearance_and_collisions_for_vehicles_only() {
    let p = prepared("holonomic", &["t_end=2"]);
    let (s, _) = verdict(&p, Law::Averaged);
    let json = serde_json::to_value(&s).unwrap();
    assert!(json["min_clearance"].as_f64().is_some_and(|c| c > 0.0), "{json}");
    assert_eq!(json["collisions"].as_u64(), Some(0));
    let circle = prepared("circle", &["t_end=1"]);
    let (s, _) = verdict(&circle, Law::Averaged);
    let json = serde_json::to_value(&s).unwrap();
    assert!(json.get("min_clearance").is_none() && json.get("collisions").is_none());
}

/// A collision is counted and fails the run. φ keeps the vehicle's centre outside the bounding ball,
/// so the paper's vehicle never collides; a vehicle of radius 0.9, wider than the gap the averaged run
/// keeps around the disk (about 0.8) yet clear of it at the start and at the target, does.
#[test]
fn a_collision_is_counted_and_fails_the_run() {
    let p = prepared("holonomic", &["vehicle_radius=0.9"]);
    let (s, _) = verdict(&p, Law::Averaged);
    assert!(s.min_clearance.unwrap() < 0.0, "min clearance {:?}", s.min_clearance);
    assert!(s.collisions.unwrap() >= 1 && !s.success);
}

#[test]
fn bad_vehicle_inputs_are_refused_naming_the_field() {
    let refused = |name: &str, sets: &[&str]| -> String {
        let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
        let source = scenario::load(Some(name), None, &sets).expect("parses");
        scenario::prepare(source).expect_err("refused").context
    };
    assert!(refused("holonomic", &["target=[0.0, 0.5]"]).ends_with("target"));
    assert!(refused("holonomic", &["p0=[0.3, -0.3]"]).ends_with("p0"));
    assert!(refused("holonomic", &["obstacle.radius=0"]).ends_with("obstacle.radius"));
    assert!(refused("holonomic", &["obstacle={shape=\"compound\", parts=[]}"]).ends_with("obstacle.parts"));
    let nested = "obstacle={shape=\"compound\", parts=[{shape=\"compound\", parts=[]}]}";
    assert!(refused("holonomic", &[nested]).ends_with("obstacle.parts[0].shape"));
    let flat = "obstacle={shape=\"convex_polygon\", points=[[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]]}";
    assert!(refused("holonomic", &[flat]).ends_with("obstacle.points"));
    assert!(refused("holonomic", &["psi0=[1.0, 0.0]"]).ends_with("psi0"));
    assert!(refused("nonholonomic", &["psi0=[2.0, 0.0]"]).ends_with("psi0"));
    assert!(refused("circle", &["vehicle_radius=0.1"]).ends_with("vehicle_radius"));
    // The target on the bounding ball's circle violates Assumption 6 (d* > d0 needs |z*| > d0).
    assert!(refused("nonholonomic", &["target=[0.0, 1.0]"]).ends_with("target"));
}

#[test]
fn the_nonholonomic_trace_carries_the_heading() {
    let p = prepared("nonholonomic", &["t_end=1"]);
    let out = p.run(Law::Hybrid);
    let heading = out.trace.heading.as_ref().expect("a heading column");
    assert_eq!(heading.len(), out.trace.len());
    assert!(heading.iter().all(|h| ((h[0] * h[0] + h[1] * h[1]).sqrt() - 1.0).abs() < 1e-5));
    // The vehicle turns at u_2 = 2π/ε: not the initial heading all along.
    assert!(heading.iter().any(|h| h[0] < 0.0));
    assert!(prepared("holonomic", &["t_end=1"]).run(Law::Hybrid).trace.heading.is_none());
}

/// Along the averaged flow without the pull, V = V_q is a Lyapunov function (eq. (7b); for the
/// nonholonomic vehicle the proof of Prop. 5): the sampled V never rises (q-jumps only lower it).
#[test]
fn along_the_averaged_flows_v_does_not_increase() {
    for name in ["holonomic", "nonholonomic"] {
        let p = prepared(name, &["perturbation.amplitude=0"]);
        let v = p.run(Law::Averaged).trace.v;
        let rise = v.windows(2).map(|w| w[1] - w[0]).fold(f64::NEG_INFINITY, f64::max);
        assert!(rise < 1e-12, "{name}: V rose by {rise:e} between two samples");
    }
}
