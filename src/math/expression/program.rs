//! A parsed expression with its names resolved, compiled to a postfix program over any
//! `RealField` scalar. A [`Set`] holds the expressions of one part of a system (the plant's b_i,
//! or W and the V_q) with the definitions they use, each definition computed once per point.

use std::collections::BTreeMap;

use nalgebra::RealField;
use smallvec::SmallVec;

use super::{Ast, ExprError, parse};
use crate::error::InputError;

/// A function of one argument.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum F1 {
    Sin,
    Cos,
    Tan,
    Asin,
    Acos,
    Atan,
    Sinh,
    Cosh,
    Tanh,
    Exp,
    Ln,
    Sqrt,
    Abs,
}

/// A function of two arguments.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum F2 {
    Atan2,
    Min,
    Max,
    Pow,
}

/// The functions an expression may call, by name, with their arity.
const FUNCTIONS: [(&str, Func); 18] = [
    ("sin", Func::One(F1::Sin)),
    ("cos", Func::One(F1::Cos)),
    ("tan", Func::One(F1::Tan)),
    ("asin", Func::One(F1::Asin)),
    ("acos", Func::One(F1::Acos)),
    ("atan", Func::One(F1::Atan)),
    ("sinh", Func::One(F1::Sinh)),
    ("cosh", Func::One(F1::Cosh)),
    ("tanh", Func::One(F1::Tanh)),
    ("exp", Func::One(F1::Exp)),
    ("ln", Func::One(F1::Ln)),
    ("log", Func::One(F1::Ln)),
    ("sqrt", Func::One(F1::Sqrt)),
    ("abs", Func::One(F1::Abs)),
    ("atan2", Func::Two(F2::Atan2)),
    ("min", Func::Two(F2::Min)),
    ("max", Func::Two(F2::Max)),
    ("pow", Func::Two(F2::Pow)),
];

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Func {
    One(F1),
    Two(F2),
}

/// One step of a postfix program.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Op {
    Const(f64),
    /// p_{i+1}.
    Coord(usize),
    /// The value of definition slot k.
    Slot(usize),
    Neg,
    Add,
    Sub,
    Mul,
    Div,
    Pow,
    /// a^k for an integer constant k (what `x^2` compiles to: exact, and cheap for dual numbers).
    PowI(i32),
    F1(F1),
    F2(F2),
}

/// One compiled expression: its postfix steps and where in the text each comes from.
#[derive(Debug, Clone, PartialEq)]
pub struct Program {
    ops: Vec<Op>,
    at: Vec<usize>,
    /// The key and text it was compiled from (for refusals found later, at the start state).
    key: String,
    text: String,
}

/// What names an expression may use: the coordinates p1..pN, `pi`, named constants and named
/// definitions (expressions of their own, which may use one another but not themselves).
#[derive(Debug, Clone, Copy)]
pub struct Names<'a> {
    /// N: the state's coordinates are p1..pN.
    pub coordinates: usize,
    /// Named numbers.
    pub constants: &'a BTreeMap<String, f64>,
    /// Named expressions.
    pub definitions: &'a BTreeMap<String, String>,
    /// The key the definitions are under (`system.define`), for refusals.
    pub definitions_key: &'a str,
}

/// Expressions that share definitions: each definition they use is computed once per point, in
/// an order where each comes after those it uses.
#[derive(Debug, Clone, PartialEq)]
pub struct Set {
    slots: Vec<Program>,
    bodies: Vec<Program>,
}

/// What is compiled while a [`Set`] is built: the definitions' slots so far.
struct Compiler<'a> {
    names: Names<'a>,
    slots: Vec<Program>,
    slot_of: BTreeMap<String, usize>,
    /// Definitions being compiled (a name met again here is a cycle).
    open: Vec<String>,
}

