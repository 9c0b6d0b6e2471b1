//! [`Expr`] compiled to a postfix program over a fixed stack, and its evaluation with
//! fuzzylite 6's definitions.

use super::{Binary, Expr, Slot, Unary};

/// fuzzylite's default tolerance of its comparisons (`fuzzylite::macheps`).
const MACHEPS: f64 = 1e-6;

/// The deepest stack a program may need (an expression within the parser's bounds needs far
/// less).
const STACK: usize = 512;

#[derive(Debug, Clone, Copy, PartialEq)]
enum Op {
    Num(f64),
    Var(u16),
    Un(Unary),
    Bin(Binary),
}

/// A compiled expression: evaluated without allocation by [`Program::eval`].
#[derive(Debug, Clone, PartialEq)]
pub struct Program {
    ops: Box<[Op]>,
    /// The stack depth evaluation needs.
    depth: usize,
    /// One more than the largest variable index read (0: none).
    vars: usize,
}

impl Expr {
    /// The program computing this expression, each name replaced by what `resolve` says it
    /// is (or the error `resolve` gives for it).
    pub fn compile(
        &self,
        resolve: &mut dyn FnMut(&str) -> Result<Slot, String>,
    ) -> Result<Program, String> {
        let mut ops = Vec::new();
        // Post-order without recursion: (node, children done).
        let mut todo: Vec<(&Expr, bool)> = vec![(self, false)];
        while let Some((e, done)) = todo.pop() {
            match (e, done) {
                (Expr::Num(v), _) => ops.push(Op::Num(*v)),
                (Expr::Name(n), _) => ops.push(match resolve(n)? {
                    Slot::Var(i) => Op::Var(i),
                    Slot::Const(v) => Op::Num(v),
                }),
                (Expr::Unary(u, _), true) => ops.push(Op::Un(*u)),
                (Expr::Binary(b, _, _), true) => ops.push(Op::Bin(*b)),
                (Expr::Unary(_, a), false) => {
                    todo.push((e, true));
                    todo.push((a, false));
                }
                (Expr::Binary(_, a, b), false) => {
                    todo.push((e, true));
                    todo.push((b, false));
                    todo.push((a, false));
                }
            }
        }
        let (mut n, mut depth, mut vars) = (0usize, 0usize, 0usize);
        for op in &ops {
            match *op {
                Op::Num(_) => n += 1,
                Op::Var(i) => {
                    n += 1;
                    vars = vars.max(usize::from(i) + 1);
                }
                Op::Un(_) => {}
                Op::Bin(_) => n -= 1,
            }
            depth = depth.max(n);
        }
        if depth > STACK {
            return Err(format!(
                "an expression needing at most {STACK} intermediate values (this one needs {depth})"
            ));
        }
        Ok(Program {
            ops: ops.into_boxed_slice(),
            depth,
            vars,
        })
    }
}

impl Program {
    /// The value with `vars[i]` for every variable `i` (NaN for one past the end of `vars`).
    #[inline]
    pub fn eval(&self, vars: &[f64]) -> f64 {
        if self.depth <= 8 {
            self.run::<8, false>(vars).0
        } else if self.depth <= 32 {
            self.run::<32, false>(vars).0
        } else {
            self.run::<STACK, false>(vars).0
        }
    }

    /// The value and a summary of the branches taken on the way (which argument `min` and
    /// `max` chose, the signs `abs` saw, the integers `floor`, `ceil`, `round` and `%` gave,
    /// the comparisons' results, the signs of denominators and of `sqrt`'s and `log`'s
    /// arguments): between two points with the same summary the expression is smooth
    /// (unless a branch switched and back in between).
    pub fn eval_branches(&self, vars: &[f64]) -> (f64, u64) {
        self.run::<STACK, true>(vars)
    }

    /// One more than the largest variable index the program reads (0: none).
    pub fn vars(&self) -> usize {
        self.vars
    }

    #[inline]
    fn run<const N: usize, const BRANCHES: bool>(&self, vars: &[f64]) -> (f64, u64) {
        let mut s = [0.0f64; N];
        let mut n = 0;
        let mut h = 0xcbf2_9ce4_8422_2325u64;
        for op in &self.ops {
            match *op {
                Op::Num(v) => {
                    s[n] = v;
                    n += 1;
                }
                Op::Var(i) => {
                    s[n] = vars.get(usize::from(i)).copied().unwrap_or(f64::NAN);
                    n += 1;
                }
                Op::Un(u) => {
                    if BRANCHES {
                        h = (h ^ u.branch(s[n - 1])).wrapping_mul(0x100_0000_01b3);
                    }
                    s[n - 1] = u.apply(s[n - 1]);
                }
                Op::Bin(b) => {
                    n -= 1;
                    if BRANCHES {
                        h = (h ^ b.branch(s[n - 1], s[n])).wrapping_mul(0x100_0000_01b3);
                    }
                    s[n - 1] = b.apply(s[n - 1], s[n]);
                }
            }
        }
        (s[0], h)
    }
}

