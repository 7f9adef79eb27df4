//! Systems typed in a scenario file (`example = "custom"`): the paper's circle, sphere and SO(3)
//! written as expressions and from the catalogue reproduce the built-in examples' runs on the
//! same schedule and seeds (two implementations of one system: the Rust one and the typed one),
//! a new system (S3 with four inputs) runs with no Rust, and bad input is refused before any run
//! with its key, its expression and the position of the fault.

use synseek::math::controller::Law;
use synseek::simulation::scenario::{self, Prepared};
use synseek::simulation::summary::summarize;

fn file(name: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/scenarios").join(name)
}

fn typed(name: &str, sets: &[&str]) -> Result<Prepared, synseek::error::InputError> {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    scenario::prepare(scenario::load(None, Some(&file(name)), &sets)?)
}

fn builtin(name: &str) -> Prepared {
    scenario::prepare(scenario::load(Some(name), None, &[]).unwrap()).unwrap()
}

/// Each controller's run of the typed system against the built-in one's: the same sample times,
/// θ and q, states within 1e-6, the same q-jumps, verdict and termination.
fn reproduces(typed_name: &str, builtin_name: &str, sets: &[&str]) {
    let (a, b) = (builtin(builtin_name), typed(typed_name, sets).expect("the typed file is valid"));
    assert_eq!(a.config.controllers, b.config.controllers);
    assert_eq!(a.settings.schedule, b.settings.schedule, "{typed_name}: the same θ schedule from the same seed");
    for &law in &a.config.controllers {
        let (x, y) = (a.run(law).trace, b.run(law).trace);
        assert_eq!(x.t, y.t, "{typed_name} {law:?}: sample times");
        assert_eq!(x.q, y.q, "{typed_name} {law:?}: q");
        assert_eq!(x.theta, y.theta, "{typed_name} {law:?}: θ");
        let worst = x.state.iter().zip(&y.state).flat_map(|(s, r)| s.iter().zip(r).map(|(u, v)| (u - v).abs())).fold(0.0f64, f64::max);
        assert!(worst < 1e-6, "{typed_name} {law:?}: the states differ by {worst:e}");
        let (sx, sy) = (summarize(&x, a.config.t_end, a.config.tolerance, 0.0), summarize(&y, b.config.t_end, b.config.tolerance, 0.0));
        assert_eq!((sx.success, sx.q_jumps, sx.theta_switches, &sx.termination), (sy.success, sy.q_jumps, sy.theta_switches, &sy.termination), "{typed_name} {law:?}");
        assert_eq!(x.j, y.j, "{typed_name} {law:?}: the jumps at the same samples");
        eprintln!("{typed_name} {law:?}: {} samples, states within {worst:.2e}, q-jumps {}, success {}", x.t.len(), sx.q_jumps, sx.success);
    }
}

#[test]
fn the_circle_typed_as_expressions_reproduces_the_built_in_circle() {
    reproduces("custom-circle.toml", "circle", &[]);
}

#[test]
fn the_sphere_typed_from_the_catalogue_reproduces_the_built_in_sphere() {
    reproduces("custom-sphere.toml", "sphere", &[]);
}

/// W written with vectors, 1 - <p, p*> as `1 - dot(p, target)` (the target named, not typed
/// out), is the same system.
#[test]
fn the_sphere_with_w_written_as_vectors_reproduces_the_built_in_sphere() {
    reproduces("custom-sphere.toml", "sphere", &["system.W=\"1 - dot(p, target)\""]);
}

#[test]
fn so3_typed_from_the_catalogue_reproduces_the_built_in_rigid_body() {
    reproduces("custom-so3.toml", "so3", &[]);
}

/// The escapes (Sec. 3): from a critical point of V_1 held by the pull, the hybrid law jumps to
/// q = 2 at once; the typed systems jump as the built-in ones do (the same q-jumps, at the same
/// samples), fixed-mode stays held.
#[test]
fn the_typed_systems_escape_as_the_built_in_ones_do() {
    const LAWS: &str = "controllers=[\"hybrid\", \"fixed-mode\", \"nonhybrid\", \"averaged\"]";
    let circle = "[0.7415847713973953, -0.6708591706397646]";
    reproduces("custom-circle.toml", "circle-escape", &[LAWS, &format!("system.p0={circle}"), &format!("perturbation.toward={circle}"), "perturbation.amplitude=5.5"]);
    // so3-escape.toml writes R row by row; the typed state is vec(R), column by column.
    let rows =
        [-0.7078053349155322, 0.6248368209680817, 0.3295308104375258, 0.37838509067319515, 0.7292765083881928, -0.5700706074420642, -0.596520184923653, -0.27880947163901637, -0.7526147404236934];
    let columns: Vec<String> = (0..9).map(|k| rows[3 * (k % 3) + k / 3].to_string()).collect();
    let r = format!("[{}]", columns.join(", "));
    reproduces("custom-so3.toml", "so3-escape", &[LAWS, &format!("system.p0={r}"), &format!("perturbation.toward={r}")]);
}

