//! The tests of `math::expression::parse` (src/math/expression/parse.rs), from outside the crate: they use its public API (and `synseek_core::internals`).

use synseek_core::math::expression::parse::*;

/// The tree with every operation in parentheses.
fn show(a: &Ast) -> String {
    match a {
        Ast::Number(x) => format!("{x}"),
        Ast::Name { name, .. } => name.clone(),
        Ast::Neg(i) => format!("(-{})", show(i)),
        Ast::Binary { op, left, right, .. } => format!("({} {op} {})", show(left), show(right)),
        Ast::Call { name, args, .. } => format!("{name}({})", args.iter().map(show).collect::<Vec<_>>().join(", ")),
    }
}

#[test]
fn precedence_and_associativity_are_the_usual_ones() {
    for (text, tree) in [
        ("1 + 2 * 3", "(1 + (2 * 3))"),
        ("1 - 2 - 3", "((1 - 2) - 3)"),
        ("8 / 4 / 2", "((8 / 4) / 2)"),
        ("2^3^2", "(2 ^ (3 ^ 2))"),
        ("-2^2", "(-(2 ^ 2))"),
        ("2^-1", "(2 ^ (-1))"),
        ("-a * b", "((-a) * b)"),
        ("atan2(p2, p1 + 1) * (x - y)", "(atan2(p2, (p1 + 1)) * (x - y))"),
        ("1.5e-3", "0.0015"),
        (".5", "0.5"),
    ] {
        assert_eq!(show(&parse(text).unwrap()), tree, "{text}");
    }
    let Ast::Binary { at, .. } = parse("p1 / p2").unwrap() else { panic!("a division") };
    assert_eq!(at, 3, "the operator's position");
}

#[test]
fn faults_are_found_where_they_are() {
    for (text, at, words) in [
        ("1 +", 3, "ends where a value"),
        ("(1 + 2", 6, "to close the `(` at 0"),
        ("1 2", 2, "after a complete expression"),
        ("sin(1,", 6, "ends where a value"),
        ("2 * $x", 4, "`$` is not part"),
        ("", 0, "empty"),
        ("1..2", 0, "not a number"),
        ("*3", 0, "`*` where a value"),
    ] {
        let e = parse(text).unwrap_err();
        assert_eq!(e.at, at, "{text}: {e:?}");
        assert!(e.message.contains(words), "{text}: {}", e.message);
    }
}

#[test]
fn nesting_is_bounded() {
    let deep = format!("{}1{}", "(".repeat(200), ")".repeat(200));
    assert!(parse(&deep).unwrap_err().message.contains("nested more than"));
    let minus = format!("{}1", "-".repeat(200));
    assert!(parse(&minus).unwrap_err().message.contains("nested more than"));
    assert!(parse(&"1+".repeat(3000)).unwrap_err().message.contains("more than 4096"));
}
