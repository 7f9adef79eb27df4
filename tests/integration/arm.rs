//! The two-link arm of `examples/two_link_arm/arm.rs`, a system that is not one of the paper's,
//! registered as a user's crate registers its own: its scenarios run through the registry, and
//! every study, the report and the export run on it through the same command-line function
//! (`synseek::cli::run`) that the binary calls.

#[path = "../../examples/two_link_arm/arm.rs"]
#[allow(dead_code)]
mod two_link_arm;

use std::path::Path;

use synseek::example::Example;
use synseek::math::controller::Law;
use synseek::simulation::Typed;
use synseek::simulation::scenario::{Prepared, Registry};
use synseek::simulation::trace::{EventKind, Trace};
use two_link_arm::Arm;

fn arm(name: &str, sets: &[&str]) -> Prepared {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    let registry = two_link_arm::registry().expect("the arm's registration passes its checks");
    synseek::simulation::scenario::prepare(registry.load(Some(name), None, &sets).expect("loads")).expect("valid")
}

fn q_jumps(trace: &Trace) -> usize {
    trace.events.iter().filter(|e| matches!(e.kind, EventKind::QJump { .. })).count()
}

fn typed(p: &Prepared) -> &Arm {
    &p.example.as_any().downcast_ref::<Typed<4, Arm>>().expect("the arm").example
}

#[test]
fn hybrid_reaches_the_stretched_arm_and_nonhybrid_stays_folded_on_seeds_1_to_5() {
    for seed in 1..=5 {
        let p = arm("arm", &[&format!("seed={seed}")]);
        let e = typed(&p);
        let traces: Vec<Trace> = [Law::Hybrid, Law::Nonhybrid, Law::Averaged].into_iter().map(|l| p.run(l).trace).collect();
        let last = |tr: &Trace| synseek::nalgebra::Vector4::from_column_slice(tr.state.last().unwrap());
        for tr in &traces {
            assert!(tr.termination.is_normal(), "seed {seed} {}: {}", tr.controller, tr.termination);
        }
        let tolerance = p.config.tolerance;
        let d_h = e.distance(&last(&traces[0]));
        assert!(d_h < tolerance, "seed {seed}: hybrid ends {d_h:.3} from the target");
        assert!(e.distance(&last(&traces[2])) < tolerance, "seed {seed}: averaged ends {:.3} away", e.distance(&last(&traces[2])));
        // Trapped: still inside the pull's radius around (π, π).
        let held = (last(&traces[1]) - e.bad_point()).norm();
        assert!(held < p.config.perturbation.radius, "seed {seed}: nonhybrid ends {held:.3} from (π, π)");
    }
}

/// The arm-escape file's start is the maximum of V_(1,1), found independently here by
/// `synergy::verify` on a grid of the torus; μ exceeds δ there, so the hybrid law jumps at t = 0
/// to another mode and reaches the target from there.
#[test]
fn from_the_maximum_of_v_1_1_the_hybrid_law_jumps_at_once_and_reaches_the_target() {
    use synseek::math::plant::Plant;
    use synseek::math::synergy::{PotentialFamily, verify};
    let p = arm("arm-escape", &[]);
    let e = typed(&p);
    let grid: Vec<_> = (0..144).map(|k| two_link_arm::pose(0.1 + 0.52 * (k / 12) as f64, 0.1 + 0.52 * (k % 12) as f64)).collect();
    let torus = e.plant().manifold().clone();
    let gap = verify::synergy_gap_on(e.family(), &torus, &e.target(), &grid);
    let top = gap.points.iter().filter(|c| c.q == 1).max_by(|a, b| e.family().v_q(&a.p, 1).total_cmp(&e.family().v_q(&b.p, 1))).expect("V_(1,1) has critical points");
    assert!((top.p - e.initial()).norm() < 1e-6, "the file's start {:?} is V_(1,1)'s maximum {:?}", e.initial(), top.p);
    assert!(top.mu > p.settings.delta, "μ = {} at V_(1,1)'s maximum", top.mu);
    let trace = p.run(Law::Hybrid).trace;
    let first = trace.events.iter().find(|ev| matches!(ev.kind, EventKind::QJump { .. })).expect("a q-jump");
    assert_eq!(first.t, 0.0);
    assert!(matches!(first.kind, EventKind::QJump { from: 1, to } if to != 1));
    let d = *trace.distance.last().unwrap();
    assert!(d < p.config.tolerance, "hybrid ends {d:.3} from the target");
    eprintln!("from V_(1,1)'s maximum (μ = {:.3}): {:?}, final distance {d:.3}, {} q-jumps", top.mu, first.kind, q_jumps(&trace));
}

