//! A parsed expression with its names resolved, compiled into a tape: the expressions of one
//! part of a system (the plant's b_i, or W and the V_q) and the definitions they use, as one list
//! of steps in which every step reads only earlier ones. A step met twice (the same operation on
//! the same operands, in any of the set's expressions) is one step, computed once per point, and
//! a step whose operands are numbers is a number.
//!
//! A tape evaluates over any `RealField` scalar (`f64` for a run, num-dual's numbers where a
//! derivative of higher order or a check is wanted), and gives an expression's gradient in one
//! reverse sweep ([`Set::value_and_gradient`]): the adjoint of each step, from the last to the
//! first, by the chain rule of its operation. That is what the averaged and model-based laws
//! (eq. (8)-(9)) and the synergy check need, at the cost of about two evaluations whatever the
//! dimension N, where forward-mode dual numbers carry N derivatives through every step.

use std::collections::{BTreeMap, HashMap};

use nalgebra::RealField;
use smallvec::SmallVec;

use super::{Ast, ExprError, parse};
use crate::error::InputError;
use crate::math::scratch::with_scratch;

/// The functions an expression may call, by name: each its step's constructor, which gives the
/// arity.
const FUNCTIONS: [(&str, Func); 18] = [
    ("sin", Func::One(Step::Sin)),
    ("cos", Func::One(Step::Cos)),
    ("tan", Func::One(Step::Tan)),
    ("asin", Func::One(Step::Asin)),
    ("acos", Func::One(Step::Acos)),
    ("atan", Func::One(Step::Atan)),
    ("sinh", Func::One(Step::Sinh)),
    ("cosh", Func::One(Step::Cosh)),
    ("tanh", Func::One(Step::Tanh)),
    ("exp", Func::One(Step::Exp)),
    ("ln", Func::One(Step::Ln)),
    ("log", Func::One(Step::Ln)),
    ("sqrt", Func::One(Step::Sqrt)),
    ("abs", Func::One(Step::Abs)),
    ("atan2", Func::Two(Step::Atan2)),
    ("min", Func::Two(Step::Min)),
    ("max", Func::Two(Step::Max)),
    ("pow", Func::Two(Step::Pow)),
];

/// A function's step, of one argument or of two.
#[derive(Clone, Copy)]
enum Func {
    One(fn(u32) -> Step),
    Two(fn(u32, u32) -> Step),
}

/// What finds a step again: its operation and its operands (or its number, or its exponent).
type Key = (std::mem::Discriminant<Step>, u64, u64);

/// One step of a tape; its operands are earlier steps, by index. One flat list of operations,
/// so that evaluating a step is one dispatch.
#[derive(Debug, Clone, Copy, PartialEq)]
#[doc(hidden)]
pub enum Step {
    Const(f64),
    /// p_{i+1}.
    Coord(u32),
    Neg(u32),
    /// a^k for an integer constant k (what `x^2` and `x^-2` compile to: exact, and cheap for
    /// dual numbers).
    PowI(u32, i32),
    Sin(u32),
    Cos(u32),
    Tan(u32),
    Asin(u32),
    Acos(u32),
    Atan(u32),
    Sinh(u32),
    Cosh(u32),
    Tanh(u32),
    Exp(u32),
    Ln(u32),
    Sqrt(u32),
    Abs(u32),
    Add(u32, u32),
    Sub(u32, u32),
    Mul(u32, u32),
    Div(u32, u32),
    Pow(u32, u32),
    Atan2(u32, u32),
    Min(u32, u32),
    Max(u32, u32),
}

impl Step {
    /// What finds the same step again; a sum and a product with their operands in order, since
    /// a + b and b + a are the same number in floating point.
    fn key(self) -> Key {
        let d = std::mem::discriminant(&self);
        match self {
            Step::Const(c) => (d, c.to_bits(), 0),
            Step::Coord(i) => (d, i.into(), 0),
            Step::PowI(a, k) => (d, a.into(), k as u64),
            Step::Add(a, b) | Step::Mul(a, b) => (d, a.min(b).into(), a.max(b).into()),
            _ => {
                let o = self.operands();
                (d, o[0].into(), o.get(1).map_or(0, |&b| b.into()))
            }
        }
    }