/// S3 with four inputs from the file alone: the hybrid law reaches p* from p#, held there by the
/// pull, which traps the non-hybrid law (the circle's story, one sphere up); every state on S3.
#[test]
fn a_rotor_on_s3_with_four_inputs_runs_from_the_file_alone() {
    let p = typed("s3-rotor.toml", &[]).expect("the rotor's file is valid");
    assert_eq!(p.shape.directions, 4);
    let hybrid = p.run(Law::Hybrid).trace;
    let nonhybrid = p.run(Law::Nonhybrid).trace;
    for s in hybrid.state.iter().chain(&nonhybrid.state) {
        assert!((s.iter().map(|x| x * x).sum::<f64>().sqrt() - 1.0).abs() < 1e-9, "off S3");
    }
    let (h, n) = (summarize(&hybrid, p.config.t_end, p.config.tolerance, 0.0), summarize(&nonhybrid, p.config.t_end, p.config.tolerance, 0.0));
    assert!(h.success, "hybrid ends {:.3} away", h.final_distance);
    assert!(!n.success && n.final_distance > 1.5, "non-hybrid ends {:.3} away", n.final_distance);
}

/// Bad input, refused before any run with the key, and for an expression its text and the
/// position of the fault.
#[test]
fn bad_systems_are_refused_naming_the_key_and_the_fault() {
    for (sets, key, words) in [
        (vec!["system.W=\"1 - p5\""], "system.W", vec!["`p5` is not a coordinate: the state has p1..p4", "at character 5 of `1 - p5`"]),
        (vec!["system.W=\"1 - q\""], "system.W", vec!["unknown name `q`"]),
        (vec!["system.W=\"1 - (p1\""], "system.W", vec!["where `)` was expected"]),
        (vec!["system.W=\"1 - p1 + 1/(p2)\""], "system.W", vec!["not finite at p0", "a division by zero", "at character 11"]),
        (vec!["system.manifold=\"S2\""], "system.p0", vec!["3 entries"]),
        (vec!["system.manifold=\"Q3\""], "system.manifold", vec!["not a manifold of the catalogue"]),
        (vec!["system.b=[[\"p1\", \"0\", \"0\", \"0\"]]"], "system.b[0]", vec!["not tangent to S3"]),
        (vec!["system.b=[[\"p2\", \"-p1\"]]"], "system.b[0]", vec!["a list of 4 expressions"]),
        (vec!["delta=1.5"], "delta", vec!["δ-gap synergistic", "Δ* ="]),
        (vec!["system.V=[\"1 - p1\", \"1 - p1\"]"], "delta", vec!["Δ* = 0"]),
        (vec!["system.W=\"p1\""], "system.W", vec!["smaller than at the target"]),
        (vec!["system.define.a=\"a + 1\""], "system.define.a", vec!["in a circle (a -> a)"]),
    ] {
        let e = typed("s3-rotor.toml", &sets).map(|_| ()).expect_err(&format!("{sets:?} is refused"));
        assert!(e.context.ends_with(key), "{sets:?}: refused under {} (want {key}): {e}", e.context);
        for w in words {
            assert!(e.message.contains(w), "{sets:?}: {e}");
        }
    }
}

/// More inputs than the built-in examples have, typed: S2 with six (each axis twice), each its
/// own oscillator; the runs stay on S2 and the hybrid law still reaches the target.
#[test]
fn a_typed_system_may_have_six_inputs() {
    let b = "system.b=[[\"1 - p1*p1\", \"-p2*p1\", \"-p3*p1\"], [\"-p1*p2\", \"1 - p2*p2\", \"-p3*p2\"], [\"-p1*p3\", \"-p2*p3\", \"1 - p3*p3\"], [\"1 - p1*p1\", \"-p2*p1\", \"-p3*p1\"], [\"-p1*p2\", \"1 - p2*p2\", \"-p3*p2\"], [\"-p1*p3\", \"-p2*p3\", \"1 - p3*p3\"]]";
    let p = typed("custom-sphere.toml", &[b, "periods=[1.0, 2.0, 3.0, 4.0, 5.0, 6.0]"]).expect("six inputs");
    assert_eq!(p.shape.directions, 6);
    let out = p.run(Law::Hybrid).trace;
    assert_eq!(out.u.len(), 6);
    let s = summarize(&out, p.config.t_end, p.config.tolerance, 0.0);
    assert!(s.success, "ends {:.3} away", s.final_distance);
}
