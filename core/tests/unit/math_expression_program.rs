//! The tests of `math::expression::program` (src/math/expression/program.rs), from outside the crate: they use its public API (and `synseek_core::internals`).

use nalgebra::SVector;
use num_dual::DualSVec64;
use std::collections::BTreeMap;
use synseek_core::error::InputError;

use synseek_core::internals::Step;
use synseek_core::math::expression::program::*;

fn set(texts: &[&str], n: usize, defs: &[(&str, &str)]) -> Result<Set, InputError> {
    let constants: BTreeMap<String, f64> = [("k".to_string(), 0.5)].into();
    let definitions: BTreeMap<String, String> = defs.iter().map(|(a, b)| (a.to_string(), b.to_string())).collect();
    let points: BTreeMap<String, Vec<f64>> = [("target".to_string(), (0..n).map(|i| i as f64 + 1.0).collect()), ("p0".to_string(), vec![0.0; n])].into();
    let names = Names { coordinates: n, constants: &constants, definitions: &definitions, points: &points, definitions_key: "system.define" };
    Set::compile(names, &texts.iter().enumerate().map(|(i, t)| (format!("system.V[{i}]"), t.to_string())).collect::<Vec<_>>())
}

/// Values against the same formulas written in Rust, at points of no special kind.
#[test]
fn values_are_the_closed_forms() {
    let s = set(&["1 - p2", "sin(p1)^2 + cos(p1)^2", "2^3^2", "-p1^2", "atan2(p2, p1) / pi", "k * W + min(p1, p2)", "pow(p2, 1.5) + exp(ln(3))"], 2, &[("W", "1 - p2")]).unwrap();
    let p = [0.3, 0.8];
    let want = [0.2, 1.0, 512.0, -0.09, 0.8f64.atan2(0.3) / std::f64::consts::PI, 0.5 * 0.2 + 0.3, 0.8f64.powf(1.5) + 3.0];
    let mut got = [0.0; 7];
    s.eval_into(&p, &mut got);
    for (i, (g, w)) in got.iter().zip(want).enumerate() {
        assert!((g - w).abs() < 1e-15, "{g} vs {w}");
        assert_eq!(s.eval(&p, i), *g, "one expression alone gives what the whole set does");
    }
}

/// The gradient by dual numbers of a compiled expression against the derivative worked out
/// by hand, and against central differences.
#[test]
fn dual_numbers_give_the_gradient() {
    let s = set(&["W * exp(p2) + p1 / (1 + p2^2)"], 2, &[("W", "sin(p1) * p2")]).unwrap();
    let p = SVector::<f64, 2>::new(0.4, -0.7);
    let g = num_dual::gradient(|x: SVector<DualSVec64<2>, 2>| s.eval(x.as_slice(), 0), &p).1;
    let (x, y) = (p[0], p[1]);
    let dx = x.cos() * y * y.exp() + 1.0 / (1.0 + y * y);
    let dy = x.sin() * y.exp() * (1.0 + y) - x * 2.0 * y / (1.0 + y * y).powi(2);
    assert!((g[0] - dx).abs() < 1e-14 && (g[1] - dy).abs() < 1e-14, "{g:?} vs ({dx}, {dy})");
    let h = 1e-6;
    let fd = (s.eval(&[x, y + h], 0) - s.eval(&[x, y - h], 0)) / (2.0 * h);
    assert!((fd - dy).abs() < 1e-8);
    let mut r = [0.0; 2];
    let value = s.value_and_gradient(p.as_slice(), 0, &mut r);
    assert_eq!(value, s.eval(p.as_slice(), 0));
    assert!((r[0] - dx).abs() < 1e-14 && (r[1] - dy).abs() < 1e-14, "reverse sweep {r:?} vs ({dx}, {dy})");
}