impl Compiler<'_> {
    fn program(&mut self, key: &str, text: &str) -> Result<Program, InputError> {
        let ast = parse(text).map_err(|e| e.refusal(key, text))?;
        let mut p = Program { ops: Vec::new(), at: Vec::new(), key: key.to_string(), text: text.to_string() };
        self.emit(&ast, &mut p).map_err(|e| match e {
            Fault::Here(e) => e.refusal(key, text),
            Fault::Inner(e) => e,
        })?;
        Ok(p)
    }

    fn emit(&mut self, ast: &Ast, p: &mut Program) -> Result<(), Fault> {
        match ast {
            Ast::Number(x) => p.push(Op::Const(*x), 0),
            Ast::Name { name, at } => {
                let op = self.name(name, *at)?;
                p.push(op, *at);
            }
            Ast::Neg(inner) => {
                self.emit(inner, p)?;
                p.push(Op::Neg, 0);
            }
            Ast::Binary { op, at, left, right } => {
                let at = *at;
                self.emit(left, p)?;
                if *op == '^'
                    && let Ast::Number(k) = **right
                    && k.fract() == 0.0
                    && k.abs() <= 64.0
                {
                    p.push(Op::PowI(k as i32), at);
                    return Ok(());
                }
                self.emit(right, p)?;
                let code = match op {
                    '+' => Op::Add,
                    '-' => Op::Sub,
                    '*' => Op::Mul,
                    '/' => Op::Div,
                    _ => Op::Pow,
                };
                p.push(code, at);
            }
            Ast::Call { name, at, args } => {
                let Some(&(_, f)) = FUNCTIONS.iter().find(|(n, _)| n == name) else {
                    let known: Vec<&str> = FUNCTIONS.iter().map(|(n, _)| *n).collect();
                    return Err(Fault::Here(ExprError::at(*at, format!("unknown function `{name}` (the functions are {})", known.join(", ")))));
                };
                let arity = match f {
                    Func::One(_) => 1,
                    Func::Two(_) => 2,
                };
                if args.len() != arity {
                    return Err(Fault::Here(ExprError::at(*at, format!("`{name}` takes {arity} argument(s), got {}", args.len()))));
                }
                for a in args {
                    self.emit(a, p)?;
                }
                p.push(
                    match f {
                        Func::One(g) => Op::F1(g),
                        Func::Two(g) => Op::F2(g),
                    },
                    *at,
                );
            }
        }
        Ok(())
    }

    /// The step that reads `name`: a coordinate, `pi`, a constant or a definition's slot
    /// (compiled here the first time it is met).
    fn name(&mut self, name: &str, at: usize) -> Result<Op, Fault> {
        let n = self.names.coordinates;
        if let Some(k) = name.strip_prefix('p').and_then(|d| d.parse::<usize>().ok()) {
            if (1..=n).contains(&k) && !name.starts_with("p0") {
                return Ok(Op::Coord(k - 1));
            }
            return Err(Fault::Here(ExprError::at(at, format!("`{name}` is not a coordinate: the state has p1..p{n}"))));
        }
        if name == "pi" {
            return Ok(Op::Const(std::f64::consts::PI));
        }
        if let Some(&x) = self.names.constants.get(name) {
            return Ok(Op::Const(x));
        }
        if let Some(&k) = self.slot_of.get(name) {
            return Ok(Op::Slot(k));
        }
        if let Some(text) = self.names.definitions.get(name) {
            if self.open.iter().any(|o| o == name) {
                let chain = self.open.iter().chain(std::iter::once(&name.to_string())).cloned().collect::<Vec<_>>().join(" -> ");
                return Err(Fault::Here(ExprError::at(at, format!("the definitions name one another in a circle ({chain})"))));
            }
            self.open.push(name.to_string());
            let key = format!("{}.{name}", self.names.definitions_key);
            let program = self.program(&key, text).map_err(Fault::Inner)?;
            self.open.pop();
            self.slots.push(program);
            self.slot_of.insert(name.to_string(), self.slots.len() - 1);
            return Ok(Op::Slot(self.slots.len() - 1));
        }
        let mut known = vec![format!("p1..p{n}"), "pi".to_string()];
        known.extend(self.names.constants.keys().cloned());
        known.extend(self.names.definitions.keys().cloned());
        Err(Fault::Here(ExprError::at(at, format!("unknown name `{name}` (the names are {})", known.join(", ")))))
    }
}

/// A fault in this expression (refused with its key and text) or in a definition it uses
/// (already refused with the definition's).
enum Fault {
    Here(ExprError),
    Inner(InputError),
}

impl Program {
    /// Appends a step, folding it into a constant where its operands are constants.
    fn push(&mut self, op: Op, at: usize) {
        let n = self.ops.len();
        let folded = match (op, &self.ops[..]) {
            (Op::Neg | Op::PowI(_) | Op::F1(_), [.., Op::Const(_)]) => Some(1),
            (Op::Add | Op::Sub | Op::Mul | Op::Div | Op::Pow | Op::F2(_), [.., Op::Const(_), Op::Const(_)]) => Some(2),
            _ => None,
        };
        self.ops.push(op);
        self.at.push(at);
        if let Some(k) = folded {
            let start = n - k;
            let value = run::<f64>(&self.ops[start..], &[], &[]);
            self.ops.truncate(start);
            self.at.truncate(start + 1);
            self.ops.push(Op::Const(value));
        }
    }