    /// Its operands.
    fn operands(self) -> SmallVec<[u32; 2]> {
        match self {
            Step::Const(_) | Step::Coord(_) => SmallVec::new(),
            Step::Neg(a)
            | Step::PowI(a, _)
            | Step::Sin(a)
            | Step::Cos(a)
            | Step::Tan(a)
            | Step::Asin(a)
            | Step::Acos(a)
            | Step::Atan(a)
            | Step::Sinh(a)
            | Step::Cosh(a)
            | Step::Tanh(a)
            | Step::Exp(a)
            | Step::Ln(a)
            | Step::Sqrt(a)
            | Step::Abs(a) => smallvec::smallvec![a],
            Step::Add(a, b) | Step::Sub(a, b) | Step::Mul(a, b) | Step::Div(a, b) | Step::Pow(a, b) | Step::Atan2(a, b) | Step::Min(a, b) | Step::Max(a, b) => smallvec::smallvec![a, b],
        }
    }

    /// Its value at p, its operands' values given by `v`.
    #[inline(always)]
    fn apply<T: RealField + Copy>(self, p: &[T], v: impl Fn(u32) -> T) -> T {
        match self {
            Step::Const(c) => nalgebra::convert(c),
            Step::Coord(i) => p[i as usize],
            Step::Neg(a) => -v(a),
            Step::PowI(a, k) => v(a).powi(k),
            Step::Sin(a) => v(a).sin(),
            Step::Cos(a) => v(a).cos(),
            Step::Tan(a) => v(a).tan(),
            Step::Asin(a) => v(a).asin(),
            Step::Acos(a) => v(a).acos(),
            Step::Atan(a) => v(a).atan(),
            Step::Sinh(a) => v(a).sinh(),
            Step::Cosh(a) => v(a).cosh(),
            Step::Tanh(a) => v(a).tanh(),
            Step::Exp(a) => v(a).exp(),
            Step::Ln(a) => v(a).ln(),
            Step::Sqrt(a) => v(a).sqrt(),
            Step::Abs(a) => v(a).abs(),
            Step::Add(a, b) => v(a) + v(b),
            Step::Sub(a, b) => v(a) - v(b),
            Step::Mul(a, b) => v(a) * v(b),
            Step::Div(a, b) => v(a) / v(b),
            Step::Pow(a, b) => v(a).powf(v(b)),
            Step::Atan2(a, b) => v(a).atan2(v(b)),
            Step::Min(a, b) => v(a).min(v(b)),
            Step::Max(a, b) => v(a).max(v(b)),
        }
    }

    /// Why this step is not finite where its operands `args` are (its value `v`).
    fn why(self, args: &[f64], v: f64) -> String {
        match (self, args) {
            (Step::Div(..), [_, b]) if *b == 0.0 => "a division by zero".to_string(),
            (Step::Ln(_), [a]) if *a <= 0.0 => format!("the logarithm of {a}"),
            (Step::Sqrt(_), [a]) if *a < 0.0 => format!("the square root of {a}"),
            (Step::Asin(_) | Step::Acos(_), [a]) => format!("asin or acos of {a}, outside [-1, 1]"),
            _ => format!("a value of {v}"),
        }
    }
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
    /// Named points of R^N (the system's `p0`, `target`, `bad_point`), vectors as `p` is.
    pub points: &'a BTreeMap<String, Vec<f64>>,
    /// The key the definitions are under (`system.define`), for refusals.
    pub definitions_key: &'a str,
}

/// Expressions compiled together into one tape: each step they share (a definition they use,
/// a common subexpression) is computed once per point.
#[derive(Debug, Clone, PartialEq)]
pub struct Set {
    steps: Vec<Step>,
    /// Where each step was first written: the index of its source and its position there.
    origin: Vec<(u32, u32)>,
    /// The key and the text of every expression compiled: the set's and its definitions'.
    sources: Vec<(String, String)>,
    /// The step whose value is each expression's.
    outputs: Vec<u32>,
    /// For each sin(a) the step of cos(a) if the tape has it, and the other way round (else
    /// `u32::MAX`): one's derivative is the other's value, read rather than computed again.
    partner: Vec<u32>,
}

