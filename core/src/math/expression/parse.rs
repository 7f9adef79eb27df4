//! The text of an expression to a tree: numbers, names, `+ - * / ^`, parentheses and calls, by
//! precedence climbing. Every node keeps the position (in characters) where it starts, so that a
//! refusal can point at the fault.
//!
//! Grammar (`^` binds tighter than a unary minus and to the right: `-x^2 = -(x^2)`,
//! `2^3^2 = 2^9`):
//!
//! ```text
//! expr   = term (("+" | "-") term)*
//! term   = unary (("*" | "/") unary)*
//! unary  = ("-" | "+") unary | power
//! power  = atom ("^" unary)?
//! atom   = number | name | name "(" expr ("," expr)* ")" | "(" expr ")"
//! ```

use super::ExprError;

/// A parsed expression: what the compiler reads.
#[derive(Debug, Clone, PartialEq)]
pub enum Ast {
    /// A number literal.
    Number(f64),
    /// A name: a coordinate, a constant or a definition (resolved by the compiler).
    Name {
        /// The name as written.
        name: String,
        /// Where it starts.
        at: usize,
    },
    /// -a.
    Neg(Box<Ast>),
    /// a op b.
    Binary {
        /// One of `+ - * / ^`.
        op: char,
        /// Where the operator is.
        at: usize,
        /// Left operand.
        left: Box<Ast>,
        /// Right operand.
        right: Box<Ast>,
    },
    /// f(a, ...).
    Call {
        /// The function's name.
        name: String,
        /// Where the name starts.
        at: usize,
        /// The arguments.
        args: Vec<Ast>,
    },
}

/// The deepest nesting accepted: a bound on the parser's recursion (and the compiled program's
/// stack), so that no text can exhaust the thread's stack.
const MAX_DEPTH: usize = 64;

/// The most characters an expression may have.
pub const MAX_LEN: usize = 4096;

#[derive(Debug, Clone, PartialEq)]
enum Token {
    Number(f64),
    Name(String),
    Op(char),
    Open,
    Close,
    Comma,
    End,
}

/// Splits `text` into tokens with their positions (in characters).
fn tokens(text: &str) -> Result<Vec<(Token, usize)>, ExprError> {
    let chars: Vec<char> = text.chars().collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        if c.is_whitespace() {
            i += 1;
            continue;
        }
        let start = i;
        let token = if c.is_ascii_digit() || (c == '.' && chars.get(i + 1).is_some_and(|d| d.is_ascii_digit())) {
            while i < chars.len() && (chars[i].is_ascii_digit() || chars[i] == '.') {
                i += 1;
            }
            // An exponent: e or E, an optional sign, digits.
            if i < chars.len() && (chars[i] == 'e' || chars[i] == 'E') {
                let mut j = i + 1;
                if j < chars.len() && (chars[j] == '+' || chars[j] == '-') {
                    j += 1;
                }
                if j < chars.len() && chars[j].is_ascii_digit() {
                    while j < chars.len() && chars[j].is_ascii_digit() {
                        j += 1;
                    }
                    i = j;
                }
            }
            let literal: String = chars[start..i].iter().collect();
            let value: f64 = literal.parse().map_err(|_| ExprError::at(start, format!("`{literal}` is not a number")))?;
            Token::Number(value)
        } else if c.is_alphabetic() || c == '_' {
            while i < chars.len() && (chars[i].is_alphanumeric() || chars[i] == '_') {
                i += 1;
            }
            Token::Name(chars[start..i].iter().collect())
        } else {
            i += 1;
            match c {
                '+' | '-' | '*' | '/' | '^' => Token::Op(c),
                '(' => Token::Open,
                ')' => Token::Close,
                ',' => Token::Comma,
                _ => return Err(ExprError::at(start, format!("`{c}` is not part of an expression (numbers, names, + - * / ^, parentheses and f(x, ...))"))),
            }
        };
        out.push((token, start));
    }
    out.push((Token::End, chars.len()));
    Ok(out)
}

struct Parser {
    tokens: Vec<(Token, usize)>,
    next: usize,
    depth: usize,
}

impl Parser {
    fn peek(&self) -> &Token {
        &self.tokens[self.next].0
    }

    fn at(&self) -> usize {
        self.tokens[self.next].1
    }

    fn bump(&mut self) -> (Token, usize) {
        let t = self.tokens[self.next].clone();
        if self.next + 1 < self.tokens.len() {
            self.next += 1;
        }
        t
    }