/// The command line of a program whose registry holds the arm only.
fn cli(args: &[&str]) -> u8 {
    let registry = Registry::empty().with(two_link_arm::registration()).expect("registers");
    synseek::cli::run(registry, std::iter::once("two_link_arm").chain(args.iter().copied()))
}

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))).unwrap()
}

#[test]
fn the_arm_gets_every_command_through_the_registered_command_line() {
    let dir = tempfile::tempdir().unwrap();
    let out = |sub: &str| dir.path().join(sub).display().to_string();

    assert_eq!(cli(&["list"]), 0);
    // A Monte Carlo study: every controller (and the fixed-mode ablation) from each drawn start,
    // q(0) drawn from the product family's four modes.
    assert_eq!(cli(&["sweep", "monte-carlo", "arm", "--runs", "6", "--t-end", "3", "--out", &out("mc")]), 0);
    let mc = json(&dir.path().join("mc/arm.monte-carlo.json"));
    let runs = mc["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 6 * 4, "6 starts x (hybrid, nonhybrid, averaged, fixed-mode)");
    assert!(runs.iter().all(|r| r["p0"].as_array().unwrap().len() == 4), "starts on T² in R^4");
    assert!(runs.iter().any(|r| r["q0"].as_u64().unwrap() > 2), "q(0) from all four modes");
    assert!(dir.path().join("mc/arm.monte-carlo.csv").exists() && dir.path().join("mc/arm.monte-carlo.rrd").exists());
    synseek::io::record::inspect(&dir.path().join("mc/arm.monte-carlo.rrd")).expect("the study's recording decodes");

    // Measurement noise on T²: each joint turned within the budget.
    assert_eq!(cli(&["sweep", "noise", "arm", "--levels", "0,0.05", "--deltas", "0.25", "--runs", "2", "--t-end", "3", "--no-record", "--out", &out("noise")]), 0);
    let noise = json(&dir.path().join("noise/arm.noise-sweep.json"));
    assert_eq!(noise["cells"].as_array().map(|r| r.len()), Some(2), "one cell per (delta, level): {noise}");
    assert_eq!(noise["runs"].as_array().map(|r| r.len()), Some(4), "{noise}");

    // The report: the arm's two scenarios with their claim and figures.
    assert_eq!(cli(&["report", "--seeds", "1..1", "--out", &out("report")]), 0);
    let md = std::fs::read_to_string(dir.path().join("report/REPORT.md")).unwrap();
    assert!(md.contains("## arm\n") && md.contains("## arm-escape\n") && md.contains("two-link arm on T²"), "{md}");
    assert!(std::fs::metadata(dir.path().join("report/figures/arm.svg")).unwrap().len() > 1000);

    // A run, its recording exported as hybrid arcs (into a folder that does not exist yet).
    assert_eq!(cli(&["run", "arm", "--t-end", "2", "--out", &out("run")]), 0);
    assert_eq!(cli(&["export", &out("run/arm.rrd"), "--out", &out("run/arcs/new")]), 0);
    let csv = std::fs::read_to_string(dir.path().join("run/arcs/new/arm.hybrid.arc.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    assert!(header.starts_with("t,j,x1,x2,x3,x4,q,"), "{header}");

    // Bad input keeps its exit code and names the field and the example.
    assert_eq!(cli(&["run", "arm", "--set", "system.weights=[1, 2, 3]", "--no-record", "--out", &out("bad")]), 2);
    assert_eq!(cli(&["run", "circle", "--out", &out("bad")]), 2, "the paper's scenarios are not in this registry");
}
