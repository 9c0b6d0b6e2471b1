//! The one error type of the crate.

use std::fmt;

use thiserror::Error;

/// Longest piece of the input (a name, a method, a file fragment) echoed in a message, in
/// characters; longer ones are cut and end in `…`.
pub(crate) const ECHO_CHARS: usize = 60;

/// `s` cut to [`ECHO_CHARS`] characters (with `…` when cut).
pub(crate) fn snip(s: &str) -> String {
    let mut out: String = s.chars().take(ECHO_CHARS).collect();
    if s.chars().nth(ECHO_CHARS).is_some() {
        out.push('…');
    }
    out
}

/// A name or other piece of the input in a message: cut to [`ECHO_CHARS`] characters.
struct Snip<'a>(&'a str);

impl fmt::Display for Snip<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&snip(self.0))
    }
}

/// A number in a message, in the shortest form that reads back to the same `f64`, with an
/// exponent for large and small magnitudes (`1e300`, not 301 digits).
struct Num(f64);

impl fmt::Display for Num {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&crate::number::format_number(self.0))
    }
}

/// A parameter list in a message, `[0 0.5 1]` as in a .fis file, cut like any echoed input.
struct Nums<'a>(&'a [f64]);

impl fmt::Display for Nums<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let all: Vec<String> = self
            .0
            .iter()
            .map(|&x| crate::number::format_number(x))
            .collect();
        write!(f, "[{}]", snip(&all.join(" ")))
    }
}