    fn deeper(&mut self) -> Result<(), ExprError> {
        self.depth += 1;
        if self.depth > MAX_DEPTH {
            return Err(ExprError::at(self.at(), format!("nested more than {MAX_DEPTH} deep")));
        }
        Ok(())
    }

    fn expr(&mut self) -> Result<Ast, ExprError> {
        self.deeper()?;
        let mut left = self.term()?;
        while let Token::Op(op @ ('+' | '-')) = *self.peek() {
            let (_, at) = self.bump();
            let right = self.term()?;
            left = Ast::Binary { op, at, left: Box::new(left), right: Box::new(right) };
        }
        self.depth -= 1;
        Ok(left)
    }

    fn term(&mut self) -> Result<Ast, ExprError> {
        let mut left = self.unary()?;
        while let Token::Op(op @ ('*' | '/')) = *self.peek() {
            let (_, at) = self.bump();
            let right = self.unary()?;
            left = Ast::Binary { op, at, left: Box::new(left), right: Box::new(right) };
        }
        Ok(left)
    }

    fn unary(&mut self) -> Result<Ast, ExprError> {
        match *self.peek() {
            Token::Op('-') => {
                self.bump();
                self.deeper()?;
                let inner = self.unary()?;
                self.depth -= 1;
                Ok(Ast::Neg(Box::new(inner)))
            }
            Token::Op('+') => {
                self.bump();
                self.deeper()?;
                let inner = self.unary();
                self.depth -= 1;
                inner
            }
            _ => self.power(),
        }
    }

    fn power(&mut self) -> Result<Ast, ExprError> {
        let base = self.atom()?;
        if *self.peek() == Token::Op('^') {
            let (_, at) = self.bump();
            self.deeper()?;
            let exponent = self.unary()?;
            self.depth -= 1;
            return Ok(Ast::Binary { op: '^', at, left: Box::new(base), right: Box::new(exponent) });
        }
        Ok(base)
    }

    fn atom(&mut self) -> Result<Ast, ExprError> {
        let (token, at) = self.bump();
        match token {
            Token::Number(x) => Ok(Ast::Number(x)),
            Token::Name(name) => {
                if *self.peek() != Token::Open {
                    return Ok(Ast::Name { name, at });
                }
                self.bump();
                let mut args = vec![self.expr()?];
                while *self.peek() == Token::Comma {
                    self.bump();
                    args.push(self.expr()?);
                }
                self.close(at)?;
                Ok(Ast::Call { name, at, args })
            }
            Token::Open => {
                let inner = self.expr()?;
                self.close(at)?;
                Ok(inner)
            }
            Token::End => Err(ExprError::at(at, "the expression ends where a value was expected".to_string())),
            other => Err(ExprError::at(at, format!("{} where a value was expected (a number, a name, `(` or `-`)", describe(&other)))),
        }
    }

    fn close(&mut self, opened: usize) -> Result<(), ExprError> {
        match self.bump() {
            (Token::Close, _) => Ok(()),
            (other, at) => Err(ExprError::at(at, format!("{} where `)` was expected (to close the `(` at {opened})", describe(&other)))),
        }
    }
}

fn describe(t: &Token) -> String {
    match t {
        Token::Number(x) => format!("the number {x}"),
        Token::Name(n) => format!("`{n}`"),
        Token::Op(c) => format!("`{c}`"),
        Token::Open => "`(`".into(),
        Token::Close => "`)`".into(),
        Token::Comma => "`,`".into(),
        Token::End => "the end".into(),
    }
}

/// Parses `text` into its tree; the first fault is the error, with its position.
pub fn parse(text: &str) -> Result<Ast, ExprError> {
    let len = text.chars().count();
    if len > MAX_LEN {
        return Err(ExprError::at(MAX_LEN, format!("the expression has {len} characters, more than {MAX_LEN}")));
    }
    let mut p = Parser { tokens: tokens(text)?, next: 0, depth: 0 };
    if *p.peek() == Token::End {
        return Err(ExprError::at(0, "the expression is empty".to_string()));
    }
    let ast = p.expr()?;
    match p.bump() {
        (Token::End, _) => Ok(ast),
        (other, at) => Err(ExprError::at(at, format!("{} after a complete expression (an operator missing?)", describe(&other)))),
    }
}
