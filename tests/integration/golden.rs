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

/// The summaries of seeds 1..3 as the golden file holds them (wall-clock times included, as
/// before; the comparison leaves them out).
fn write_golden(path: &std::path::Path) {
    let mut out = serde_json::Map::new();
    for seed in 1..=3u64 {
        let selection = synseek::scenario::Selection {
            names: ["circle", "sphere", "so3", "holonomic", "nonholonomic"].map(String::from).to_vec(),
            seed: Some(seed),
            ..Default::default()
        };
        let prepared = synseek::run::prepare_all(&selection).unwrap();
        let outputs = synseek::run::simulate_all(&prepared);
        for (p, outs) in prepared.iter().zip(&outputs) {
            out.insert(format!("{}/seed-{seed}", p.name()), serde_json::to_value(synseek::run::scenario_summary(p, outs)).unwrap());
        }
    }
    let text = serde_json::to_string_pretty(&Value::Object(out)).unwrap() + "\n";
    synseek::files::write_atomically(path, text.as_bytes()).unwrap();
}

#[test]
fn the_five_examples_summaries_for_seeds_1_to_3_are_unchanged() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/golden/summaries.json");
    if std::env::var_os("SYNSEEK_WRITE_GOLDEN").is_some() {
        write_golden(std::path::Path::new(path));
    }
    let text = std::fs::read_to_string(path).unwrap();
    let golden: serde_json::Map<String, Value> = serde_json::from_str(&text).unwrap();
    assert_eq!(golden.len(), 15);
    for seed in 1..=3u64 {
        let selection = synseek::scenario::Selection {
            names: ["circle", "sphere", "so3", "holonomic", "nonholonomic"].map(String::from).to_vec(),
            seed: Some(seed),
            ..Default::default()
        };
        let prepared = synseek::run::prepare_all(&selection).unwrap();
        let outputs = synseek::run::simulate_all(&prepared);
        for (p, outs) in prepared.iter().zip(&outputs) {
            let now = without_wall_time(serde_json::to_value(synseek::run::scenario_summary(p, outs)).unwrap());
            let key = format!("{}/seed-{seed}", p.name());
            let then = without_wall_time(golden[&key].clone());
            assert_eq!(now, then, "{key} differs from the golden file");
        }
    }
}
