//! fuzzylite's `Function` term in the engine: a membership function of its variable's value
//! (inputs, Mamdani outputs) or a Takagi-Sugeno output computed from the engine's variables.
//! The expression language is `expr`'s.

use std::sync::Arc;

use crate::FuzzyError;
use crate::error::snip;
use crate::expr::{self, Program, Slot};
use crate::system::{FuzzySystem, Term};

/// Cells in which a Function membership function's range is searched for kinks and jumps
/// (see [`FunctionMf::knots`]).
const KINK_CELLS: usize = 1024;

/// A compiled Function membership function: its text, its program (reading `x` only) and
/// the points on its variable's range where a branch of the formula switches.
#[derive(Debug)]
pub struct FunctionMf {
    text: String,
    program: Program,
    knots: Vec<f64>,
}

impl PartialEq for FunctionMf {
    fn eq(&self, other: &Self) -> bool {
        self.text == other.text && self.program == other.program
    }
}

impl FunctionMf {
    /// The membership degree at `x` (fuzzylite's value of the formula, unclamped). Kept out
    /// of line, so that `MembershipFunction::eval` stays as small for the other shapes.
    #[inline(never)]
    pub fn eval(&self, x: f64) -> f64 {
        self.program.eval(&[x])
    }

    /// The formula as written.
    pub fn text(&self) -> &str {
        &self.text
    }

    /// Where on the variable's range a branch of the formula switches (`min` and `max`
    /// changing argument, `abs` and denominators changing sign, `floor`, `ceil`, `round`, `%`
    /// and the comparisons changing value), found on a grid of 1024 cells and
    /// bisected to the last bit: kinks and jumps, where quadrature panels must end. A switch
    /// and back within one cell is not seen.
    pub fn knots(&self) -> &[f64] {
        &self.knots
    }
}

/// Most switches looked for in one cell.
const SWITCHES_PER_CELL: usize = 16;

/// The adjacent points `(l, r)` in `[a, b]` between which `state` first changes from `sa`
/// (its value at `a`), bisected to the last bit.
fn first_switch(state: &impl Fn(f64) -> u64, mut a: f64, mut b: f64, sa: u64) -> (f64, f64) {
    for _ in 0..80 {
        let m = 0.5 * (a + b);
        if m <= a || m >= b {
            break;
        }
        if state(m) == sa {
            a = m;
        } else {
            b = m;
        }
    }
    (a, b)
}

/// Break points of `program` (reading `x` at index 0) on `[lo, hi]`.
fn find_knots(program: &Program, lo: f64, hi: f64) -> Vec<f64> {
    let state = |x: f64| program.eval_branches(&[x]).1;
    let at = |i: usize| {
        if i == KINK_CELLS {
            hi
        } else {
            lo + (hi - lo) * (i as f64 / KINK_CELLS as f64)
        }
    };
    let mut out = Vec::new();
    let mut prev = state(lo);
    for i in 1..=KINK_CELLS {
        let b = at(i);
        let sb = state(b);
        // Every switch in the cell, one after the other: from the start, bisect to the first
        // change of state, then go on from just after it until the state is b's.
        let (mut a, mut sa) = (at(i - 1), prev);
        for _ in 0..SWITCHES_PER_CELL {
            if sa == sb {
                break;
            }
            let (l, r) = first_switch(&state, a, b, sa);
            out.push(l);
            if r > l {
                out.push(r);
            }
            if r >= b {
                break;
            }
            (a, sa) = (r, state(r));
        }
        prev = sb;
    }
    out
}

/// The error for an expression that does not parse.
fn parse_error(variable: &str, term: &str, text: &str, e: &expr::ParseError) -> FuzzyError {
    FuzzyError::InvalidFormula {
        variable: variable.to_string(),
        term: term.to_string(),
        formula: text.to_string(),
        reason: e.to_string(),
    }
}

/// The expression of a Function term, parsed.
pub(crate) fn parse_term(variable: &str, term: &Term) -> Result<expr::Expr, FuzzyError> {
    let text = term.formula.as_deref().unwrap_or("");
    expr::parse(text).map_err(|e| parse_error(variable, &term.name, text, &e))
}

fn unsupported(what: String) -> FuzzyError {
    FuzzyError::Unsupported {
        format: "the engine",
        what,
    }
}

/// The Function term `term` of variable `variable` (range `range`) compiled as a membership
/// function, reading only `x`.
pub(crate) fn membership(
    term: &Term,
    variable: &str,
    range: [f64; 2],
) -> Result<Arc<FunctionMf>, FuzzyError> {
    let parsed = parse_term(variable, term)?;
    let what = || {
        format!(
            "variable '{}', term '{}' (Function {})",
            snip(variable),
            snip(&term.name),
            snip(term.formula.as_deref().unwrap_or(""))
        )
    };
    let program = parsed
        .compile(&mut |name| {
            if name == "x" {
                Ok(Slot::Var(0))
            } else if let Some(v) = expr::constant(name) {
                Ok(Slot::Const(v))
            } else {
                Err(name.to_string())
            }
        })
        .map_err(|name| {
            unsupported(format!(
                "{}: it reads '{}'; a Function membership function may read only its variable's value x \
                 (fuzzylite would read another variable's current value, or an output's of the previous evaluation)",
                what(),
                snip(&name),
            ))
        })?;
    let m = range[0].abs().max(range[1].abs());
    if !(2f64.powi(-400)..2f64.powi(400)).contains(&m) {
        return Err(unsupported(format!(
            "{}: a Function on a range beyond 2^±400 in magnitude (the engine rescales such axes)",
            what()
        )));
    }
    let knots = find_knots(&program, range[0], range[1]);
    Ok(Arc::new(FunctionMf {
        text: term.formula.clone().unwrap_or_default(),
        program,
        knots,
    }))
}