/// The tape length whose values live on the stack while it is evaluated.
const INLINE_STEPS: usize = 32;

/// An operand while compiling: a number (folded, not yet a step) or a step.
#[derive(Debug, Clone, Copy)]
enum Val {
    Num(f64),
    At(u32),
}

/// A value while compiling: one number, or a vector of them (the state `p`, a named point, and
/// what operations on them give entry by entry).
#[derive(Debug, Clone)]
enum Value {
    One(Val),
    Many(SmallVec<[Val; 9]>),
}

/// What is compiled while a [`Set`] is built.
struct Compiler<'a> {
    names: Names<'a>,
    set: Set,
    /// Every step by its key, to find it again.
    index: HashMap<Key, u32>,
    /// The definitions compiled so far: their values.
    defined: BTreeMap<String, Value>,
    /// Definitions being compiled (a name met again here is a cycle).
    open: Vec<String>,
}

/// A fault in this expression (refused with its key and text) or in a definition it uses
/// (already refused with the definition's).
enum Fault {
    Here(ExprError),
    Inner(InputError),
}

impl Compiler<'_> {
    /// Compiles one expression (of the set or a definition) into the tape.
    fn program(&mut self, key: &str, text: &str) -> Result<Value, InputError> {
        let ast = parse(text).map_err(|e| e.refusal(key, text))?;
        let source = self.set.sources.len() as u32;
        self.set.sources.push((key.to_string(), text.to_string()));
        self.emit(&ast, source).map_err(|e| match e {
            Fault::Here(e) => e.refusal(key, text),
            Fault::Inner(e) => e,
        })
    }

    /// The step of `v`, adding a number as a step if it is not one yet.
    fn at(&mut self, v: Val, source: u32, at: usize) -> u32 {
        match v {
            Val::At(i) => i,
            Val::Num(x) => self.push(Step::Const(x), source, at),
        }
    }

    /// Adds a step, or finds the same step already there.
    fn push(&mut self, step: Step, source: u32, at: usize) -> u32 {
        let key = step.key();
        if let Some(&i) = self.index.get(&key) {
            return i;
        }
        let i = self.set.steps.len() as u32;
        self.set.steps.push(step);
        self.set.origin.push((source, at as u32));
        self.index.insert(key, i);
        i
    }

    /// The operation `make` (given its operands' steps) on `args`: a number where every operand
    /// is one and the result is finite (a result that is not stays a step, so that the check at
    /// the start names its cause), else a step.
    fn op(&mut self, args: &[Val], make: impl Fn(&[u32]) -> Step, source: u32, at: usize) -> Val {
        let nums: SmallVec<[f64; 2]> = args.iter().filter_map(|v| if let Val::Num(x) = v { Some(*x) } else { None }).collect();
        if nums.len() == args.len() {
            let local: SmallVec<[u32; 2]> = (0..args.len() as u32).collect();
            let value = make(&local).apply::<f64>(&[], |k| nums[k as usize]);
            if value.is_finite() {
                return Val::Num(value);
            }
        }
        let steps: SmallVec<[u32; 2]> = args.iter().map(|&v| self.at(v, source, at)).collect();
        Val::At(self.push(make(&steps), source, at))
    }

    /// `make` entry by entry over `args`: one number if every argument is one, else a vector
    /// (numbers broadcast; vectors must have the same length).
    fn each(&mut self, args: &[Value], at: usize, make: impl Fn(&mut Self, &[Val]) -> Val) -> Result<Value, Fault> {
        let lengths: SmallVec<[usize; 2]> = args.iter().filter_map(|a| if let Value::Many(v) = a { Some(v.len()) } else { None }).collect();
        let Some(&n) = lengths.first() else {
            let vals: SmallVec<[Val; 2]> = args.iter().map(|a| if let Value::One(v) = a { *v } else { unreachable!("no vector among the arguments") }).collect();
            return Ok(Value::One(make(self, &vals)));
        };
        if lengths.iter().any(|&m| m != n) {
            return Err(Fault::Here(ExprError::at(
                at,
                format!("the vectors have {} coordinates; an operation on two vectors needs the same number", lengths.iter().map(usize::to_string).collect::<Vec<_>>().join(" and ")),
            )));
        }
        let entries = (0..n)
            .map(|i| {
                let vals: SmallVec<[Val; 2]> = args
                    .iter()
                    .map(|a| match a {
                        Value::One(v) => *v,
                        Value::Many(v) => v[i],
                    })
                    .collect();
                make(self, &vals)
            })
            .collect();
        Ok(Value::Many(entries))
    }

    /// The sum of a vector's entries, in order (a number is its own sum).
    fn sum(&mut self, v: Value, at: usize, source: u32) -> Val {
        match v {
            Value::One(x) => x,
            Value::Many(xs) => xs.iter().skip(1).fold(xs[0], |acc, &x| self.op(&[acc, x], |s| Step::Add(s[0], s[1]), source, at)),
        }
    }

    fn emit(&mut self, ast: &Ast, source: u32) -> Result<Value, Fault> {
        match ast {
            Ast::Number(x) => Ok(Value::One(Val::Num(*x))),
            Ast::Name { name, at } => self.name(name, *at, source),
            Ast::Neg(inner) => {
                let a = self.emit(inner, source)?;
                self.each(&[a], 0, |c, v| c.op(v, |s| Step::Neg(s[0]), source, 0))
            }
            Ast::Binary { op, at, left, right } => {
                let at = *at;
                let a = self.emit(left, source)?;
                // An integer exponent, negative ones included (`x^-2`): exact, and defined for
                // a negative base, where a^b by logarithms is not.
                let integer = |k: f64| (k.fract() == 0.0 && k.abs() <= 64.0).then_some(k as i32);
                let exponent = match &**right {
                    Ast::Number(k) => integer(*k),
                    Ast::Neg(inner) => match **inner {
                        Ast::Number(k) => integer(-k),
                        _ => None,
                    },
                    _ => None,
                };
                if *op == '^'
                    && let Some(k) = exponent
                {
                    return self.each(&[a], at, |c, v| c.op(v, |s| Step::PowI(s[0], k), source, at));
                }
                let b = self.emit(right, source)?;
                let f: fn(u32, u32) -> Step = match op {
                    '+' => Step::Add,
                    '-' => Step::Sub,
                    '*' => Step::Mul,
                    '/' => Step::Div,
                    _ => Step::Pow,
                };
                self.each(&[a, b], at, |c, v| c.op(v, |s| f(s[0], s[1]), source, at))
            }
            Ast::Call { name, at, args } => {
                let at = *at;
                let arity = match name.as_str() {
                    "sum" | "norm" => 1,
                    "dot" => 2,
                    _ => match FUNCTIONS.iter().find(|(n, _)| n == name) {
                        Some((_, Func::One(_))) => 1,
                        Some((_, Func::Two(_))) => 2,
                        None => {
                            let known: Vec<&str> = FUNCTIONS.iter().map(|(n, _)| *n).chain(["sum", "dot", "norm"]).collect();
                            return Err(Fault::Here(ExprError::at(at, format!("unknown function `{name}` (the functions are {})", known.join(", ")))));
                        }
                    },
                };
                if args.len() != arity {
                    return Err(Fault::Here(ExprError::at(at, format!("`{name}` takes {arity} argument(s), got {}", args.len()))));
                }
                let vals = args.iter().map(|a| self.emit(a, source)).collect::<Result<SmallVec<[Value; 2]>, _>>()?;
                let product = |c: &mut Self, v: &[Val]| c.op(v, |s| Step::Mul(s[0], s[1]), source, at);
                match name.as_str() {
                    "sum" => Ok(Value::One(self.sum(vals[0].clone(), at, source))),
                    "dot" => {
                        let products = self.each(&vals, at, product)?;
                        Ok(Value::One(self.sum(products, at, source)))
                    }
                    "norm" => {
                        let squares = self.each(&[vals[0].clone(), vals[0].clone()], at, product)?;
                        let total = self.sum(squares, at, source);
                        Ok(Value::One(self.op(&[total], |s| Step::Sqrt(s[0]), source, at)))
                    }
                    _ => match FUNCTIONS.iter().find(|(n, _)| n == name).map(|(_, f)| *f) {
                        Some(Func::One(g)) => self.each(&vals, at, |c, v| c.op(v, |s| g(s[0]), source, at)),
                        Some(Func::Two(g)) => self.each(&vals, at, |c, v| c.op(v, |s| g(s[0], s[1]), source, at)),
                        None => unreachable!("the arity above found the function"),
                    },
                }
            }
        }
    }

    /// What `name` reads: a coordinate, `pi`, a constant or a definition (compiled here the
    /// first time it is met).
    fn name(&mut self, name: &str, at: usize, source: u32) -> Result<Value, Fault> {
        let n = self.names.coordinates;
        if let Some(k) = name.strip_prefix('p').and_then(|d| d.parse::<usize>().ok())
            && !self.names.points.contains_key(name)
        {
            if (1..=n).contains(&k) && !name.starts_with("p0") {
                return Ok(Value::One(Val::At(self.push(Step::Coord(k as u32 - 1), source, at))));
            }
            return Err(Fault::Here(ExprError::at(at, format!("`{name}` is not a coordinate: the state has p1..p{n}"))));
        }
        if name == "pi" {
            return Ok(Value::One(Val::Num(std::f64::consts::PI)));
        }
        if let Some(&x) = self.names.constants.get(name) {
            return Ok(Value::One(Val::Num(x)));
        }
        if let Some(v) = self.defined.get(name) {
            return Ok(v.clone());
        }
        if let Some(text) = self.names.definitions.get(name) {
            if self.open.iter().any(|o| o == name) {
                let chain = self.open.iter().chain(std::iter::once(&name.to_string())).cloned().collect::<Vec<_>>().join(" -> ");
                return Err(Fault::Here(ExprError::at(at, format!("the definitions name one another in a circle ({chain})"))));
            }
            self.open.push(name.to_string());
            let key = format!("{}.{name}", self.names.definitions_key);
            let v = self.program(&key, text).map_err(Fault::Inner)?;
            self.open.pop();
            self.defined.insert(name.to_string(), v.clone());
            return Ok(v);
        }
        if name == "p" {
            return Ok(Value::Many((0..n as u32).map(|k| Val::At(self.push(Step::Coord(k), source, at))).collect()));
        }
        if let Some(x) = self.names.points.get(name) {
            return Ok(Value::Many(x.iter().map(|&x| Val::Num(x)).collect()));
        }
        let mut known = vec![format!("p1..p{n}"), "p (the state, a vector)".to_string(), "pi".to_string()];
        known.extend(self.names.points.keys().map(|k| format!("{k} (a vector)")));
        known.extend(self.names.constants.keys().cloned());
        known.extend(self.names.definitions.keys().cloned());
        Err(Fault::Here(ExprError::at(at, format!("unknown name `{name}` (the names are {})", known.join(", ")))))
    }
}

