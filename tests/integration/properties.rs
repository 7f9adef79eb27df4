//! Property tests of scenario parsing and validation: whatever a user writes, in `--set` overrides
//! of the built-in scenarios or in a scenario file, synseek either prepares it (and, when that is
//! cheap, runs it) or refuses it with an `InputError` that names where; it never panics. Case
//! counts are modest so the suite stays fast; `PROPTEST_CASES` raises them for a longer hunt.

use proptest::prelude::*;
use proptest::test_runner::Config;
use synseek::simulation::scenario::{self, Prepared};

/// Every key a scenario file has, dotted for tables, plus the obstacle's, in the `[system]` table and
/// at the top level where older files wrote them.
const KEYS: &[&str] = &[
    "name",
    "description",
    "example",
    "controllers",
    "gamma",
    "kappa",
    "epsilon",
    "delta",
    "periods",
    "eta0",
    "chi_1",
    "chi_2",
    "t_0",
    "theta0",
    "schedule",
    "t_end",
    "seed",
    "tolerance",
    "q0",
    "p0",
    "target",
    "target_perp",
    "weights",
    "obstacle",
    "vehicle_radius",
    "psi0",
    "perturbation",
    "perturbation.amplitude",
    "perturbation.radius",
    "perturbation.toward",
    "solver",
    "solver.steps_per_period",
    "solver.smooth_step",
    "solver.samples_per_second",
    "solver.j_max",
    "solver.zeno_jumps",
    "solver.zeno_window",
    "solver.priority",
    "obstacle.shape",
    "obstacle.center",
    "obstacle.radius",
    "obstacle.half_extents",
    "obstacle.rotation",
    "obstacle.points",
    "obstacle.parts",
    "system",
    "system.p0",
    "system.target",
    "system.target_perp",
    "system.weights",
    "system.obstacle",
    "system.obstacle.radius",
    "system.vehicle_radius",
    "system.psi0",
];

/// The fields that take one positive number.
const NUMERIC: &[&str] = &[
    "gamma",
    "kappa",
    "epsilon",
    "delta",
    "chi_1",
    "chi_2",
    "t_0",
    "tolerance",
    "vehicle_radius",
    "perturbation.amplitude",
    "perturbation.radius",
    "solver.steps_per_period",
    "solver.smooth_step",
    "solver.samples_per_second",
    "solver.zeno_window",
];

/// Words that mean something to some field, so that random values are sometimes nearly right.
const WORDS: &[&str] =
    &["flow", "jump", "hybrid", "nonhybrid", "averaged", "synergistic", "disk", "box", "convex_polygon", "compound", "circle", "sphere", "so3", "holonomic", "nonholonomic", "", "nan", "x y", "é"];

/// Floats of every kind: arbitrary bit patterns (NaN, infinities, subnormals), moderate values, and
/// the edges of the checks.
fn float() -> impl Strategy<Value = f64> {
    prop_oneof![
        3 => any::<f64>(),
        4 => -10.0..10.0f64,
        3 => prop::sample::select(vec![
            0.0, -0.0, 1.0, -1.0, 0.5, 0.25, 2.0, 1e-300, 1e300, 1e-9, 1e9, f64::MAX, f64::MIN_POSITIVE, 5e-324, 16.0,
            15.999, 1e5, 1e7, f64::NAN, f64::INFINITY, f64::NEG_INFINITY,
        ]),
    ]
}

fn leaf() -> BoxedStrategy<toml::Value> {
    prop_oneof![
        6 => float().prop_map(toml::Value::Float),
        2 => (-3i64..20).prop_map(toml::Value::Integer),
        1 => any::<i64>().prop_map(toml::Value::Integer),
        1 => any::<bool>().prop_map(toml::Value::Boolean),
        2 => prop::sample::select(WORDS).prop_map(|w| toml::Value::String(w.to_string())),
        1 => ".{0,12}".prop_map(toml::Value::String),
    ]
    .boxed()
}

/// Any TOML value: leaves, arrays (mostly of numbers, as most fields are) and inline tables.
fn value() -> impl Strategy<Value = toml::Value> {
    leaf().prop_recursive(3, 32, 10, |inner| {
        prop_oneof![
            3 => prop::collection::vec(float().prop_map(toml::Value::Float), 0..10).prop_map(toml::Value::Array),
            2 => prop::collection::vec(inner.clone(), 0..6).prop_map(toml::Value::Array),
            1 => prop::collection::btree_map(key_part(), inner, 0..4).prop_map(|m| toml::Value::Table(m.into_iter().collect())),
        ]
    })
}

