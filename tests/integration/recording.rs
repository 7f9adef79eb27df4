//! Recordings read back with the rerun crate itself (no Python): every run's entities under its
//! prefix, both timelines, the blueprint, and the expected number of samples.

use synseek::io::record::{RecordOptions, inspect, write_recording};

use crate::prepared;

#[test]
fn circle_recording_reads_back_with_every_run_timelines_blueprint_and_samples() {
    let p = prepared("circle", &[]);
    let outputs: Vec<_> = p.config.controllers.iter().map(|&l| p.run(l)).collect();
    let traces: Vec<_> = outputs.iter().map(|o| o.trace.clone()).collect();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("circle.rrd");
    write_recording(&path, "circle", &p.scene(), &traces, &RecordOptions { seed: 1, ..Default::default() }).unwrap();
    let names: Vec<_> = std::fs::read_dir(dir.path()).unwrap().map(|e| e.unwrap().file_name()).collect();
    assert_eq!(names, vec![std::ffi::OsString::from("circle.rrd")], "no temporary file is left");

    let info = inspect(&path).unwrap();
    assert!(info.timelines.iter().any(|t| t == "t") && info.timelines.iter().any(|t| t == "j"), "{:?}", info.timelines);
    assert!(info.blueprint.as_ref().is_some_and(|b| b.entity_count > 0), "a blueprint is stored");
    assert!(info.entity("/world/S1").is_some() && info.entity("/world/target").is_some());
    let t_end = p.config.t_end;
    let rate = p.config.solver.samples_per_second;
    for tr in &traces {
        let c = &tr.controller;
        // At least the display rate (one sample per 1/rate s plus the initial one), plus two per jump.
        let expected = (t_end * rate).floor() as usize + 1 + 2 * tr.events.len();
        assert!(tr.len() >= expected, "{c}: {} samples, at least {expected} expected", tr.len());
        for series in ["V", "q", "mu", "distance", "perturbation", "theta", "u", "state"] {
            let path = format!("/{c}/{series}");
            let e = info.entity(&path).unwrap_or_else(|| panic!("{path} missing"));
            assert_eq!(e.rows_on_t as usize, tr.len(), "{path}: one row per sample");
            // One entity per signal, its components side by side: θ_i and u_i, the state's x_i.
            let width = match series {
                "theta" => tr.theta.len(),
                "u" => tr.u.len(),
                "state" => tr.state[0].len(),
                _ => 1,
            };
            assert_eq!(e.components, Some(width), "{path}");
        }
        assert!(info.entity(&format!("/{c}/point")).is_some_and(|e| e.rows_on_t as usize == tr.len()));
        assert!(info.entity(&format!("/{c}/path")).is_some_and(|e| e.static_rows > 0));
    }
}

#[test]
fn a_file_that_is_not_a_recording_is_an_error() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("junk.rrd");
    std::fs::write(&path, b"not a recording at all").unwrap();
    assert!(inspect(&path).is_err());
}

/// Every paper example's recording (as `synseek run` writes it) has the tab "as in the paper"
/// beside the side-by-side one, each view of the tab named, and the entities the tab draws: the
/// cylinder with both runs (Fig. 1), the level sets of V_q (Figs. 2 and 5), three column spheres
/// with both runs and the initial and target columns (Fig. 4); the sphere of Fig. 3 overlays the
/// runs' own entities.
#[test]
fn recordings_have_the_tab_as_in_the_paper_and_its_entities() {
    use synseek::io::record::PAPER_TAB;
    let dir = tempfile::tempdir().unwrap();
    let cases: [(&str, &str, &[&str]); 5] = [
        ("circle", "S1 × [0, T], time upwards", &["/paper/cylinder/frame", "/paper/cylinder/target", "/paper/cylinder/hybrid", "/paper/cylinder/nonhybrid"]),
        ("holonomic", "the plane over the level sets of V_q", &["/paper/level_sets"]),
        ("nonholonomic", "the plane over the level sets of V_q", &["/paper/level_sets"]),
        ("sphere", "S2, both runs", &[]),
        ("so3", "column 3 of R", &["/paper/column_1/sphere", "/paper/column_2/hybrid", "/paper/column_3/nonhybrid", "/paper/column_1/initial", "/paper/column_3/target"]),
    ];
    for (name, view, entities) in cases {
        let p = prepared(name, &["t_end=3"]);
        let traces: Vec<_> = p.config.controllers.iter().map(|&l| p.run(l).trace).collect();
        let path = dir.path().join(format!("{name}.rrd"));
        write_recording(&path, name, &p.scene(), &traces, &synseek::io::record::RecordOptions::of(&p)).unwrap();
        let info = inspect(&path).unwrap();
        let names = &info.blueprint.as_ref().unwrap().names;
        for tab in [PAPER_TAB, "side by side", view, "θ"] {
            assert!(names.iter().any(|n| n == tab), "{name}: no view or tab {tab:?} in {names:?}");
        }
        for e in entities {
            assert!(info.entity(e).is_some(), "{name}: no {e}");
        }
        // Nothing of another layout's: the entities under /paper/ share the prefix of the listed ones.
        let own = ["/paper/cylinder/", "/paper/level_sets", "/paper/column_"].into_iter().find(|pre| entities.iter().any(|e| e.starts_with(pre)));
        assert!(info.entities.iter().all(|e| !e.path.starts_with("/paper/") || own.is_some_and(|pre| e.path.starts_with(pre))), "{name}: only its own layout's entities");
    }
    // Without the paper's view (a library user's `RecordOptions::default()`), one layout only.
    let p = prepared("circle", &["t_end=1"]);
    let traces = vec![p.run(synseek::math::controller::Law::Hybrid).trace];
    let path = dir.path().join("plain.rrd");
    write_recording(&path, "circle", &p.scene(), &traces, &RecordOptions::default()).unwrap();
    let info = inspect(&path).unwrap();
    assert!(!info.blueprint.unwrap().names.iter().any(|n| n == PAPER_TAB));
    assert!(info.entities.iter().all(|e| !e.path.starts_with("/paper/")));
}