/// Most values a Takagi-Sugeno formula can read: 64 inputs, 64 outputs and `x`.
const MAX_VARS: usize = 2 * 64 + 1;

/// A Takagi-Sugeno output's Function term compiled: its program reads the inputs (indices
/// `0..n_in`), the outputs before its own (`n_in + j`) and the rule's firing strength as `x`
/// (index `n_in + n_out`), as fuzzylite passes them.
#[derive(Debug, Clone, PartialEq)]
pub struct Formula {
    text: String,
    program: Program,
    n_in: usize,
    n_out: usize,
    reads_outputs: bool,
}

impl Formula {
    /// The value at firing strength `x`, inputs `inputs` and outputs `outputs` (those not
    /// given, and those at or after this term's own, are not read). No allocation.
    #[inline]
    pub fn eval(&self, x: f64, inputs: &[f64], outputs: &[f64]) -> f64 {
        let mut vars = [f64::NAN; MAX_VARS];
        let (n_in, n_out) = (self.n_in, self.n_out);
        let ni = inputs.len().min(n_in);
        vars[..ni].copy_from_slice(&inputs[..ni]);
        let no = outputs.len().min(n_out);
        vars[n_in..n_in + no].copy_from_slice(&outputs[..no]);
        vars[n_in + n_out] = x;
        self.program.eval(&vars[..=n_in + n_out])
    }

    /// Whether the formula reads any output.
    pub fn reads_outputs(&self) -> bool {
        self.reads_outputs
    }

    /// The formula as written.
    pub fn text(&self) -> &str {
        &self.text
    }
}

/// Compile the Function term `t` of output `k` of `system` as a Takagi-Sugeno term: names
/// are `x` (the firing strength, as fuzzylite sets it last), the inputs, the outputs before
/// `k`, then the constants `pi` and `e`.
pub(crate) fn compile(system: &FuzzySystem, k: usize, t: &Term) -> Result<Formula, FuzzyError> {
    let v = &system.outputs[k];
    let parsed = parse_term(&v.name, t)?;
    let (n_in, n_out) = (system.inputs.len(), system.outputs.len());
    let mut later = None;
    let mut reads_outputs = false;
    let program = parsed
        .compile(&mut |name| {
            if name == "x" {
                return Ok(Slot::Var((n_in + n_out) as u16));
            }
            if let Some(i) = system.input_index(name) {
                return Ok(Slot::Var(i as u16));
            }
            if let Some(j) = system.output_index(name) {
                if j < k {
                    reads_outputs = true;
                    return Ok(Slot::Var((n_in + j) as u16));
                }
                later = Some(name.to_string());
                return Err(name.to_string());
            }
            expr::constant(name)
                .map(Slot::Const)
                .ok_or_else(|| name.to_string())
        })
        .map_err(|name| {
            let why = if later.is_some() {
                "an output defuzzified at or after this one (fuzzylite reads the value of the previous evaluation)"
            } else {
                "no input, output or constant of that name"
            };
            unsupported(format!(
                "variable '{}', term '{}' (Function {}): it reads '{}': {why}",
                snip(&v.name),
                snip(&t.name),
                snip(t.formula.as_deref().unwrap_or("")),
                snip(&name)
            ))
        })?;
    if n_in + n_out + 1 > MAX_VARS {
        return Err(unsupported(format!(
            "variable '{}', term '{}': a Function in a system of more than 64 inputs or outputs",
            snip(&v.name),
            snip(&t.name)
        )));
    }
    Ok(Formula {
        text: t.formula.clone().unwrap_or_default(),
        program,
        n_in,
        n_out,
        reads_outputs,
    })
}

/// The FLL/FCL text of a Function term's formula: as written when fuzzylite 6 reads it so,
/// else in fuzzylite 6's syntax (the names of `system`'s variables kept as they are). `None`
/// when it does not parse, or would not once spelled out (beyond the bounds).
pub(crate) fn fuzzylite_text(system: &FuzzySystem, term: &Term) -> Option<String> {
    let text = term.formula.as_deref()?;
    let keep =
        |n: &str| n == "x" || system.input_index(n).is_some() || system.output_index(n).is_some();
    if expr::fuzzylite_reads(text, &keep) && !text.contains(['\n', '\r']) {
        return Some(text.trim().to_string());
    }
    let written = expr::parse(text).ok()?.to_fuzzylite(&keep);
    // Spelled out (constants as digits, parentheses added), it may outgrow the bounds.
    expr::parse(&written).ok()?;
    Some(written)
}