/// An obstacle table of any shape with arbitrary numbers (the vehicles' geometry goes to parry).
fn obstacle() -> impl Strategy<Value = toml::Value> {
    let f = || float().prop_map(toml::Value::Float);
    let point = || prop::collection::vec(float(), 2).prop_map(|v| toml::Value::Array(v.into_iter().map(toml::Value::Float).collect()));
    let part = prop_oneof![
        (point(), f()).prop_map(|(c, r)| table("disk", [("center", c), ("radius", r)])),
        (point(), point(), f()).prop_map(|(c, h, r)| table("box", [("center", c), ("half_extents", h), ("rotation", r)])),
        prop::collection::vec(point(), 0..7).prop_map(|p| table("convex_polygon", [("points", toml::Value::Array(p))])),
    ];
    prop_oneof![
        3 => part.clone(),
        1 => prop::collection::vec(part, 0..4).prop_map(|parts| table("compound", [("parts", toml::Value::Array(parts))])),
    ]
}

/// `{ shape = "<shape>", <fields> }`.
fn table<const K: usize>(shape: &str, fields: [(&str, toml::Value); K]) -> toml::Value {
    let mut t = toml::Table::new();
    t.insert("shape".into(), toml::Value::String(shape.into()));
    for (k, v) in fields {
        t.insert(k.into(), v);
    }
    toml::Value::Table(t)
}

fn key_part() -> impl Strategy<Value = String> {
    "[a-z_]{1,8}"
}

/// Mostly the scenario's own keys, sometimes an unknown or nested one.
fn key() -> impl Strategy<Value = String> {
    prop_oneof![
        8 => prop::sample::select(KEYS).prop_map(str::to_string),
        1 => key_part(),
        1 => (prop::sample::select(KEYS), key_part()).prop_map(|(a, b)| format!("{a}.{b}")),
    ]
}

/// A `--set` override: a key and a value written as TOML, or as raw text (which `--set` takes as a
/// string when it is not TOML).
fn set() -> impl Strategy<Value = (String, String)> {
    let text = prop_oneof![
        6 => value().prop_map(|v| v.to_string()),
        1 => obstacle().prop_map(|v| v.to_string()),
        1 => ".{0,16}",
    ];
    (key(), text)
}

fn builtin() -> impl Strategy<Value = &'static str> {
    prop::sample::select(scenario::builtin_names())
}

/// Runs every controller of `p` if it costs little (a short horizon, few steps and samples), so
/// that accepted values are also simulated without panicking.
fn run_if_cheap(p: &Prepared) {
    let c = &p.config;
    let s = &p.settings;
    let cheap = c.t_end <= 1.0 && c.t_end / s.solver.step <= 2e4 && c.t_end / s.smooth_step <= 2e4 && c.t_end * c.solver.samples_per_second <= 2e4;
    if cheap {
        for &law in &c.controllers {
            let out = p.run(law);
            assert!(!out.trace.is_empty(), "{law}: a run records at least its start");
        }
    }
}

