//! Every registered example has every piece the studies, report and figures need: a claim, a
//! built-in scenario, a Monte Carlo sampler whose draws are valid scenarios, and a figure. (A
//! missing sampler, projection or metric does not compile: `StudyExample` has no defaults.)

use std::collections::BTreeSet;

use synseek::math::uncertainty::Rng;
use synseek::simulation::scenario::{self, Registry};

#[test]
fn every_registered_example_has_a_claim_a_scenario_a_sampler_and_a_figure() {
    let registry = Registry::builtin();
    let examples = registry.examples();
    let names: BTreeSet<&str> = examples.iter().map(|r| r.name).collect();
    assert_eq!(names.len(), examples.len(), "registered names are unique");
    let dir = tempfile::tempdir().unwrap();
    for r in examples {
        assert!(r.claim.len() > 20 && r.claim.contains("Sec."), "{}: the claim names the paper's section: {:?}", r.name, r.claim);
        let mut builtin: Vec<_> = scenario::builtin_names().into_iter().map(|n| scenario::load(Some(n), None, &[]).unwrap()).filter(|s| s.config.example == r.name).collect();
        if r.name == "custom" {
            // Typed systems bring no built-in scenario: the files that type the paper's are theirs.
            let file = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/scenarios/custom-so3.toml");
            builtin.push(scenario::load(None, Some(&file), &[]).unwrap());
        }
        assert!(!builtin.is_empty(), "{}: no built-in scenario uses it", r.name);
        let source = &builtin[0];
        let p = scenario::prepare(source.clone()).unwrap();
        // The sampler's draws are accepted by the example's own checks.
        let mut rng = Rng::new(7);
        for k in 0..20 {
            let init = p.example.draw_initial(&mut rng);
            let mut c = source.config.clone();
            c.set_system_vector("p0", &init.p0);
            if let Some(psi0) = &init.psi0 {
                c.set_system_vector("psi0", psi0);
            }
            scenario::prepare(scenario::Source { config: c, ..source.clone() }).unwrap_or_else(|e| panic!("{}: draw {k} ({:?}) is refused: {e}", r.name, init.p0));
        }
        // The figure renders from a short run.
        let mut short = source.clone();
        short.config.t_end = 1.0;
        let p = scenario::prepare(short).unwrap();
        let traces: Vec<_> = p.config.controllers.iter().map(|&l| p.run(l).trace).collect();
        let path = dir.path().join(format!("{}.svg", r.name));
        synseek::app::report::figures::render(&path, r.name, p.example.projection(), &p.scene(), &traces).unwrap();
        assert!(std::fs::metadata(&path).unwrap().len() > 1000, "{}: the figure has content", r.name);
    }
}

#[test]
fn an_unknown_example_is_refused_with_the_registered_names() {
    let e = scenario::prepare(scenario::load(Some("circle"), None, &["example=\"torus\"".into()]).unwrap()).unwrap_err();
    let text = e.to_string();
    assert!(text.contains("example") && text.contains("torus"), "{text}");
    for r in Registry::builtin().examples() {
        assert!(text.contains(r.name), "{text} lists {}", r.name);
    }
}

fn refused(name: &str, sets: &[&str]) -> synseek::error::InputError {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    match scenario::load(Some(name), None, &sets) {
        Ok(source) => scenario::prepare(source).expect_err("refused"),
        Err(e) => e,
    }
}

/// The example's own table is parsed by the example into its own type: a key of another example
/// is refused with the key and the example named.
#[test]
fn an_example_refuses_another_examples_parameters_naming_the_key_and_the_example() {
    let e = refused("circle", &["system.weights=[1, 2, 3]"]);
    assert!(e.context.ends_with("system.weights"), "{e}");
    assert!(e.message.contains("weights") && e.message.contains("example = \"circle\""), "{e}");
    let e = refused("so3", &["system.psi0=[1, 0]"]);
    assert!(e.context.ends_with("system.psi0") && e.message.contains("\"so3\""), "{e}");
    // A wrong type inside the table names its key too.
    let e = refused("sphere", &["system.target_perp=\"up\""]);
    assert!(e.context.ends_with("system.target_perp"), "{e}");
}