/// The reverse sweep's chain rule, operation by operation, against forward-mode dual
/// numbers (num-dual's own derivatives of each function) and central differences, at
/// points inside every function's domain; and a set whose earlier expression is not
/// differentiable where a later one is.
#[test]
fn the_reverse_sweep_agrees_with_dual_numbers_for_every_operation() {
    let texts = [
        "sin(p1 * p2) + cos(p2) - tan(p3)",
        "asin(p1) * acos(p3) + atan(p2 / p3)",
        "sinh(p1) + cosh(p2) * tanh(p3)",
        "exp(p1 * p3) / ln(p2) + sqrt(p2 + p3)",
        "abs(p1 - p3) + abs(p3 - p1) + p2^3 - p1^-2 + p3^0",
        "pow(p2, p3) + p2^p1 + 2^p3 + p2 ^ 2.5",
        "atan2(p1, p3) + atan2(p3, -p2)",
        "min(p1, p2) * max(p2, p3) - min(p3, 1) * max(p1, -1)",
        "-(p1 * p2 - p3) / (p2 * p1 + p3^2)",
    ];
    let s = set(&texts, 3, &[]).unwrap();
    for p in [[0.3, 1.7, 0.6], [-0.45, 2.2, 0.15], [0.7, 1.1, -0.4]] {
        let x = SVector::<f64, 3>::from(p);
        for (i, text) in texts.iter().enumerate() {
            let dual = num_dual::gradient(|y: SVector<DualSVec64<3>, 3>| s.eval(y.as_slice(), i), &x).1;
            let mut reverse = [0.0; 3];
            s.value_and_gradient(&p, i, &mut reverse);
            for j in 0..3 {
                assert!((reverse[j] - dual[j]).abs() < 1e-12 * (1.0 + dual[j].abs()), "`{text}` at {p:?}, d/dp{}: {} vs {}", j + 1, reverse[j], dual[j]);
                let (mut a, mut b) = (p, p);
                a[j] += 1e-6;
                b[j] -= 1e-6;
                let fd = (s.eval(&a, i) - s.eval(&b, i)) / 2e-6;
                assert!((reverse[j] - fd).abs() < 1e-6 * (1.0 + fd.abs()), "`{text}` at {p:?} against differences: {} vs {fd}", reverse[j]);
            }
        }
    }
    let s = set(&["sqrt(p1)", "p1 + p2"], 2, &[]).unwrap();
    let mut g = [0.0; 2];
    s.value_and_gradient(&[0.0, 1.0], 1, &mut g);
    assert_eq!(g, [1.0, 1.0]);
}

/// Numbers fold, integer powers stay exact, and a step written twice (a product either way
/// round, a definition used by two expressions) is on the tape once.
#[test]
fn constants_fold_and_shared_steps_are_computed_once() {
    let s = set(&["2 * pi * 3", "p1^2"], 1, &[]).unwrap();
    assert_eq!(s.steps(), vec![Step::Const(2.0 * std::f64::consts::PI * 3.0), Step::Coord(0), Step::PowI(1, 2)]);
    assert_eq!(s.eval(&[0.1], 1), 0.1 * 0.1);
    let s = set(&["sin(a) * p2", "p2 * sin(a) + 1"], 2, &[("a", "p1 / 2")]).unwrap();
    // p1, 2, p1 / 2, sin, p2, the product, 1, the sum.
    assert_eq!(s.steps().len(), 8, "{:?}", s.steps());
    let mut out = [0.0; 2];
    s.eval_into(&[0.6, 0.9], &mut out);
    assert_eq!(out, [0.3f64.sin() * 0.9, 0.3f64.sin() * 0.9 + 1.0]);
}

