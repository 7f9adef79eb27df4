//! The five figure scenarios' summaries for seeds 1..3, bit for bit, against a file written before
//! the library's redesign (`tests/golden/summaries.json`). Only the wall-clock times are left out.
//! A change that moves these numbers must update the file, and say why in its commit message:
//! `SYNSEEK_WRITE_GOLDEN=1 cargo test --release --test integration golden` writes it from the
//! code (whole, through a temporary file), then compares as always.

use serde_json::Value;

/// The summaries without their wall-clock times (the only field that is not a function of the
/// scenario and its seed).
fn without_wall_time(mut v: Value) -> Value {
    if let Some(runs) = v.get_mut("runs").and_then(Value::as_array_mut) {
        for r in runs {
            r.as_object_mut().unwrap().remove("wall_seconds");
        }
    }
    v
}

/// The five figure scenarios' summaries for seeds 1..3 as this code computes them, by key
/// `<scenario>/seed-<k>` (wall-clock times included).
fn summaries() -> serde_json::Map<String, Value> {
    let mut out = serde_json::Map::new();
    for seed in 1..=3u64 {
        let selection = synseek::simulation::scenario::Selection { names: ["circle", "sphere", "so3", "holonomic", "nonholonomic"].map(String::from).to_vec(), seed: Some(seed), ..Default::default() };
        let prepared = synseek::app::run::prepare_all(&selection).unwrap();
        let outputs = synseek::app::run::simulate_all(&prepared);
        for (p, outs) in prepared.iter().zip(&outputs) {
            out.insert(format!("{}/seed-{seed}", p.name()), serde_json::to_value(synseek::app::run::scenario_summary(p, outs)).unwrap());
        }
    }
    out
}

#[test]
fn the_five_examples_summaries_for_seeds_1_to_3_are_unchanged() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/golden/summaries.json");
    let now = summaries();
    if std::env::var_os("SYNSEEK_WRITE_GOLDEN").is_some() {
        let text = serde_json::to_string_pretty(&Value::Object(now.clone())).unwrap() + "\n";
        synseek::io::files::write_atomically(std::path::Path::new(path), text.as_bytes()).unwrap();
    }
    let text = std::fs::read_to_string(path).unwrap();
    let golden: serde_json::Map<String, Value> = serde_json::from_str(&text).unwrap();
    assert_eq!(golden.len(), 15);
    assert_eq!(now.len(), 15);
    for (key, summary) in now {
        let then = without_wall_time(golden.get(&key).unwrap_or_else(|| panic!("{key} is not in the golden file")).clone());
        assert_eq!(without_wall_time(summary), then, "{key} differs from the golden file");
    }
}