/// Old scenario files and command lines wrote the example's keys at the top level: they still
/// work, with the same result, and a key given in both places is refused.
#[test]
fn the_old_top_level_keys_still_work_and_a_key_given_twice_is_refused() {
    let new = scenario::load(Some("circle"), None, &["system.p0=[1.0, 0.0]".into()]).unwrap();
    let old = scenario::load(Some("circle"), None, &["p0=[1.0, 0.0]".into()]).unwrap();
    assert_eq!(new.config, old.config);
    let dir = tempfile::tempdir().unwrap();
    let text = include_str!("../../assets/scenarios/holonomic.toml");
    // The file as it was written before the [system] table: its keys at the top level.
    let system_start = text.find("[system]").unwrap();
    let obstacle_start = text.find("[system.obstacle]").unwrap();
    let moved = &text[system_start + "[system]".len()..obstacle_start];
    let old_text = format!("{}{}\n{}", moved, &text[..system_start], text[obstacle_start..].replace("[system.obstacle]", "[obstacle]"));
    let path = dir.path().join("old.toml");
    std::fs::write(&path, &old_text).unwrap();
    let from_old = scenario::load(None, Some(&path), &[]).unwrap();
    let builtin = scenario::load(Some("holonomic"), None, &[]).unwrap();
    assert_eq!(from_old.config, builtin.config, "the old layout parses to the same scenario");
    std::fs::write(&path, format!("p0 = [0.0, -4.0]\n{text}")).unwrap();
    let e = scenario::load(None, Some(&path), &[]).unwrap_err();
    assert!(e.context.ends_with("p0") && e.message.contains("system.p0"), "{e}");
}

/// A registration's scenarios are checked when the registry is built, and the refusal names the
/// registration; names are unique across registrations.
#[test]
fn a_registration_whose_scenario_fails_its_checks_is_refused_when_the_registry_is_built() {
    let circle = Registry::builtin().examples()[0].clone();
    let bad = synseek::simulation::scenario::Registration { name: "circle-copy", scenarios: vec![("bad-circle", "name = \"bad-circle\"\nexample = \"circle-copy\"\n")], ..circle.clone() };
    let e = Registry::empty().with(bad).unwrap_err();
    assert!(e.context.contains("registration `circle-copy`") && e.context.contains("bad-circle"), "{e}");
    let e = Registry::builtin().with(circle.clone()).unwrap_err();
    assert!(e.context.contains("circle") && e.message.contains("registered already"), "{e}");
    let twice = synseek::simulation::scenario::Registration { name: "circle-again", ..circle };
    let e = Registry::builtin().with(twice).unwrap_err();
    assert!(e.message.contains("`circle`"), "scenario names are unique: {e}");
}

/// The numbers of directions, oscillators and modes come from the plant, the law's inputs and
/// the family: the paper's scenarios are accepted with exactly their counts and refused with one
/// more or one fewer.
#[test]
fn the_counts_of_periods_and_theta_come_from_the_example() {
    for (name, oscillators, directions) in [("circle", 1, 1), ("sphere", 3, 3), ("so3", 3, 3), ("holonomic", 1, 2), ("nonholonomic", 1, 1)] {
        let source = scenario::load(Some(name), None, &[]).unwrap();
        assert_eq!(source.config.periods.len(), oscillators, "{name}");
        let more: Vec<String> = (0..=oscillators).map(|k| format!("{}.5", k + 1)).collect();
        let e = refused(name, &[&format!("periods=[{}]", more.join(", "))]);
        assert!(e.context.ends_with("periods") && e.message.contains(&format!("{oscillators} oscillator")), "{name}: {e}");
        let theta = vec!["1"; directions + 1].join(", ");
        let e = refused(name, &[&format!("theta0=[{theta}]")]);
        assert!(e.context.ends_with("theta0") && e.message.contains(&format!("{directions} entries")), "{name}: {e}");
        assert!(refused(name, &["q0=3"]).message.contains("1..=2"), "{name}: two modes");
    }
}