/// Vectors: the state `p` and the named points, entry by entry with numbers broadcast, and
/// the reductions that make one number of them, against the sums written out.
#[test]
fn vectors_reduce_to_the_sums_written_out() {
    let s = set(&["sum((p - target)^2)", "dot(p, target) / norm(p)", "sum(2 * v) - sum(p)", "sum(k)"], 3, &[("v", "sin(p) + 1")]).unwrap();
    let p: [f64; 3] = [0.3, -0.8, 0.5];
    let (t, mut got): ([f64; 3], _) = ([1.0, 2.0, 3.0], [0.0; 4]);
    s.eval_into(&p, &mut got);
    let norm = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
    let want = [
        (p[0] - t[0]).powi(2) + (p[1] - t[1]).powi(2) + (p[2] - t[2]).powi(2),
        (p[0] * t[0] + p[1] * t[1] + p[2] * t[2]) / norm,
        (2.0 * (p[0].sin() + 1.0) + 2.0 * (p[1].sin() + 1.0) + 2.0 * (p[2].sin() + 1.0)) - (p[0] + p[1] + p[2]),
        0.5,
    ];
    for (g, w) in got.iter().zip(want) {
        assert!((g - w).abs() < 1e-15, "{g} vs {w}");
    }
    let mut g = [0.0; 3];
    s.value_and_gradient(&p, 0, &mut g);
    assert_eq!(g, [2.0 * (p[0] - 1.0), 2.0 * (p[1] - 2.0), 2.0 * (p[2] - 3.0)]);
    let e = set(&["p - target"], 3, &[]).unwrap_err();
    assert!(e.message.contains("is a vector of 3 numbers") && e.message.contains("sum(...)"), "{e}");
    let e = set(&["sum(p * v)"], 3, &[("v", "p1 + 1")]).unwrap();
    assert_eq!(e.len(), 1, "a number times a vector is a vector");
    let t2 = set(&["dot(p, target)", "norm(p - p0)"], 2, &[]).unwrap();
    assert_eq!(t2.eval(&[0.5, 0.25], 0), 0.5 + 0.5);
    assert_eq!(t2.eval(&[0.6, 0.8], 1), 1.0, "p0 is the point, not a coordinate");
}

#[test]
fn refusals_name_the_key_the_text_and_the_position() {
    let e = set(&["1 - p3"], 2, &[]).unwrap_err();
    assert_eq!(e.context, "system.V[0]");
    assert!(e.message.contains("`p3` is not a coordinate: the state has p1..p2") && e.message.contains("at character 5 of `1 - p3`"), "{e}");
    let e = set(&["q + 1"], 2, &[]).unwrap_err();
    assert!(e.message.contains("unknown name `q`") && e.message.contains("p1..p2, p (the state, a vector), pi, p0 (a vector), target (a vector), k"), "{e}");
    let e = set(&["sinus(p1)"], 2, &[]).unwrap_err();
    assert!(e.message.contains("unknown function `sinus`"), "{e}");
    let e = set(&["atan2(p1)"], 2, &[]).unwrap_err();
    assert!(e.message.contains("takes 2 argument(s), got 1"), "{e}");
    let e = set(&["A + 1"], 2, &[("A", "B * 2"), ("B", "A - 1")]).unwrap_err();
    assert!(e.context.starts_with("system.define.") && e.message.contains("in a circle (A -> B -> A)"), "{e}");
    let e = set(&["A"], 2, &[("A", "p1 +")]).unwrap_err();
    assert_eq!(e.context, "system.define.A", "{e}");
    let e = set(&["p00"], 2, &[]).unwrap_err();
    assert!(e.message.contains("`p00` is not a coordinate"), "{e}");
}

#[test]
fn a_value_that_is_not_finite_at_the_start_is_found_where_it_is() {
    let s = set(&["p1 + 1 / (p2 - 1)"], 2, &[]).unwrap();
    let e = s.check_finite_at(&[0.0, 1.0], "p0").unwrap_err();
    assert!(e.message.contains("a division by zero") && e.message.contains("at character 8"), "{e}");
    assert!(s.check_finite_at(&[0.0, 0.5], "p0").is_ok());
    let s = set(&["W"], 1, &[("W", "ln(p1)")]).unwrap();
    let e = s.check_finite_at(&[0.0], "p0").unwrap_err();
    assert!(e.context == "system.define.W" && e.message.contains("the logarithm of 0"), "{e}");
    // Numbers alone whose value is not finite stay steps, so that the cause is named.
    let s = set(&["p1 + ln(-1)"], 1, &[]).unwrap();
    let e = s.check_finite_at(&[0.5], "p0").unwrap_err();
    assert!(e.message.contains("the logarithm of -1") && e.message.contains("at character 6"), "{e}");
}
