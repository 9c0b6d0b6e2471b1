//! fuzzylite's `Function` term: a formula in infix notation over the system's variables,
//! read into a tree once and evaluated without allocation.
//!
//! Grammar (precedence from loosest): `+ -`; `* / %`; unary `- +`; `^` (right-associative);
//! numbers (`2`, `0.5`, `1e-3`), names, `f(a)` and `f(a, b)`, parentheses. Names: the
//! system's inputs and outputs (their values), and `x`, the value the term is taken at (for a
//! Takagi-Sugeno output, the firing strength) unless a variable is called so. Functions:
//! `abs fabs acos asin atan acosh asinh atanh ceil cos cosh exp floor log log10 log1p round
//! sin sinh sqrt tan tanh` and `pow atan2 fmod min max` (C's definitions; `%` is `fmod`).

use crate::FuzzyError;
use crate::system::{FuzzySystem, Term};

/// A variable a formula reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Slot {
    /// The value the term is taken at.
    X,
    Input(usize),
    Output(usize),
}

/// A parsed formula.
#[derive(Debug, Clone)]
pub(crate) enum Expr {
    Num(f64),
    Var(Slot),
    Neg(Box<Expr>),
    Bin(u8, Box<Expr>, Box<Expr>),
    Call1(fn(f64) -> f64, Box<Expr>),
    Call2(fn(f64, f64) -> f64, Box<Expr>, Box<Expr>),
}

impl Expr {
    /// The value at `x`, the (rescaled-free) inputs and outputs.
    pub(crate) fn eval(&self, x: f64, inputs: &[f64], outputs: &[f64]) -> f64 {
        match self {
            Self::Num(v) => *v,
            Self::Var(Slot::X) => x,
            Self::Var(Slot::Input(i)) => inputs[*i],
            Self::Var(Slot::Output(k)) => outputs[*k],
            Self::Neg(a) => -a.eval(x, inputs, outputs),
            Self::Bin(op, a, b) => {
                let (a, b) = (a.eval(x, inputs, outputs), b.eval(x, inputs, outputs));
                match op {
                    b'+' => a + b,
                    b'-' => a - b,
                    b'*' => a * b,
                    b'/' => a / b,
                    b'%' => a % b,
                    _ => a.powf(b),
                }
            }
            Self::Call1(f, a) => f(a.eval(x, inputs, outputs)),
            Self::Call2(f, a, b) => f(a.eval(x, inputs, outputs), b.eval(x, inputs, outputs)),
        }
    }

    /// Whether the formula reads any output.
    pub(crate) fn reads_outputs(&self) -> bool {
        match self {
            Self::Num(_) => false,
            Self::Var(s) => matches!(s, Slot::Output(_)),
            Self::Neg(a) | Self::Call1(_, a) => a.reads_outputs(),
            Self::Bin(_, a, b) | Self::Call2(_, a, b) => a.reads_outputs() || b.reads_outputs(),
        }
    }
}

fn unary(name: &str) -> Option<fn(f64) -> f64> {
    Some(match name {
        "abs" | "fabs" => f64::abs,
        "acos" => f64::acos,
        "asin" => f64::asin,
        "atan" => f64::atan,
        "acosh" => f64::acosh,
        "asinh" => f64::asinh,
        "atanh" => f64::atanh,
        "ceil" => f64::ceil,
        "cos" => f64::cos,
        "cosh" => f64::cosh,
        "exp" => f64::exp,
        "floor" => f64::floor,
        "log" => f64::ln,
        "log10" => f64::log10,
        "log1p" => f64::ln_1p,
        "round" => f64::round,
        "sin" => f64::sin,
        "sinh" => f64::sinh,
        "sqrt" => f64::sqrt,
        "tan" => f64::tan,
        "tanh" => f64::tanh,
        _ => return None,
    })
}

fn binary(name: &str) -> Option<fn(f64, f64) -> f64> {
    Some(match name {
        "pow" => f64::powf,
        "atan2" => f64::atan2,
        "fmod" => |a, b| a % b,
        "min" => f64::min,
        "max" => f64::max,
        _ => return None,
    })
}

/// Deepest nesting accepted (the tree is evaluated recursively).
const MAX_DEPTH: usize = 64;

struct Parser<'a, F> {
    s: &'a [u8],
    at: usize,
    depth: usize,
    resolve: F,
}

/// Parse `text`, naming variables with `resolve` (`None`: unknown). The error says what was
/// expected and where.
pub(crate) fn parse(
    text: &str,
    resolve: impl Fn(&str) -> Result<Slot, String>,
) -> Result<Expr, String> {
    let mut p = Parser {
        s: text.as_bytes(),
        at: 0,
        depth: 0,
        resolve,
    };
    let e = p.sum()?;
    p.skip();
    if p.at < p.s.len() {
        return Err(p.expected("an operator or the end"));
    }
    Ok(e)
}