mod five_inputs {
    //! A user's plant with more inputs than the lanes hold runs (on the scalar path).
    use synseek::example::scene::{Projection, Scene, SceneDim};
    use synseek::example::{Example, Initial, StudyExample, TrackingMetric};
    use synseek::math::manifold::UnitSphere;
    use synseek::math::plant::Plant;
    use synseek::math::synergy::CircleFamily;
    use synseek::math::uncertainty::Rng;
    use synseek::nalgebra::{SVector, Vector2};
    use synseek::simulation::scenario::{Built, Checker, Registration, Registry, ScenarioConfig};

    /// S1 driven five times over: b_i(p) = S p for i = 1..5.
    struct Five;
    impl Plant<2> for Five {
        type M = UnitSphere;
        fn manifold(&self) -> &UnitSphere {
            &UnitSphere
        }
        fn inputs(&self) -> usize {
            5
        }
        fn b(&self, p: &SVector<f64, 2>, _i: usize) -> SVector<f64, 2> {
            Vector2::new(p[1], -p[0])
        }
    }

    #[derive(Debug)]
    struct FiveCircle(CircleFamily);
    impl Example<2> for FiveCircle {
        type Plant = Five;
        type Family = CircleFamily;
        fn plant(&self) -> &Five {
            &Five
        }
        fn family(&self) -> &CircleFamily {
            &self.0
        }
        fn initial(&self) -> SVector<f64, 2> {
            Vector2::new(0.0, -1.0)
        }
        fn target(&self) -> SVector<f64, 2> {
            self.0.target
        }
        fn bad_point(&self) -> SVector<f64, 2> {
            -self.0.target
        }
        fn display(&self, p: &SVector<f64, 2>) -> [f32; 3] {
            [p[0] as f32, p[1] as f32, 0.0]
        }
        fn scene(&self) -> Scene {
            Scene { dim: SceneDim::Two, items: Vec::new(), rigid_body: false }
        }
    }
    impl StudyExample<2> for FiveCircle {
        fn draw_initial(&self, _rng: &mut Rng) -> Initial {
            Initial { p0: vec![0.0, -1.0], psi0: None }
        }
        fn projection(&self) -> Projection {
            Projection::Plane
        }
        fn tracking_metric(&self) -> TrackingMetric {
            TrackingMetric::State
        }
    }

    fn build(_c: &ScenarioConfig, _ck: &Checker) -> Result<Built, synseek::error::InputError> {
        Built::new::<2, _>(FiveCircle(CircleFamily { target: Vector2::new(0.0, 1.0) }), "S1")
    }

    /// Five inputs on S1, more than the lanes hold (`LANE_INPUTS`): registered, and a scenario of
    /// the builder's defaults (an oscillator per input) runs on it.
    #[test]
    fn a_plant_with_more_inputs_than_the_lanes_hold_registers_and_runs() {
        let text = "name = \"five\"\nexample = \"five\"\nt_end = 2.0\n";
        let registry = Registry::empty().with(Registration::new("five", "five inputs", build).scenario("five", text)).expect("five inputs register");
        let p = synseek::simulation::scenario::prepare(registry.load(Some("five"), None, &[]).unwrap()).expect("the defaults give five oscillators");
        assert_eq!(p.config.periods, vec![1.0, 2.0, 3.0, 4.0, 5.0]);
        let out = p.run(synseek::math::controller::Law::Hybrid);
        assert!(out.trace.termination.is_normal(), "{}", out.trace.termination);
        assert_eq!(out.trace.u.len(), 5);
    }
}

/// A table of `[system]` written as something else (`obstacle = []`, found by the property test of
/// overrides): the refusal names the field inside it, `system.obstacle.shape`.
#[test]
fn a_missing_field_of_a_table_written_as_an_array_is_named_inside_it() {
    let e = synseek::simulation::scenario::load(Some("holonomic"), None, &["obstacle=[]".into()]).and_then(synseek::simulation::scenario::prepare).unwrap_err();
    assert!(e.to_string().contains("system.obstacle.shape: missing field `shape`"), "{e}");
}
