//! Every registered example has every piece the studies, report and figures need: a claim, a
//! built-in scenario, a Monte Carlo sampler whose draws are valid scenarios, and a figure. (A
//! missing sampler, projection or metric does not compile: `StudyExample` has no defaults.)

use std::collections::BTreeSet;

use synseek::scenario::{self, EXAMPLES};
use synseek::uncertainty::Rng;

#[test]
fn every_registered_example_has_a_claim_a_scenario_a_sampler_and_a_figure() {
    let names: BTreeSet<&str> = EXAMPLES.iter().map(|r| r.name).collect();
    assert_eq!(names.len(), EXAMPLES.len(), "registered names are unique");
    let dir = tempfile::tempdir().unwrap();
    for r in EXAMPLES {
        assert!(r.claim.len() > 20 && r.claim.contains("Sec."), "{}: the claim names the paper's section: {:?}", r.name, r.claim);
        let builtin: Vec<_> = scenario::builtin_names()
            .into_iter()
            .map(|n| scenario::load(Some(n), None, &[]).unwrap())
            .filter(|s| s.config.example == r.name)
            .collect();
        assert!(!builtin.is_empty(), "{}: no built-in scenario uses it", r.name);
        let source = &builtin[0];
        let p = scenario::prepare(source.clone()).unwrap();
        // The sampler's draws are accepted by the example's own checks.
        let mut rng = Rng::new(7);
        for k in 0..20 {
            let init = p.example.draw_initial(&mut rng);
            let mut c = source.config.clone();
            c.p0 = init.p0.clone();
            if init.psi0.is_some() {
                c.psi0 = init.psi0.clone();
            }
            scenario::prepare(scenario::Source { config: c, origin: source.origin.clone() })
                .unwrap_or_else(|e| panic!("{}: draw {k} ({:?}) is refused: {e}", r.name, init.p0));
        }
        // The figure renders from a short run.
        let mut short = source.clone();
        short.config.t_end = 1.0;
        let p = scenario::prepare(short).unwrap();
        let traces: Vec<_> = p.config.controllers.iter().map(|&l| p.run(l).trace).collect();
        let path = dir.path().join(format!("{}.svg", r.name));
        synseek::report::figures::render(&path, r.name, p.example.projection(), &p.scene(), &traces).unwrap();
        assert!(std::fs::metadata(&path).unwrap().len() > 1000, "{}: the figure has content", r.name);
    }
}

#[test]
fn an_unknown_example_is_refused_with_the_registered_names() {
    let e = scenario::prepare(scenario::load(Some("circle"), None, &["example=\"torus\"".into()]).unwrap()).unwrap_err();
    let text = e.to_string();
    assert!(text.contains("example") && text.contains("torus"), "{text}");
    for r in EXAMPLES {
        assert!(text.contains(r.name), "{text} lists {}", r.name);
    }
}
