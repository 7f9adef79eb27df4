//! Recordings read back with the rerun crate itself (no Python): every run's entities under its
//! prefix, both timelines, the blueprint, and the expected number of samples.

use synseek::record::{RecordOptions, inspect, write_recording};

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
        for series in ["V", "q", "mu", "distance", "perturbation", "theta/1", "u/1"] {
            let path = format!("/{c}/{series}");
            let e = info.entity(&path).unwrap_or_else(|| panic!("{path} missing"));
            assert_eq!(e.rows_on_t as usize, tr.len(), "{path}: one row per sample");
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