    /// Its value at p, with the definitions' values `slots`.
    #[inline]
    fn value<T: RealField + Copy>(&self, p: &[T], slots: &[T]) -> T {
        run(&self.ops, p, slots)
    }

    /// The first step whose operands are finite and whose result is not, at p (f64), with
    /// why: where a division by zero or a logarithm of zero at the start is.
    fn fault(&self, p: &[f64], slots: &[f64]) -> Option<(usize, String)> {
        let mut stack: Vec<f64> = Vec::new();
        for (op, &at) in self.ops.iter().zip(&self.at) {
            let arity = match op {
                Op::Const(_) | Op::Coord(_) | Op::Slot(_) => 0,
                Op::Neg | Op::PowI(_) | Op::F1(_) => 1,
                _ => 2,
            };
            let args: Vec<f64> = stack.split_off(stack.len() - arity);
            let v = run::<f64>(&[args.iter().map(|&x| Op::Const(x)).collect::<Vec<_>>(), vec![*op]].concat(), p, slots);
            if !v.is_finite() && args.iter().all(|x| x.is_finite()) {
                let why = match (op, args.as_slice()) {
                    (Op::Div, [_, b]) if *b == 0.0 => "a division by zero".to_string(),
                    (Op::F1(F1::Ln), [a]) if *a <= 0.0 => format!("the logarithm of {a}"),
                    (Op::F1(F1::Sqrt), [a]) if *a < 0.0 => format!("the square root of {a}"),
                    (Op::F1(F1::Asin | F1::Acos), [a]) => format!("asin or acos of {a}, outside [-1, 1]"),
                    (Op::Slot(k), _) => format!("definition {} is {v}", k + 1),
                    _ => format!("a value of {v}"),
                };
                return Some((at, why));
            }
            stack.push(v);
        }
        None
    }
}

/// Runs a postfix program.
#[inline]
fn run<T: RealField + Copy>(ops: &[Op], p: &[T], slots: &[T]) -> T {
    let mut stack: SmallVec<[T; 16]> = SmallVec::new();
    for op in ops {
        let v = match *op {
            Op::Const(c) => nalgebra::convert(c),
            Op::Coord(i) => p[i],
            Op::Slot(k) => slots[k],
            Op::Neg => -stack.pop().expect("an operand"),
            Op::PowI(k) => stack.pop().expect("an operand").powi(k),
            Op::F1(f) => {
                let a = stack.pop().expect("an operand");
                match f {
                    F1::Sin => a.sin(),
                    F1::Cos => a.cos(),
                    F1::Tan => a.tan(),
                    F1::Asin => a.asin(),
                    F1::Acos => a.acos(),
                    F1::Atan => a.atan(),
                    F1::Sinh => a.sinh(),
                    F1::Cosh => a.cosh(),
                    F1::Tanh => a.tanh(),
                    F1::Exp => a.exp(),
                    F1::Ln => a.ln(),
                    F1::Sqrt => a.sqrt(),
                    F1::Abs => a.abs(),
                }
            }
            _ => {
                let b = stack.pop().expect("an operand");
                let a = stack.pop().expect("an operand");
                match *op {
                    Op::Add => a + b,
                    Op::Sub => a - b,
                    Op::Mul => a * b,
                    Op::Div => a / b,
                    Op::Pow | Op::F2(F2::Pow) => a.powf(b),
                    Op::F2(F2::Atan2) => a.atan2(b),
                    Op::F2(F2::Min) => a.min(b),
                    Op::F2(F2::Max) => a.max(b),
                    _ => unreachable!("every step with two operands is matched"),
                }
            }
        };
        stack.push(v);
    }
    stack.pop().expect("a program leaves its value")
}

impl Set {
    /// Compiles `items` (key, text) with `names`; the first fault is the error, naming its key,
    /// its text and its position.
    pub fn compile(names: Names<'_>, items: &[(String, String)]) -> Result<Set, InputError> {
        let mut c = Compiler { names, slots: Vec::new(), slot_of: BTreeMap::new(), open: Vec::new() };
        let bodies = items.iter().map(|(key, text)| c.program(key, text)).collect::<Result<Vec<_>, _>>()?;
        Ok(Set { slots: c.slots, bodies })
    }