impl Set {
    /// The tape in the order it is computed (the crate's tests check what it folded and shared).
    #[doc(hidden)]
    pub fn steps(&self) -> &[Step] {
        &self.steps
    }

    /// Compiles `items` (key, text) with `names`; the first fault is the error, naming its key,
    /// its text and its position.
    pub fn compile(names: Names<'_>, items: &[(String, String)]) -> Result<Set, InputError> {
        let empty = Set { steps: Vec::new(), origin: Vec::new(), sources: Vec::new(), outputs: Vec::new(), partner: Vec::new() };
        let mut c = Compiler { names, set: empty, index: HashMap::new(), defined: BTreeMap::new(), open: Vec::new() };
        for (key, text) in items {
            let v = match c.program(key, text)? {
                Value::One(v) => v,
                Value::Many(v) => {
                    let why = format!("is a vector of {} numbers; an expression here is one number (sum(...), dot(..., ...) or norm(...) make one of a vector)", v.len());
                    return Err(ExprError::at(0, why).refusal(key, text));
                }
            };
            let source = c.set.sources.iter().position(|(k, _)| k == key).unwrap_or(0) as u32;
            let out = c.at(v, source, 0);
            c.set.outputs.push(out);
        }
        let partner_of = |step: Step| match step {
            Step::Sin(a) => c.index.get(&Step::Cos(a).key()).copied(),
            Step::Cos(a) => c.index.get(&Step::Sin(a).key()).copied(),
            _ => None,
        };
        c.set.partner = c.set.steps.iter().map(|&step| partner_of(step).unwrap_or(u32::MAX)).collect();
        Ok(c.set)
    }

