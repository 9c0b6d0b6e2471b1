//! fuzzylite 6's expression language (the formulas of its `Function` term): parsed into a
//! tree (`parse`), written back in a form fuzzylite 6 reads (`Expr::to_fuzzylite`), and
//! compiled (`Expr::compile`) into a flat postfix program evaluated on a fixed stack, without
//! allocation.
//!
//! The language, as fuzzylite 6 defines it (its `FunctionFactory`): numbers, names,
//! parentheses, the operators `or` < `and` < `+ -` < `* / %` < `^` (right-associative) <
//! prefix `~` (negation) and `!` (logical not), the others left-associative; the functions
//! listed in [`FUNCTIONS`]. fuzzylite compares with a tolerance of 10⁻⁶ in `eq`, `neq`, `lt`,
//! `le`, `gt`, `ge`, `and`, `or` and `!` (true is a value within 10⁻⁶ of 1), and so does this
//! evaluator. Beyond fuzzylite 6, which reads neither: prefix `-` and `+` binding as in
//! mathematics (`-x^2` is −(x²); fuzzylite's `~x^2` is (−x)²), numbers with a signed exponent
//! (`1e-3`, which fuzzylite 6 splits at the `-`), and the constants `pi` and `e` (a variable
//! of that name comes first). The writer spells all three the way fuzzylite 6 reads them.
//!
//! Bounds, checked before anything is allocated from them: [`MAX_LEN`] bytes of text,
//! [`MAX_DEPTH`] nested parentheses, prefix operators and right-associative powers,
//! [`MAX_NODES`] numbers, names, operators and calls.

mod eval;
mod parse;
mod write;

pub use eval::Program;
pub use parse::{ParseError, fuzzylite_reads, parse};

/// Longest expression, in bytes.
pub const MAX_LEN: usize = 8192;
/// Deepest nesting of parentheses, prefix operators and chained powers.
pub const MAX_DEPTH: usize = 64;
/// Most numbers, names, operators and calls in one expression.
pub const MAX_NODES: usize = 2048;

/// The functions of one argument, by name, as fuzzylite 6 registers them on Unix.
pub const FUNCTIONS: &str = "abs, acos, acosh, asin, asinh, atan, atanh, ceil, cos, cosh, exp, fabs, floor, log, \
     log10, log1p, round, sin, sinh, sqrt, tan, tanh (one argument); atan2, eq, fmod, ge, gt, le, lt, \
     max, min, neq, pow (two)";

/// A parsed expression.
#[derive(Debug, Clone, PartialEq)]
pub enum Expr {
    Num(f64),
    /// A name: a variable, or the constants `pi` and `e`.
    Name(String),
    Unary(Unary, Box<Expr>),
    Binary(Binary, Box<Expr>, Box<Expr>),
}

/// Functions and prefix operators of one argument.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Unary {
    /// `~x`, `-x`.
    Neg,
    /// `!x`: 0 when x is within 10⁻⁶ of 1, else 1.
    Not,
    Abs,
    Acos,
    Acosh,
    Asin,
    Asinh,
    Atan,
    Atanh,
    Ceil,
    Cos,
    Cosh,
    Exp,
    Fabs,
    Floor,
    Log,
    Log10,
    Log1p,
    Round,
    Sin,
    Sinh,
    Sqrt,
    Tan,
    Tanh,
}

/// Operators and functions of two arguments.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Binary {
    Add,
    Sub,
    Mul,
    Div,
    /// `%`, C's `fmod`.
    Mod,
    /// `^`, C's `pow`.
    Pow,
    And,
    Or,
    Atan2,
    Eq,
    Fmod,
    Ge,
    Gt,
    Le,
    Lt,
    Max,
    Min,
    Neq,
    /// `pow(a, b)`.
    PowFn,
}