    /// How many expressions.
    pub fn len(&self) -> usize {
        self.bodies.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.bodies.is_empty()
    }

    /// The definitions' values at p.
    #[inline]
    fn slots<T: RealField + Copy>(&self, p: &[T]) -> SmallVec<[T; 8]> {
        let mut slots: SmallVec<[T; 8]> = SmallVec::with_capacity(self.slots.len());
        for s in &self.slots {
            let v = s.value(p, &slots);
            slots.push(v);
        }
        slots
    }

    /// Every expression's value at p, in order, into `out`.
    #[inline]
    pub fn eval_into<T: RealField + Copy>(&self, p: &[T], out: &mut [T]) {
        let slots = self.slots(p);
        for (o, b) in out.iter_mut().zip(&self.bodies) {
            *o = b.value(p, &slots);
        }
    }

    /// Expression i's value at p.
    #[inline]
    pub fn eval<T: RealField + Copy>(&self, p: &[T], i: usize) -> T {
        let slots = self.slots(p);
        self.bodies[i].value(p, &slots)
    }

    /// Refuses a point where some expression (or a definition it uses) is not finite, naming
    /// the key, the text and the position of the first step that made it so.
    pub fn check_finite_at(&self, p: &[f64], point: &str) -> Result<(), InputError> {
        let mut slots: Vec<f64> = Vec::new();
        for program in self.slots.iter().chain(&self.bodies) {
            if let Some((at, why)) = program.fault(p, &slots) {
                return Err(ExprError::at(at, format!("is not finite at {point} {:?}: {why}", p)).refusal(&program.key, &program.text));
            }
            if slots.len() < self.slots.len() {
                slots.push(program.value(p, &slots));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::SVector;
    use num_dual::DualSVec64;

    use super::*;

    fn set(texts: &[&str], n: usize, defs: &[(&str, &str)]) -> Result<Set, InputError> {
        let constants: BTreeMap<String, f64> = [("k".to_string(), 0.5)].into();
        let definitions: BTreeMap<String, String> = defs.iter().map(|(a, b)| (a.to_string(), b.to_string())).collect();
        let names = Names { coordinates: n, constants: &constants, definitions: &definitions, definitions_key: "system.define" };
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
        for (g, w) in got.iter().zip(want) {
            assert!((g - w).abs() < 1e-15, "{g} vs {w}");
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
    }

    #[test]
    fn constants_fold_and_integer_powers_are_exact() {
        let s = set(&["2 * pi * 3", "p1^2"], 1, &[]).unwrap();
        assert_eq!(s.bodies[0].ops, vec![Op::Const(2.0 * std::f64::consts::PI * 3.0)]);
        assert_eq!(s.bodies[1].ops, vec![Op::Coord(0), Op::PowI(2)]);
        assert_eq!(s.eval(&[0.1], 1), 0.1 * 0.1);
    }

    #[test]
    fn refusals_name_the_key_the_text_and_the_position() {
        let e = set(&["1 - p3"], 2, &[]).unwrap_err();
        assert_eq!(e.context, "system.V[0]");
        assert!(e.message.contains("`p3` is not a coordinate: the state has p1..p2") && e.message.contains("at character 5 of `1 - p3`"), "{e}");
        let e = set(&["q + 1"], 2, &[]).unwrap_err();
        assert!(e.message.contains("unknown name `q`") && e.message.contains("p1..p2, pi, k"), "{e}");
        let e = set(&["sinus(p1)"], 2, &[]).unwrap_err();
        assert!(e.message.contains("unknown function `sinus`"), "{e}");
        let e = set(&["atan2(p1)"], 2, &[]).unwrap_err();
        assert!(e.message.contains("takes 2 argument(s), got 1"), "{e}");
        let e = set(&["A + 1"], 2, &[("A", "B * 2"), ("B", "A - 1")]).unwrap_err();
        assert!(e.context.starts_with("system.define.") && e.message.contains("in a circle (A -> B -> A)"), "{e}");
        let e = set(&["A"], 2, &[("A", "p1 +")]).unwrap_err();
        assert_eq!(e.context, "system.define.A", "{e}");
        let e = set(&["p0"], 2, &[]).unwrap_err();
        assert!(e.message.contains("`p0` is not a coordinate"), "{e}");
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
    }
}