    /// How many expressions.
    pub fn len(&self) -> usize {
        self.outputs.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.outputs.is_empty()
    }

    /// `f` of the values of the first `count` steps at p (kept in this frame: a tape of up to
    /// [`INLINE_STEPS`] steps needs no allocation, and its values are not copied out).
    #[inline(always)]
    fn with_values<T: RealField + Copy, R>(&self, p: &[T], count: usize, f: impl FnOnce(&[T]) -> R) -> R {
        with_scratch::<INLINE_STEPS, T, R>(count, T::zero(), |v: &mut [T]| {
            for (k, &s) in self.steps[..count].iter().enumerate() {
                let x = s.apply(p, |j| v[j as usize]);
                v[k] = x;
            }
            f(v)
        })
    }

    /// `f` of every expression's value at p (`value(k)` is expression k's), from one pass over
    /// the tape, with nothing copied out of it.
    #[inline(always)]
    pub fn with_eval<T: RealField + Copy, R>(&self, p: &[T], f: impl FnOnce(&dyn Fn(usize) -> T) -> R) -> R {
        self.with_values(p, self.steps.len(), |v| f(&|k| v[self.outputs[k] as usize]))
    }

    /// Every expression's value at p, in order, into `out`.
    #[inline]
    pub fn eval_into<T: RealField + Copy>(&self, p: &[T], out: &mut [T]) {
        self.with_values(p, self.steps.len(), |v| {
            for (o, &k) in out.iter_mut().zip(&self.outputs) {
                *o = v[k as usize];
            }
        })
    }