fn is_eq(a: f64, b: f64) -> bool {
    a == b || (a - b).abs() < MACHEPS || (a.is_nan() && b.is_nan())
}

fn truth(b: bool) -> f64 {
    if b { 1.0 } else { 0.0 }
}

/// A branch summary of one value: its sign class.
fn sign(a: f64) -> u64 {
    if a > 0.0 {
        1
    } else if a < 0.0 {
        2
    } else if a == 0.0 {
        3
    } else {
        4
    }
}

impl Unary {
    /// fuzzylite 6's definition.
    #[inline]
    pub(crate) fn apply(self, a: f64) -> f64 {
        match self {
            Self::Neg => -a,
            Self::Not => truth(!is_eq(a, 1.0)),
            Self::Abs | Self::Fabs => a.abs(),
            Self::Acos => a.acos(),
            Self::Acosh => a.acosh(),
            Self::Asin => a.asin(),
            Self::Asinh => a.asinh(),
            Self::Atan => a.atan(),
            Self::Atanh => a.atanh(),
            Self::Ceil => a.ceil(),
            Self::Cos => a.cos(),
            Self::Cosh => a.cosh(),
            Self::Exp => a.exp(),
            Self::Floor => a.floor(),
            Self::Log => a.ln(),
            Self::Log10 => a.log10(),
            Self::Log1p => a.ln_1p(),
            // fuzzylite's Op::round: half away from zero through floor(x + 0.5).
            Self::Round => {
                if a > 0.0 {
                    (a + 0.5).floor()
                } else {
                    (a - 0.5).ceil()
                }
            }
            Self::Sin => a.sin(),
            Self::Sinh => a.sinh(),
            Self::Sqrt => a.sqrt(),
            Self::Tan => a.tan(),
            Self::Tanh => a.tanh(),
        }
    }

    fn branch(self, a: f64) -> u64 {
        match self {
            Self::Abs | Self::Fabs | Self::Sqrt | Self::Log | Self::Log10 | Self::Log1p => sign(a),
            Self::Not | Self::Ceil | Self::Floor | Self::Round => self.apply(a).to_bits(),
            // The poles of tan.
            Self::Tan => (a / std::f64::consts::PI + 0.5).floor().to_bits(),
            _ => 0,
        }
    }
}

impl Binary {
    /// fuzzylite 6's definition.
    #[inline]
    pub(crate) fn apply(self, a: f64, b: f64) -> f64 {
        match self {
            Self::Add => a + b,
            Self::Sub => a - b,
            Self::Mul => a * b,
            Self::Div => a / b,
            // C's fmod, as Rust's % on floats.
            Self::Mod | Self::Fmod => a % b,
            Self::Pow | Self::PowFn => a.powf(b),
            Self::And => truth(is_eq(a, 1.0) && is_eq(b, 1.0)),
            Self::Or => truth(is_eq(a, 1.0) || is_eq(b, 1.0)),
            Self::Atan2 => a.atan2(b),
            Self::Eq => truth(is_eq(a, b)),
            Self::Neq => truth(!is_eq(a, b)),
            Self::Ge => truth(is_eq(a, b) || a > b),
            Self::Gt => truth(!is_eq(a, b) && a > b),
            Self::Le => truth(is_eq(a, b) || a < b),
            Self::Lt => truth(!is_eq(a, b) && a < b),
            // fuzzylite's Op::min and Op::max: NaN gives the other argument.
            Self::Max if a.is_nan() => b,
            Self::Max if b.is_nan() => a,
            Self::Max => {
                if a > b {
                    a
                } else {
                    b
                }
            }
            Self::Min if a.is_nan() => b,
            Self::Min if b.is_nan() => a,
            Self::Min => {
                if a < b {
                    a
                } else {
                    b
                }
            }
        }
    }

    fn branch(self, a: f64, b: f64) -> u64 {
        match self {
            Self::Min | Self::Max => u64::from(a < b),
            Self::Mod | Self::Fmod => (a / b).trunc().to_bits(),
            Self::Div => sign(b),
            Self::Add | Self::Sub | Self::Mul | Self::Pow | Self::PowFn | Self::Atan2 => 0,
            _ => self.apply(a, b).to_bits(),
        }
    }
}
