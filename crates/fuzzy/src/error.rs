//! The one error type of the crate.

use thiserror::Error;

/// Everything that can go wrong when reading a .fis file, building an [`crate::Engine`] or
/// evaluating it. Each variant carries the offending value and where it was found.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum FuzzyError {
    /// A .fis text is malformed. `line` is 1-based.
    #[error("line {line}: expected {expected}, found {found}")]
    Parse {
        line: usize,
        expected: String,
        found: String,
    },

    /// A system must have at least one input and one output, and at most [`crate::MAX_VARIABLES`] of each.
    #[error("{what}: {count} variables, expected between 1 and {max}")]
    VariableCount {
        what: &'static str,
        count: usize,
        max: usize,
    },

    /// Two variables of the same kind share a name, so look-ups by name would be ambiguous.
    #[error("{what} name '{name}' is used more than once")]
    DuplicateName { what: &'static str, name: String },

    /// A variable name that the .fis format cannot carry (empty, or containing a quote or line break).
    #[error(
        "{what} name {name:?} cannot be written to a .fis file (empty, or contains a quote or line break)"
    )]
    InvalidName { what: &'static str, name: String },

    /// A range must be finite with `min < max`.
    #[error("variable '{variable}': range [{min} {max}] must be finite with min < max")]
    InvalidRange {
        variable: String,
        min: f64,
        max: f64,
    },

    /// An AND, OR, implication, aggregation or defuzzification method that is unknown (or a
    /// MATLAB user function, which this engine cannot call) or not valid for this system type.
    #[error("unsupported {kind} method '{name}' (expected one of: {expected})")]
    UnknownMethod {
        kind: &'static str,
        name: String,
        expected: &'static str,
    },

    /// A membership function type that is unknown, or not allowed where it is used
    /// (e.g. `constant` in a Mamdani system, `trimf` as a Sugeno output).
    #[error(
        "variable '{variable}', term '{term}': unsupported membership function type '{mf_type}' here (expected one of: {expected})"
    )]
    UnknownMembershipFunction {
        variable: String,
        term: String,
        mf_type: String,
        expected: &'static str,
    },

    /// Wrong number of parameters for a membership function.
    #[error(
        "variable '{variable}', term '{term}': {mf_type} takes {expected} parameters, found {found}"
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
        "variable '{variable}', term '{term}': {mf_type} parameters {params:?} are invalid: {reason}"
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
        "rule {rule}: {what} '{variable}' has {num_terms} terms, term index {index} is out of range"
    )]
    RuleTermIndex {
        rule: usize,
        what: &'static str,
        variable: String,
        index: i32,
        num_terms: usize,
    },

    /// A rule weight must be finite and in [0, 1].
    #[error("rule {rule}: weight {weight} must be in [0, 1]")]
    RuleWeight { rule: usize, weight: f64 },

    /// Every antecedent of a rule is "don't care" (0): the rule has no premise.
    #[error("rule {rule}: every antecedent is 0 (don't care), so the rule has no premise")]
    RuleWithoutPremise { rule: usize },

    /// Sugeno systems cannot negate a consequent (there is no complement of a crisp value).
    #[error(
        "rule {rule}: output '{output}' has a negated consequent, which a Sugeno system does not allow"
    )]
    NegatedSugenoConsequent { rule: usize, output: String },

    /// An [`crate::EngineOptions`] value is unusable.
    #[error("invalid option: {message}")]
    InvalidOption { message: String },

    /// A `--resolution` style string could not be parsed.
    #[error(
        "invalid resolution '{text}' (expected exact, matlab, matlab:N with N >= 2, or midpoint:N with N >= 1)"
    )]
    InvalidResolution { text: String },

    /// An out-of-range policy string could not be parsed.
    #[error("invalid out-of-range policy '{text}' (expected clamp, error or unclamped)")]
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

    /// An input is NaN or infinite.
    #[error("input {index} is {value}, expected a finite number")]
    NonFiniteInput { index: usize, value: f64 },

    /// An input is outside its range and the policy is [`crate::OutOfRange::Error`].
    #[error("input {index} ('{name}') is {value}, outside its range [{min} {max}]")]
    InputOutOfRange {
        index: usize,
        name: String,
        value: f64,
        min: f64,
        max: f64,
    },

    /// An output came out non-finite (only possible with extreme Sugeno coefficients).
    #[error("output {index} ('{name}') evaluated to {value}")]
    NonFiniteOutput {
        index: usize,
        name: String,
        value: f64,
    },
}