/// 192 cases per property (about a second in all), or `PROPTEST_CASES`.
fn config() -> Config {
    let cases = std::env::var("PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(192);
    Config { cases, failure_persistence: None, ..Config::default() }
}

proptest! {
    #![proptest_config(config())]

    /// One to three overrides of a built-in scenario: prepared, or refused naming the scenario and
    /// (for a single override of a known key) the field or what is wrong with it.
    #[test]
    fn overrides_of_builtin_scenarios_never_panic(name in builtin(), sets in prop::collection::vec(set(), 1..4)) {
        // A short horizon first, so that most accepted cases run; a random t_end overrides it.
        let mut all = vec!["t_end=0.3".to_string()];
        all.extend(sets.iter().map(|(k, v)| format!("{k}={v}")));
        match scenario::load(Some(name), None, &all).and_then(scenario::prepare) {
            Ok(p) => run_if_cheap(&p),
            Err(e) => {
                let text = e.to_string();
                prop_assert!(!e.message.is_empty(), "{text}");
                if !e.context.starts_with("--set") {
                    prop_assert!(e.context.starts_with(&format!("built-in scenario {name}")), "{text}");
                }
                if let [(key, _)] = sets.as_slice() {
                    let top = key.split('.').next().unwrap();
                    let leaf = key.rsplit('.').next().unwrap();
                    if top != "example" {
                        prop_assert!(text.contains(top) || text.contains(leaf), "--set {key}: {text}");
                    }
                }
            }
        }
    }

    /// Positive values over six decades for the numeric fields, most of them accepted: odd but
    /// valid combinations are run (a random value of any kind is mostly refused).
    #[test]
    fn plausible_numbers_for_the_numeric_fields_run_or_are_refused(
        name in builtin(),
        sets in prop::collection::vec((prop::sample::select(NUMERIC), -3.0..3.0f64), 1..5),
    ) {
        let mut all = vec!["t_end=0.3".to_string()];
        all.extend(sets.iter().map(|(k, e)| format!("{k}={:?}", 10f64.powf(*e))));
        match scenario::load(Some(name), None, &all).and_then(scenario::prepare) {
            Ok(p) => run_if_cheap(&p),
            Err(e) => prop_assert!(!e.message.is_empty() && e.context.starts_with(&format!("built-in scenario {name}")), "{e}"),
        }
    }

    /// The vehicles around obstacles of any shape and size.
    #[test]
    fn vehicles_around_arbitrary_obstacles_never_panic(name in prop::sample::select(vec!["holonomic", "nonholonomic"]), shape in obstacle()) {
        let sets = vec!["t_end=0.3".to_string(), format!("obstacle={shape}")];
        match scenario::load(Some(name), None, &sets).and_then(scenario::prepare) {
            Ok(p) => run_if_cheap(&p),
            Err(e) => prop_assert!(e.to_string().contains("obstacle") || e.context.ends_with("p0") || e.context.ends_with("target"), "{e}"),
        }
    }

    /// Arbitrary text as a scenario file.
    #[test]
    fn arbitrary_text_files_never_panic(text in prop_oneof![".{0,200}", prop::collection::vec((key(), value()), 0..8).prop_map(|kv| {
        kv.into_iter().map(|(k, v)| format!("{k} = {v}\n")).collect::<String>()
    })]) {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("s.toml");
        std::fs::write(&path, &text).unwrap();
        match scenario::load(None, Some(&path), &[]).and_then(scenario::prepare) {
            Ok(p) => run_if_cheap(&p),
            Err(e) => prop_assert!(e.context.starts_with(&path.display().to_string()), "{e}"),
        }
    }

    /// A built-in scenario's file with some keys removed and some replaced or added.
    #[test]
    fn mutated_scenario_files_never_panic(
        name in builtin(),
        remove in prop::collection::vec(prop::sample::select(KEYS), 0..4),
        insert in prop::collection::vec((key_part(), value()), 0..3),
        replace in prop::collection::vec((prop::sample::select(KEYS), value()), 0..3),
    ) {
        let mut table = scenario::Registry::builtin().scenario_table(name).unwrap();
        table.insert("t_end".into(), toml::Value::Float(0.3));
        for k in &remove {
            table.remove(*k);
        }
        for (k, v) in insert.iter().cloned().chain(replace.iter().map(|(k, v)| (k.to_string(), v.clone()))) {
            if !k.contains('.') {
                table.insert(k, v);
            }
        }
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join(format!("{name}.toml"));
        std::fs::write(&path, toml::to_string(&table).unwrap()).unwrap();
        match scenario::load(None, Some(&path), &[]).and_then(scenario::prepare) {
            Ok(p) => run_if_cheap(&p),
            Err(e) => prop_assert!(e.context.starts_with(&path.display().to_string()), "{e}"),
        }
    }
}

/// Errors in a file name the field, even when the deserialiser alone would not say which.
#[test]
fn type_errors_name_the_field() {
    for (set, field) in [("gamma=\"x\"", "gamma"), ("solver.j_max=-1", "solver.j_max"), ("perturbation.radius=[1]", "perturbation.radius"), ("seed=1.5", "seed"), ("theta0=[300]", "theta0")] {
        let e = scenario::load(Some("circle"), None, &[set.to_string()]).unwrap_err();
        assert!(e.context.ends_with(field), "--set {set}: {e}");
    }
}

/// The values that used to hang, exhaust memory or panic are refused, naming the field and range.
#[test]
fn values_that_would_hang_or_exhaust_memory_are_refused() {
    for (set, field, needle) in [
        ("solver.zeno_jumps=9223372036854775807", "solver.zeno_jumps", "2..=1000000"),
        ("t_end=1e15", "solver.samples_per_second", "at most 1e7"),
        ("chi_1=1e12", "chi_1", "at most 1e6"),
        ("epsilon=1e-200", "epsilon", "finite number > 0"),
        ("epsilon=1e200", "epsilon", "finite number > 0"),
        ("solver.steps_per_period=1e300", "solver.steps_per_period", "at most 1e9"),
        ("solver.smooth_step=1e-300", "solver.smooth_step", "at most 1e9"),
        ("solver.samples_per_second=1e-320", "solver.samples_per_second", "not a finite number"),
        ("periods=[1e-300]", "solver.steps_per_period", "at most 1e9"),
        ("controllers=[\"hybrid\", \"hybrid\"]", "controllers", "appears twice"),
    ] {
        let e = scenario::load(Some("circle"), None, &[set.to_string()]).and_then(scenario::prepare).unwrap_err();
        assert!(e.context.ends_with(field) && e.message.contains(needle), "--set {set}: {e}");
        assert!(!e.message.contains("00000000000"), "numbers in exponent form: {e}");
    }
}