    /// Expression i's value at p (the steps up to its own, no further).
    #[inline]
    pub fn eval<T: RealField + Copy>(&self, p: &[T], i: usize) -> T {
        let root = self.outputs[i] as usize;
        self.with_values(p, root + 1, |v| v[root])
    }

    /// Expression i's value at p and its gradient with respect to p1..pN into `grad`, by one
    /// sweep forward (the values) and one back (each step's adjoint, the derivative of the
    /// expression with respect to that step's value, passed to its operands by the chain rule).
    pub fn value_and_gradient(&self, p: &[f64], i: usize, grad: &mut [f64]) -> f64 {
        let root = self.outputs[i] as usize;
        self.with_values(p, root + 1, |v| self.sweep_back(v, root, grad))
    }

    /// The reverse sweep from step `root` over the values `v`: the gradient into `grad`, and
    /// the root's value.
    fn sweep_back(&self, v: &[f64], root: usize, grad: &mut [f64]) -> f64 {
        with_scratch::<INLINE_STEPS, f64, f64>(root + 1, 0.0, |adj| self.adjoints(v, root, adj, grad))
    }

    /// The adjoints of steps 0..=root into `adj` (zeros on entry), the gradient into `grad`.
    #[inline(always)]
    fn adjoints(&self, v: &[f64], root: usize, adj: &mut [f64], grad: &mut [f64]) -> f64 {
        adj[root] = 1.0;
        grad.fill(0.0);
        for k in (0..=root).rev() {
            let d = adj[k];
            // A step the expression does not depend on (another expression's, earlier on the
            // tape) has adjoint 0: passing nothing keeps its non-finite derivatives out.
            if d == 0.0 {
                continue;
            }
            let partner = self.partner[k] as usize;
            let x = |i: u32| v[i as usize];
            match self.steps[k] {
                Step::Const(_) => {}
                Step::Coord(j) => grad[j as usize] += d,
                Step::Neg(a) => adj[a as usize] -= d,
                Step::PowI(a, n) => {
                    if n != 0 {
                        adj[a as usize] += d * f64::from(n) * x(a).powi(n - 1);
                    }
                }
                Step::Sin(a) => adj[a as usize] += d * if partner < v.len() { v[partner] } else { x(a).cos() },
                Step::Cos(a) => adj[a as usize] -= d * if partner < v.len() { v[partner] } else { x(a).sin() },
                Step::Tan(a) => adj[a as usize] += d * (1.0 + v[k] * v[k]),
                Step::Asin(a) => adj[a as usize] += d / (1.0 - x(a) * x(a)).sqrt(),
                Step::Acos(a) => adj[a as usize] -= d / (1.0 - x(a) * x(a)).sqrt(),
                Step::Atan(a) => adj[a as usize] += d / (1.0 + x(a) * x(a)),
                Step::Sinh(a) => adj[a as usize] += d * x(a).cosh(),
                Step::Cosh(a) => adj[a as usize] += d * x(a).sinh(),
                Step::Tanh(a) => adj[a as usize] += d * (1.0 - v[k] * v[k]),
                Step::Exp(a) => adj[a as usize] += d * v[k],
                Step::Ln(a) => adj[a as usize] += d / x(a),
                Step::Sqrt(a) => adj[a as usize] += d * 0.5 / v[k],
                // num-dual's |x|' (what the dual-number gradients give): +1 where x has a positive sign.
                Step::Abs(a) => adj[a as usize] += if x(a).is_sign_positive() { d } else { -d },
                Step::Add(a, b) => {
                    adj[a as usize] += d;
                    adj[b as usize] += d;
                }
                Step::Sub(a, b) => {
                    adj[a as usize] += d;
                    adj[b as usize] -= d;
                }
                Step::Mul(a, b) => {
                    adj[a as usize] += d * x(b);
                    adj[b as usize] += d * x(a);
                }
                Step::Div(a, b) => {
                    adj[a as usize] += d / x(b);
                    adj[b as usize] -= d * v[k] / x(b);
                }
                Step::Pow(a, b) => {
                    adj[a as usize] += d * x(b) * x(a).powf(x(b) - 1.0);
                    // d(x^y)/dy = x^y ln x, wanted only where the exponent varies.
                    if !matches!(self.steps[b as usize], Step::Const(_)) {
                        adj[b as usize] += d * v[k] * x(a).ln();
                    }
                }
                Step::Atan2(a, b) => {
                    let r = x(a) * x(a) + x(b) * x(b);
                    adj[a as usize] += d * x(b) / r;
                    adj[b as usize] -= d * x(a) / r;
                }
                // The operand chosen gets the derivative (as num-dual's min and max).
                Step::Min(a, b) => adj[if x(b) < x(a) { b } else { a } as usize] += d,
                Step::Max(a, b) => adj[if x(b) > x(a) { b } else { a } as usize] += d,
            }
        }
        v[root]
    }

    /// Refuses a point where some expression (or a definition it uses) is not finite, naming
    /// the key, the text and the position of the first step that made it so.
    pub fn check_finite_at(&self, p: &[f64], point: &str) -> Result<(), InputError> {
        let v: Vec<f64> = self.with_values(p, self.steps.len(), <[f64]>::to_vec);
        for (k, &s) in self.steps.iter().enumerate() {
            let args: SmallVec<[f64; 2]> = s.operands().iter().map(|&a| v[a as usize]).collect();
            if !v[k].is_finite() && args.iter().all(|x| x.is_finite()) {
                let (source, at) = self.origin[k];
                let (key, text) = &self.sources[source as usize];
                return Err(ExprError::at(at as usize, format!("is not finite at {point} {:?}: {}", p, s.why(&args, v[k]))).refusal(key, text));
            }
        }
        Ok(())
    }
}