impl<F: Fn(&str) -> Result<Slot, String>> Parser<'_, F> {
    fn skip(&mut self) {
        while self.s.get(self.at).is_some_and(u8::is_ascii_whitespace) {
            self.at += 1;
        }
    }

    fn peek(&mut self) -> Option<u8> {
        self.skip();
        self.s.get(self.at).copied()
    }

    fn expected(&self, what: &str) -> String {
        let rest = String::from_utf8_lossy(&self.s[self.at.min(self.s.len())..]);
        if rest.is_empty() {
            format!("expected {what} at the end of the formula")
        } else {
            format!(
                "expected {what} at '{}'",
                crate::error::snip(&rest.chars().take(20).collect::<String>())
            )
        }
    }

    fn deeper(&mut self) -> Result<(), String> {
        self.depth += 1;
        if self.depth > MAX_DEPTH {
            return Err(format!("a formula nested deeper than {MAX_DEPTH}"));
        }
        Ok(())
    }

    fn sum(&mut self) -> Result<Expr, String> {
        let mut a = self.product()?;
        while let Some(op @ (b'+' | b'-')) = self.peek() {
            self.at += 1;
            a = Expr::Bin(op, Box::new(a), Box::new(self.product()?));
        }
        Ok(a)
    }

    fn product(&mut self) -> Result<Expr, String> {
        let mut a = self.signed()?;
        while let Some(op @ (b'*' | b'/' | b'%')) = self.peek() {
            self.at += 1;
            a = Expr::Bin(op, Box::new(a), Box::new(self.signed()?));
        }
        Ok(a)
    }

    fn signed(&mut self) -> Result<Expr, String> {
        self.deeper()?;
        let e = match self.peek() {
            Some(b'-') => {
                self.at += 1;
                Expr::Neg(Box::new(self.signed()?))
            }
            Some(b'+') => {
                self.at += 1;
                self.signed()?
            }
            _ => self.power()?,
        };
        self.depth -= 1;
        Ok(e)
    }

    fn power(&mut self) -> Result<Expr, String> {
        let base = self.atom()?;
        if self.peek() == Some(b'^') {
            self.at += 1;
            return Ok(Expr::Bin(b'^', Box::new(base), Box::new(self.signed()?)));
        }
        Ok(base)
    }

    fn atom(&mut self) -> Result<Expr, String> {
        match self.peek() {
            Some(b'(') => {
                self.at += 1;
                self.deeper()?;
                let e = self.sum()?;
                self.depth -= 1;
                self.close()?;
                Ok(e)
            }
            Some(c) if c.is_ascii_digit() || c == b'.' => self.number(),
            Some(c) if c.is_ascii_alphabetic() || c == b'_' => self.name(),
            _ => Err(self.expected("a number, a name or '('")),
        }
    }

    fn close(&mut self) -> Result<(), String> {
        if self.peek() != Some(b')') {
            return Err(self.expected("')'"));
        }
        self.at += 1;
        Ok(())
    }

    fn number(&mut self) -> Result<Expr, String> {
        let start = self.at;
        while let Some(&c) = self.s.get(self.at) {
            let exponent_sign = (c == b'-' || c == b'+')
                && matches!(self.s.get(self.at.wrapping_sub(1)), Some(b'e' | b'E'));
            if c.is_ascii_digit() || c == b'.' || c == b'e' || c == b'E' || exponent_sign {
                self.at += 1;
            } else {
                break;
            }
        }
        let text = std::str::from_utf8(&self.s[start..self.at]).expect("ASCII");
        match text.parse::<f64>() {
            Ok(v) => Ok(Expr::Num(v)),
            Err(_) => {
                self.at = start;
                Err(self.expected("a number"))
            }
        }
    }

    fn name(&mut self) -> Result<Expr, String> {
        let start = self.at;
        while self
            .s
            .get(self.at)
            .is_some_and(|c| c.is_ascii_alphanumeric() || *c == b'_')
        {
            self.at += 1;
        }
        let name = std::str::from_utf8(&self.s[start..self.at]).expect("ASCII");
        if self.peek() != Some(b'(') {
            return (self.resolve)(name).map(Expr::Var);
        }
        self.at += 1;
        self.deeper()?;
        let a = self.sum()?;
        let e = if self.peek() == Some(b',') {
            self.at += 1;
            let b = self.sum()?;
            let f = binary(name).ok_or_else(|| {
                format!(
                    "unknown function of two arguments '{}'",
                    crate::error::snip(name)
                )
            })?;
            Expr::Call2(f, Box::new(a), Box::new(b))
        } else {
            let f = unary(name).ok_or_else(|| {
                format!(
                    "unknown function of one argument '{}'",
                    crate::error::snip(name)
                )
            })?;
            Expr::Call1(f, Box::new(a))
        };
        self.depth -= 1;
        self.close()?;
        Ok(e)
    }
}

/// A Function term's formula, its names resolved: the inputs, the outputs before output `k`
/// (fuzzylite has computed them when it computes this one), and `x`.
pub(crate) fn compile(system: &FuzzySystem, k: usize, term: &Term) -> Result<Expr, FuzzyError> {
    let v = &system.outputs[k];
    let text = term.formula.as_deref().unwrap_or("");
    let resolve = |name: &str| {
        if let Some(i) = system.input_index(name) {
            return Ok(Slot::Input(i));
        }
        match system.output_index(name) {
            Some(j) if j < k => Ok(Slot::Output(j)),
            Some(_) => Err(format!(
                "it reads output '{}', which is not computed before this one (only earlier outputs can be read)",
                crate::error::snip(name)
            )),
            None if name == "x" => Ok(Slot::X),
            None => Err(format!(
                "unknown variable '{}' (expected an input, an earlier output or x)",
                crate::error::snip(name)
            )),
        }
    };
    parse(text, resolve).map_err(|reason| FuzzyError::InvalidFormula {
        variable: v.name.clone(),
        term: term.name.clone(),
        formula: text.to_string(),
        reason,
    })
}
