//! Expressions a user types for a system of their own (a scenario's `[system]` with
//! `example = "custom"`): the plant's b_i(p), the potentials W(p) and V_q(p), as text.
//!
//! [`parse`](mod@parse) turns the text into a tree, [`program`] resolves its names (the coordinates
//! p1..pN, constants, definitions shared by several expressions) and compiles the expressions of
//! one part of a system into one tape, each shared step once, that evaluates over any
//! `RealField` scalar as a Rust family's `v_q` does and gives gradients by a reverse sweep (what
//! the averaged and model-based laws of eq. (8)-(9) and the synergy check follow).
//! Nothing in an expression can reach a file, the network or the clock, and its cost is bounded
//! by its length (no loops, no recursion: a definition that names itself is refused).
//!
//! Why not a crate: of the maintained ones, evalexpr is AGPL-3.0 (synseek is MIT or Apache-2.0),
//! exmex keeps its tree private and evaluates only types with `FromStr` and num-traits' `Float`
//! (neither num-dual's numbers nor nalgebra's `RealField`), fasteval is f64 only and unmaintained
//! since 2020. The reverse sweep is checked against num-dual's forward-mode derivatives.

pub mod parse;
pub mod program;

pub use parse::{Ast, parse};
pub use program::{Names, Set};

/// A fault in an expression, at a position (in characters from its start).
#[derive(Debug, Clone, PartialEq)]
pub struct ExprError {
    /// Where the fault is, in characters from the start of the expression.
    pub at: usize,
    /// What is wrong, and what is allowed.
    pub message: String,
}

impl ExprError {
    /// A fault at `at`.
    pub fn at(at: usize, message: String) -> Self {
        ExprError { at, message }
    }

    /// The fault as a refusal of `key`: the key, the expression and the position, with a caret
    /// under the fault.
    pub fn refusal(&self, key: &str, text: &str) -> crate::error::InputError {
        let caret: String = " ".repeat(self.at) + "^";
        crate::error::InputError::new(key, format!("{} (at character {} of `{text}`)\n    {text}\n    {caret}", self.message, self.at + 1))
    }
}