/// Everything that can go wrong when reading a .fis file, building an [`crate::Engine`] or
/// evaluating it. Each variant carries the offending value and where it was found. Inputs
/// and outputs are numbered from 1 in messages, as MATLAB numbers them (the `index` fields
/// are Rust indices, from 0).
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum FuzzyError {
    /// A .fis text is malformed. `line` is 1-based; `found` is already quoted or described.
    #[error("line {line}: expected {expected}, found {found}")]
    Parse {
        line: usize,
        expected: String,
        found: String,
    },

    /// A text with nothing in it but blank lines and comments; `expected` is what a file of
    /// its format starts with.
    #[error("the file is empty: expected {expected}")]
    EmptyFile { expected: &'static str },

    /// An error found after parsing (by [`crate::Engine::new`]) in a system read from a .fis
    /// text: `error` is what is wrong, `line` (1-based) where the offending entry was written.
    /// [`FuzzyError::unlocated`] gives `error` back.
    #[error("line {line}: {error}")]
    AtLine { line: usize, error: Box<FuzzyError> },

    /// A system must have at least one input and one output, and at most [`crate::MAX_VARIABLES`] of each.
    #[error("{what}: {count} variables, expected between 1 and {max}")]
    VariableCount {
        what: &'static str,
        count: usize,
        max: usize,
    },

    /// Two variables of the same kind share a name, so look-ups by name would be ambiguous.
    #[error("{what} name '{}' is used more than once", Snip(.name))]
    DuplicateName { what: &'static str, name: String },

    /// A variable name that the .fis format cannot carry (empty, or containing a quote or line break).
    #[error(
        "{what} name {:?} cannot be written to a .fis file (empty, or contains a quote or line break)",
        snip(.name)
    )]
    InvalidName { what: &'static str, name: String },

    /// A range must be finite with `min < max`.
    #[error(
        "variable '{}': range [{} {}] must be finite with min < max",
        Snip(.variable), Num(*.min), Num(*.max)
    )]
    InvalidRange {
        variable: String,
        min: f64,
        max: f64,
    },

    /// An AND, OR, implication, aggregation or defuzzification method that is unknown (or a
    /// MATLAB user function, which this engine cannot call) or not valid for this system type.
    #[error("unsupported {kind} method '{}' (expected one of: {expected})", Snip(.name))]
    UnknownMethod {
        kind: &'static str,
        name: String,
        expected: &'static str,
    },

    /// A membership function type that is unknown, or not allowed where it is used
    /// (e.g. `constant` in a Mamdani system, `trimf` as a Sugeno output).
    #[error(
        "variable '{}', term '{}': unsupported membership function type '{}' here (expected one of: {expected})",
        Snip(.variable), Snip(.term), Snip(.mf_type)
    )]
    UnknownMembershipFunction {
        variable: String,
        term: String,
        mf_type: String,
        expected: &'static str,
    },

    /// Wrong number of parameters for a membership function.
    #[error(
        "variable '{}', term '{}': {mf_type} takes {expected} parameters, found {found}",
        Snip(.variable), Snip(.term)
    )]
    ParameterCount {
        variable: String,
        term: String,
        mf_type: String,
        expected: usize,
        found: usize,
    },

    /// Parameters that violate the function's constraints (ordering, non-zero width, finiteness).
    #[error(
        "variable '{}', term '{}': {mf_type} parameters {} are invalid: {reason}",
        Snip(.variable), Snip(.term), Nums(.params)
    )]
    InvalidParameters {
        variable: String,
        term: String,
        mf_type: String,
        params: Vec<f64>,
        reason: &'static str,
    },

    /// A rule does not have one entry per input and one per output.
    #[error("rule {rule}: expected {expected} {what} entries, found {found}")]
    RuleArity {
        rule: usize,
        what: &'static str,
        expected: usize,
        found: usize,
    },

    /// A rule refers to a term that does not exist.
    #[error(
        "rule {rule}: {what} '{}' has {num_terms} terms, term index {index} is out of range",
        Snip(.variable)
    )]
    RuleTermIndex {
        rule: usize,
        what: &'static str,
        variable: String,
        index: i32,
        num_terms: usize,
    },

    /// A rule weight must be finite and in [0, 1].
    #[error("rule {rule}: weight {} must be in [0, 1]", Num(*.weight))]
    RuleWeight { rule: usize, weight: f64 },

    /// Every antecedent of a rule is "don't care" (0): the rule has no premise.
    #[error("rule {rule}: every antecedent is 0 (don't care), so the rule has no premise")]
    RuleWithoutPremise { rule: usize },

    /// A general premise (see [`crate::Rule::premise`]) that cannot be evaluated as written.
    #[error("rule {rule}: its premise {what}")]
    RulePremise { rule: usize, what: String },

    /// Sugeno systems cannot negate a consequent (there is no complement of a crisp value).
    #[error(
        "rule {rule}: output '{}' has a negated consequent, which a Sugeno system does not allow",
        Snip(.output)
    )]
    NegatedSugenoConsequent { rule: usize, output: String },

    /// A system too large for the engine's tables: `what` says which table and why, `needed`
    /// is its size (`None`: more than `usize` can count), `limit` the most the engine builds.
    #[error("{what} needs {} entries, more than the limit of {limit}{hint}", .needed.map_or("too many".to_string(), |n| n.to_string()))]
    TooLarge {
        what: String,
        needed: Option<usize>,
        limit: usize,
        hint: &'static str,
    },

    /// A variable whose range (or whose terms' parameters, relative to the range) cannot be
    /// carried by `f64` arithmetic, even rescaled by a power of two.
    #[error(
        "variable '{}': term '{}' with parameters {} is out of reach of f64 arithmetic on the range [{} {}]: {reason}",
        Snip(.variable), Snip(.term), Nums(.params), Num(*.min), Num(*.max)
    )]
    OutOfScale {
        variable: String,
        term: String,
        params: Vec<f64>,
        min: f64,
        max: f64,
        reason: &'static str,
    },

    /// Something a file states that this engine cannot evaluate exactly (a fuzzylite hedge,
    /// norm or term without a counterpart here, a rule mixing `and` and `or`, …): `what` says
    /// what, and what is supported instead.
    #[error("{format}: not supported: {what}")]
    Unsupported { format: &'static str, what: String },

    /// A system that the target format cannot express, in a conversion or a write: `what`
    /// names the part (variable, term, rule or method) and why.
    #[error("{format} cannot express {what}")]
    Inexpressible { format: &'static str, what: String },

    /// An [`crate::EngineOptions`] value is unusable.
    #[error("invalid option: {}", Snip(.message))]
    InvalidOption { message: String },

    /// A `--resolution` style string could not be parsed.
    #[error(
        "invalid resolution '{}' (expected exact, matlab, matlab:N with 2 <= N <= {max}, or midpoint:N with 1 <= N <= {max})",
        Snip(.text), max = crate::options::MAX_SAMPLES
    )]
    InvalidResolution { text: String },

    /// An out-of-range policy string could not be parsed.
    #[error(
        "invalid out-of-range policy '{}' (expected clamp, error or unclamped)",
        Snip(.text)
    )]
    InvalidOutOfRange { text: String },

    /// `evaluate` was given the wrong number of inputs or outputs.
    #[error("expected {expected} {what}, found {found}")]
    WrongLength {
        what: &'static str,
        expected: usize,
        found: usize,
    },

    /// The workspace was made by an engine of another shape.
    #[error("workspace does not belong to this engine (make one with Engine::workspace)")]
    WorkspaceMismatch,

    /// An input is NaN or infinite. `index` counts from 0; the message from 1.
    #[error("input {} is {}, expected a finite number", .index + 1, Num(*.value))]
    NonFiniteInput { index: usize, value: f64 },

    /// An input is outside its range and the policy is [`crate::OutOfRange::Error`]. `index`
    /// counts from 0; the message from 1.
    #[error(
        "input {} ('{}') is {}, outside its range [{} {}]",
        .index + 1, Snip(.name), Num(*.value), Num(*.min), Num(*.max)
    )]
    InputOutOfRange {
        index: usize,
        name: String,
        value: f64,
        min: f64,
        max: f64,
    },

    /// An output came out non-finite (only possible with extreme Sugeno coefficients). `index`
    /// counts from 0; the message from 1.
    #[error("output {} ('{}') evaluated to {}", .index + 1, Snip(.name), Num(*.value))]
    NonFiniteOutput {
        index: usize,
        name: String,
        value: f64,
    },

    /// A Function term's formula that does not parse or names what it cannot read.
    #[error("variable '{}', term '{}': formula '{}' {reason}", Snip(.variable), Snip(.term), Snip(.formula))]
    InvalidFormula {
        variable: String,
        term: String,
        formula: String,
        reason: String,
    },
}

impl FuzzyError {
    /// The 1-based line of the .fis text this error is about, if known.
    pub fn line(&self) -> Option<usize> {
        match self {
            Self::Parse { line, .. } | Self::AtLine { line, .. } => Some(*line),
            _ => None,
        }
    }

    /// The error without its line: for [`FuzzyError::AtLine`] the error it wraps, else itself.
    pub fn unlocated(&self) -> &FuzzyError {
        match self {
            Self::AtLine { error, .. } => error,
            other => other,
        }
    }

    /// Attach `line` (when known) to an error found after parsing; an error that already
    /// names its line keeps it.
    pub(crate) fn at(self, line: Option<usize>) -> Self {
        match line {
            Some(line) if self.line().is_none() && !matches!(self, Self::EmptyFile { .. }) => {
                Self::AtLine {
                    line,
                    error: Box::new(self),
                }
            }
            _ => self,
        }
    }
}
