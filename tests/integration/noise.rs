//! Measurement noise (`[noise]`, the Corollary "Robustness"): every controller of a comparison
//! sees the same realisation, the noise sweep does not depend on the thread count, and it writes
//! what it promises.

use std::collections::BTreeMap;
use std::process::Command;

use synseek::example::Example;
use synseek::example::{Circle, Nonholonomic, Sphere2};
use synseek::math::controller::Law;
use synseek::math::hybrid::{HybridTime, Observer, State, simulate};
use synseek::math::uncertainty::noise::{Held, HeldNoise};
use synseek::simulation::Typed;
use synseek::simulation::closed_loop::{ClosedLoop, Mode};
use synseek::simulation::scenario::Prepared;

use crate::prepared;

/// Collects, at every flow step, the held noise of the step's interval.
struct Seen<'a, const N: usize, E: Example<N>> {
    system: &'a ClosedLoop<'a, N, E>,
    hold: f64,
    held: BTreeMap<u64, Held>,
}

impl<const N: usize, E: Example<N>> Observer<N, Mode> for Seen<'_, N, E> {
    fn flow_step(&mut self, time: HybridTime, _s: &State<N, Mode>) {
        // The step that just ended lies in the interval of a time just before its end.
        let k = ((time.t - 1e-7) / self.hold).floor().max(0.0) as u64;
        if let Some(h) = self.system.noise_held(k) {
            let prev = self.held.insert(k, h);
            assert!(prev.is_none_or(|p| p == h), "interval {k} changed within a run");
        }
    }
}

fn seen<const N: usize, E: Example<N>>(e: &E, p: &Prepared, law: Law) -> BTreeMap<u64, Held> {
    let st = &p.settings;
    let noise = st.noise.clone().expect("noise on");
    let hold = noise.hold;
    let mut system = ClosedLoop::new(e, law, &st.es, st.delta, &st.schedule, st.perturbation).unwrap();
    system.noise = Some(HeldNoise::new(noise, e.displacement().expect("a built-in takes noise")));
    let mut solver = st.solver.clone();
    if !law.is_oscillatory() {
        solver.step = st.smooth_step;
    }
    let mut w = Seen { system: &system, hold, held: BTreeMap::new() };
    simulate(&system, State { x: e.initial(), d: Mode { q: st.q0, k: 0 } }, &solver, &mut w);
    w.held
}

fn seen_any(p: &Prepared, law: Law) -> BTreeMap<u64, Held> {
    let any = p.example.as_any();
    if let Some(e) = any.downcast_ref::<Typed<2, Circle>>().map(|t| &t.example) {
        seen(e, p, law)
    } else if let Some(e) = any.downcast_ref::<Typed<3, Sphere2>>().map(|t| &t.example) {
        seen(e, p, law)
    } else if let Some(e) = any.downcast_ref::<Typed<5, Nonholonomic>>().map(|t| &t.example) {
        seen(e, p, law)
    } else {
        panic!("{}: an example this test does not run", p.name())
    }
}

/// Uniform noise: hybrid, fixed-mode, nonhybrid and averaged (whose step is 16 times longer) see
/// the same displacement on every interval, all 250 of them, and the displacements vary.
#[test]
fn every_controller_sees_the_same_uniform_noise() {
    for name in ["circle-escape", "sphere-escape", "nonholonomic-escape"] {
        let p = prepared(name, &["t_end=5", "noise.kind=uniform", "noise.logic=0.05", "noise.measurement=0.03", "noise.hold=0.02"]);
        let reference = seen_any(&p, Law::Hybrid);
        assert_eq!(reference.len(), 250, "{name}: every interval of 5 s / 0.02 s");
        let distinct: std::collections::BTreeSet<String> = reference.values().map(|h| format!("{:?}", h.logic)).collect();
        assert!(distinct.len() > 200, "{name}: the noise varies");
        for law in [Law::FixedMode, Law::Nonhybrid, Law::Averaged] {
            assert_eq!(seen_any(&p, law), reference, "{name}: {law} sees other noise than hybrid");
        }
    }
}

fn synseek(args: &[&str], cwd: &std::path::Path, threads: &str) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_synseek")).args(args).env("RAYON_NUM_THREADS", threads).current_dir(cwd).output().expect("runs")
}

/// The sweep's JSON and CSV are identical for one and two threads; it writes its SVG (an XML
/// document) and a recording that decodes.
#[test]
fn the_noise_sweep_is_identical_for_one_and_two_threads_and_writes_its_files() {
    let dir = tempfile::tempdir().unwrap();
    for kind in ["uniform", "adversarial"] {
        let args = |out: &'static str| -> Vec<String> {
            ["sweep", "noise", "circle", "--levels", "0,0.1", "--deltas", "0.25,0.01", "--runs", "3", "--t-end", "4", "--kind", kind, "--out", out].iter().map(|s| s.to_string()).collect()
        };
        for (threads, out) in [("1", "one"), ("2", "two")] {
            let a = args(out);
            let o = synseek(&a.iter().map(String::as_str).collect::<Vec<_>>(), dir.path(), threads);
            assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
        }
        let read = |p: &str| std::fs::read_to_string(dir.path().join(p)).unwrap();
        assert_eq!(read("one/circle.noise-sweep.json"), read("two/circle.noise-sweep.json"), "{kind}: JSON for 1 and 2 threads");
        assert_eq!(read("one/circle.noise-sweep.csv"), read("two/circle.noise-sweep.csv"));
        let svg = read("one/circle.noise-sweep.svg");
        assert_eq!(roxmltree::Document::parse(&svg).expect("XML").root_element().tag_name().name(), "svg");
        let info = synseek::io::record::inspect(&dir.path().join("one/circle.noise-sweep.rrd")).expect("decodes");
        assert!(info.entity("/delta-0_01/q").is_some(), "the run of the narrowest delta is recorded");
        let v: serde_json::Value = serde_json::from_str(&read("one/circle.noise-sweep.json")).unwrap();
        assert_eq!(v["cells"].as_array().unwrap().len(), 4);
        assert_eq!(v["runs"].as_array().unwrap().len(), 12);
    }
}