const UNARY_NAMES: [(&str, Unary); 22] = [
    ("abs", Unary::Abs),
    ("acos", Unary::Acos),
    ("acosh", Unary::Acosh),
    ("asin", Unary::Asin),
    ("asinh", Unary::Asinh),
    ("atan", Unary::Atan),
    ("atanh", Unary::Atanh),
    ("ceil", Unary::Ceil),
    ("cos", Unary::Cos),
    ("cosh", Unary::Cosh),
    ("exp", Unary::Exp),
    ("fabs", Unary::Fabs),
    ("floor", Unary::Floor),
    ("log", Unary::Log),
    ("log10", Unary::Log10),
    ("log1p", Unary::Log1p),
    ("round", Unary::Round),
    ("sin", Unary::Sin),
    ("sinh", Unary::Sinh),
    ("sqrt", Unary::Sqrt),
    ("tan", Unary::Tan),
    ("tanh", Unary::Tanh),
];

const BINARY_NAMES: [(&str, Binary); 10] = [
    ("atan2", Binary::Atan2),
    ("eq", Binary::Eq),
    ("fmod", Binary::Fmod),
    ("ge", Binary::Ge),
    ("gt", Binary::Gt),
    ("le", Binary::Le),
    ("lt", Binary::Lt),
    ("max", Binary::Max),
    ("min", Binary::Min),
    ("neq", Binary::Neq),
];

/// The function called `name`, if there is one.
pub(crate) fn function(name: &str) -> Option<Result<Unary, Binary>> {
    if name == "pow" {
        return Some(Err(Binary::PowFn));
    }
    UNARY_NAMES
        .iter()
        .find(|u| u.0 == name)
        .map(|u| Ok(u.1))
        .or_else(|| BINARY_NAMES.iter().find(|b| b.0 == name).map(|b| Err(b.1)))
}

impl Unary {
    /// The function's name (`None` for the prefix operators).
    pub(crate) fn name(self) -> Option<&'static str> {
        UNARY_NAMES.iter().find(|u| u.1 == self).map(|u| u.0)
    }
}

impl Binary {
    /// The operator's symbol and binding power (higher binds tighter), or `None` for a
    /// function of two arguments.
    pub(crate) fn operator(self) -> Option<(&'static str, u8)> {
        Some(match self {
            Self::Or => ("or", 50),
            Self::And => ("and", 60),
            Self::Add => ("+", 70),
            Self::Sub => ("-", 70),
            Self::Mul => ("*", 80),
            Self::Div => ("/", 80),
            Self::Mod => ("%", 80),
            Self::Pow => ("^", 90),
            _ => return None,
        })
    }

    /// The function's name (`None` for operators).
    pub(crate) fn name(self) -> Option<&'static str> {
        if self == Self::PowFn {
            return Some("pow");
        }
        BINARY_NAMES.iter().find(|b| b.1 == self).map(|b| b.0)
    }
}

/// What a name in an expression stands for, as the caller of [`Expr::compile`] resolves it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Slot {
    /// The value at this index of the slice given to [`Program::eval`].
    Var(u16),
    /// A constant.
    Const(f64),
}

/// The constants known without a variable of that name.
pub(crate) fn constant(name: &str) -> Option<f64> {
    match name {
        "pi" => Some(std::f64::consts::PI),
        "e" => Some(std::f64::consts::E),
        _ => None,
    }
}

impl Expr {
    /// Every name the expression reads, in order of first appearance.
    pub fn names(&self) -> Vec<&str> {
        let mut out = Vec::new();
        self.visit_names(&mut |n| {
            if !out.contains(&n) {
                out.push(n);
            }
        });
        out
    }

    fn visit_names<'a>(&'a self, f: &mut impl FnMut(&'a str)) {
        // Iterative, so that no expression can exhaust the call stack.
        let mut todo = vec![self];
        let mut found = Vec::new();
        while let Some(e) = todo.pop() {
            match e {
                Expr::Num(_) => {}
                Expr::Name(n) => found.push(n.as_str()),
                Expr::Unary(_, a) => todo.push(a),
                Expr::Binary(_, a, b) => {
                    todo.push(b);
                    todo.push(a);
                }
            }
        }
        found.into_iter().for_each(f);
    }
}
