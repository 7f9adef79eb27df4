//! The tests of `simulation::scenario::overrides` (src/simulation/scenario/overrides.rs), from outside the crate: they use its public API (and `synseek_core::internals`).

use synseek_core::simulation::scenario::overrides::*;

#[test]
fn sets_nested_values_with_toml_types() {
    let mut t: toml::Table = "a = 1\n[b]\nc = 2.0".parse().unwrap();
    apply_overrides(&mut t, &["a=3".into(), "b.c=[1, 2]".into(), "d=flow".into()]).unwrap();
    assert_eq!(t["a"].as_integer(), Some(3));
    assert_eq!(t["b"]["c"].as_array().map(|a| a.len()), Some(2));
    assert_eq!(t["d"].as_str(), Some("flow"));
    assert!(apply_overrides(&mut t, &["novalue".into()]).is_err());
    assert!(apply_overrides(&mut t, &["a.x=1".into()]).is_err());
}

#[test]
fn a_table_value_is_merged_into_its_table() {
    let mut t: toml::Table = "[p]\namplitude = 3.0\nradius = 0.3".parse().unwrap();
    apply_overrides(&mut t, &["p={amplitude = 0}".into()]).unwrap();
    assert_eq!(t["p"]["amplitude"].as_integer(), Some(0));
    assert_eq!(t["p"]["radius"].as_float(), Some(0.3), "the radius is kept");
    let mut t: toml::Table = "[o]\nshape = \"disk\"\nradius = 1.0".parse().unwrap();
    apply_overrides(&mut t, &["o={shape = \"box\", half_extents = [1, 2]}".into()]).unwrap();
    assert!(t["o"].get("radius").is_none(), "another variant replaces the table: {t}");
}

#[test]
fn deep_keys_deep_values_line_breaks_and_huge_integers_are_refused() {
    let mut t = toml::Table::new();
    let deep_key = format!("{}=1", vec!["a"; 5000].join("."));
    assert!(apply_overrides(&mut t, &[deep_key]).unwrap_err().message.contains("dotted parts"));
    let deep_value = format!("x={}1{}", "[".repeat(5000), "]".repeat(5000));
    assert!(apply_overrides(&mut t, &[deep_value]).unwrap_err().message.contains("nested"));
    let e = apply_overrides(&mut t, &["epsilon=0.28\ngamma=1e9".into()]).unwrap_err();
    assert!(e.message.contains("line break"), "{e}");
    let e = apply_overrides(&mut t, &["seed=18446744073709551615".into()]).unwrap_err();
    assert!(e.message.contains("2^63"), "{e}");
    assert!(t.is_empty(), "nothing was set");
    // A bracket inside a string does not count.
    apply_overrides(&mut t, &[format!("name=\"{}\"", "[".repeat(100))]).unwrap();
}
