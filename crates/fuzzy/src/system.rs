//! `FuzzySystem`: plain data mirroring a MATLAB .fis file, and the typed method names.

use std::fmt;
use std::str::FromStr;

use crate::norm::{SNorm, TNorm};

/// Mamdani or Sugeno.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SystemType {
    Mamdani,
    Sugeno,
}

impl SystemType {
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Mamdani => "mamdani",
            Self::Sugeno => "sugeno",
        }
    }
}

macro_rules! method_enum {
    ($(#[$meta:meta])* $name:ident, $kind:literal, $expected:literal, { $($variant:ident => $text:literal),+ $(,)? }) => {
        $(#[$meta])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq)]
        pub enum $name { $($variant),+ }

        impl $name {
            /// What the method is called in a .fis file.
            pub fn as_str(self) -> &'static str {
                match self { $(Self::$variant => $text),+ }
            }
            #[allow(dead_code)]
            pub(crate) const KIND: &'static str = $kind;
        }

        impl FromStr for $name {
            type Err = crate::FuzzyError;
            fn from_str(s: &str) -> Result<Self, Self::Err> {
                match s {
                    $($text => Ok(Self::$variant),)+
                    _ => Err(crate::FuzzyError::UnknownMethod {
                        kind: $kind,
                        name: s.to_string(),
                        expected: $expected,
                    }),
                }
            }
        }

        impl fmt::Display for $name {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str(self.as_str())
            }
        }
    };
}

method_enum!(
    /// Fuzzy AND (t-norm).
    AndMethod, "AND", "min, prod (MATLAB); bounded_difference, drastic_product, einstein_product, hamacher_product, nilpotent_minimum (fuzzylite's)", {
        Min => "min", Prod => "prod", BoundedDifference => "bounded_difference",
        DrasticProduct => "drastic_product", EinsteinProduct => "einstein_product",
        HamacherProduct => "hamacher_product", NilpotentMinimum => "nilpotent_minimum" });
method_enum!(
    /// Fuzzy OR (t-conorm).
    OrMethod, "OR", "max, probor (MATLAB); bounded_sum, drastic_sum, einstein_sum, hamacher_sum, nilpotent_maximum, normalized_sum (fuzzylite's)", {
        Max => "max", ProbOr => "probor", BoundedSum => "bounded_sum", DrasticSum => "drastic_sum",
        EinsteinSum => "einstein_sum", HamacherSum => "hamacher_sum",
        NilpotentMaximum => "nilpotent_maximum", NormalizedSum => "normalized_sum" });
method_enum!(
    /// How a rule's firing strength shapes its consequent set.
    ImplicationMethod, "implication", "min, prod (MATLAB); bounded_difference, drastic_product, einstein_product, hamacher_product, nilpotent_minimum (fuzzylite's)", {
        Min => "min", Prod => "prod", BoundedDifference => "bounded_difference",
        DrasticProduct => "drastic_product", EinsteinProduct => "einstein_product",
        HamacherProduct => "hamacher_product", NilpotentMinimum => "nilpotent_minimum" });
method_enum!(
    /// How the rules' implied sets combine into one output set.
    AggregationMethod, "aggregation", "max, sum, probor (MATLAB); bounded_sum, drastic_sum, einstein_sum, hamacher_sum, nilpotent_maximum, normalized_sum (fuzzylite's)", {
        Max => "max", Sum => "sum", ProbOr => "probor", BoundedSum => "bounded_sum",
        DrasticSum => "drastic_sum", EinsteinSum => "einstein_sum",
        HamacherSum => "hamacher_sum", NilpotentMaximum => "nilpotent_maximum",
        NormalizedSum => "normalized_sum" });
/// `t_norm()` for the methods that name T-norms (AND and implication share their names).
macro_rules! t_norm_methods {
    ($($name:ident),+) => {$(
        impl $name {
            /// The T-norm this method names.
            pub fn t_norm(self) -> TNorm {
                match self {
                    Self::Min => TNorm::Minimum,
                    Self::Prod => TNorm::AlgebraicProduct,
                    Self::BoundedDifference => TNorm::BoundedDifference,
                    Self::DrasticProduct => TNorm::DrasticProduct,
                    Self::EinsteinProduct => TNorm::EinsteinProduct,
                    Self::HamacherProduct => TNorm::HamacherProduct,
                    Self::NilpotentMinimum => TNorm::NilpotentMinimum,
                }
            }
        }
    )+};
}

t_norm_methods!(AndMethod, ImplicationMethod);

impl ImplicationMethod {
    /// Whether the implied set can jump or kink where the term's does not (fuzzylite's
    /// bounded difference, drastic product and nilpotent minimum), which exact integration
    /// does not look for.
    pub(crate) fn is_non_smooth(self) -> bool {
        matches!(
            self,
            Self::BoundedDifference | Self::DrasticProduct | Self::NilpotentMinimum
        )
    }
}

impl AggregationMethod {
    /// The S-norm this method names (`sum`: the unbounded sum, which is none).
    pub fn s_norm(self) -> Option<SNorm> {
        Some(match self {
            Self::Max => SNorm::Maximum,
            Self::Sum => return None,
            Self::ProbOr => SNorm::AlgebraicSum,
            Self::BoundedSum => SNorm::BoundedSum,
            Self::DrasticSum => SNorm::DrasticSum,
            Self::EinsteinSum => SNorm::EinsteinSum,
            Self::HamacherSum => SNorm::HamacherSum,
            Self::NilpotentMaximum => SNorm::NilpotentMaximum,
            Self::NormalizedSum => SNorm::NormalizedSum,
        })
    }

    /// Whether the aggregate can jump or kink where no term does (fuzzylite's bounded,
    /// drastic, nilpotent and normalized sums), which exact integration does not look for.
    pub(crate) fn is_non_smooth(self) -> bool {
        matches!(
            self,
            Self::BoundedSum | Self::DrasticSum | Self::NilpotentMaximum | Self::NormalizedSum
        )
    }
}

impl OrMethod {
    /// The S-norm this method names.
    pub fn s_norm(self) -> SNorm {
        match self {
            Self::Max => SNorm::Maximum,
            Self::ProbOr => SNorm::AlgebraicSum,
            Self::BoundedSum => SNorm::BoundedSum,
            Self::DrasticSum => SNorm::DrasticSum,
            Self::EinsteinSum => SNorm::EinsteinSum,
            Self::HamacherSum => SNorm::HamacherSum,
            Self::NilpotentMaximum => SNorm::NilpotentMaximum,
            Self::NormalizedSum => SNorm::NormalizedSum,
        }
    }
}

method_enum!(
/// How an output set (Mamdani) or the rule outputs (Sugeno) become one number.
Defuzzifier, "defuzzification", "centroid, bisector, mom, som, lom (Mamdani); wtaver, wtsum (Sugeno)", {
    Centroid => "centroid",
    Bisector => "bisector",
    MeanOfMaximum => "mom",
    SmallestOfMaximum => "som",
    LargestOfMaximum => "lom",
    WeightedAverage => "wtaver",
    WeightedSum => "wtsum",
});

/// A linguistic term of a variable: a name, a MATLAB function name and its parameters,
/// kept as written so that a file round-trips; the engine validates them.
#[derive(Debug, Clone, PartialEq)]
pub struct Term {
    pub name: String,
    /// `trimf`, `gaussmf`, ... for Mamdani terms and inputs; `constant` or `linear` for Sugeno
    /// outputs; `function` for fuzzylite's Function (Takagi-Sugeno outputs).
    pub mf_type: String,
    pub params: Vec<f64>,
    /// A `function` term's formula, as written (see `docs/fuzzy.md`); `None` for the others.
    pub formula: Option<String>,
}

impl Term {
    pub fn new(name: impl Into<String>, mf_type: impl Into<String>, params: Vec<f64>) -> Self {
        Self {
            name: name.into(),
            mf_type: mf_type.into(),
            params,
            formula: None,
        }
    }

    /// fuzzylite's Function term: `formula` over the system's variables.
    pub fn function(name: impl Into<String>, formula: impl Into<String>) -> Self {
        Self {
            name: name.into(),
            mf_type: "function".into(),
            params: Vec::new(),
            formula: Some(formula.into()),
        }
    }
}

/// An input variable: name, range (universe of discourse) and terms.
#[derive(Debug, Clone, PartialEq)]
pub struct InputVariable {
    pub name: String,
    pub range: [f64; 2],
    pub terms: Vec<Term>,
}

/// An output variable: name, range and terms.
#[derive(Debug, Clone, PartialEq)]
pub struct OutputVariable {
    pub name: String,
    pub range: [f64; 2],
    pub terms: Vec<Term>,
}

/// How a rule's antecedents combine.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Connection {
    /// `1` in a .fis rule line.
    And,
    /// `2` in a .fis rule line.
    Or,
}

/// One rule in MATLAB's index form: term index per input and per output (1-based; negative =
/// NOT; 0 = don't care / no consequent for that output), a weight and the connection.
///
/// `hedges` is empty (MATLAB's rules) or holds one list per input: fuzzylite's hedges on that
/// antecedent in the order they apply, from the term outward (`is not extremely A` is
/// `[Extremely, Not]`). A .fis cannot carry them.
///
/// `consequent_hedges` is empty or holds one list per output: fuzzylite's hedges on the rule's
/// firing strength for that output's conclusion (`then y is very A`: `[Very]`), in the order
/// they apply. fuzzylite 6 hedges the strength in place, conclusion after conclusion, so a
/// conclusion's list also holds the hedges of the conclusions written before it (`then y is
/// very A and z is B`: `[Very]` for both); the FLL and FCL writers order the conclusions so
/// that they read back as the same lists. A positive consequent index with `[Not]` is
/// fuzzylite's `is not A` (1 − strength); a negative index is MATLAB's complemented set.
///
/// `premise` is empty for a premise the index form can say. When it is not, it is the whole
/// premise (fuzzylite's general one: `and` and `or` mixed, a variable named twice), and
/// `antecedents` and `hedges` hold nothing (every index 0).
#[derive(Debug, Clone, PartialEq)]
pub struct Rule {
    pub antecedents: Vec<i32>,
    pub consequents: Vec<i32>,
    pub weight: f64,
    pub connection: Connection,
    pub hedges: Vec<Vec<Hedge>>,
    pub consequent_hedges: Vec<Vec<Hedge>>,
    pub premise: Vec<PremiseStep>,
}

/// One step of a general premise in postfix order (`A or B and C` is `A B C and or`): a
/// proposition pushes its degree, an operator combines the two degrees on top with the
/// rule block's conjunction (`And`) or disjunction (`Or`).
#[derive(Debug, Clone, PartialEq)]
pub enum PremiseStep {
    /// `variable is [hedges] term`: the variable's slot (the inputs, then the outputs of a
    /// chained system), its term (1-based; negative: a lone NOT) and the hedges other than a
    /// lone NOT in the order they apply, as [`Rule::hedges`] holds them.
    Is {
        variable: usize,
        term: i32,
        hedges: Vec<Hedge>,
    },
    And,
    Or,
}

impl Rule {
    /// The variable slots the premise reads, each once per mention.
    pub fn premise_variables(&self) -> impl Iterator<Item = usize> + '_ {
        let flat = self.premise.is_empty();
        let indexed = self
            .antecedents
            .iter()
            .enumerate()
            .filter(move |(_, a)| flat && **a != 0)
            .map(|(i, _)| i);
        let general = self.premise.iter().filter_map(|s| match s {
            PremiseStep::Is { variable, .. } => Some(*variable),
            _ => None,
        });
        indexed.chain(general)
    }
}

/// fuzzylite's hedges on a membership degree.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Hedge {
    /// 1 − x.
    Not,
    /// x².
    Very,
    /// √x.
    Somewhat,
    /// 2x² up to 1/2, then 1 − 2(1 − x)².
    Extremely,
    /// √(x/2) up to 1/2, then 1 − √((1 − x)/2).
    Seldom,
    /// fuzzylite's `any`: 1 whatever the degree, on the first term of its variable. Kept for
    /// a premise of nothing but `any` (a rule that always fires) and inside general premises
    /// ([`Rule::premise`]); beside other antecedents of a flat AND `any` is MATLAB's don't
    /// care (index 0).
    Any,
}

impl Hedge {
    /// The hedge applied to degree `x`.
    #[inline]
    pub fn apply(self, x: f64) -> f64 {
        match self {
            Self::Not => 1.0 - x,
            Self::Very => x * x,
            Self::Somewhat => x.sqrt(),
            Self::Extremely => {
                if x <= 0.5 {
                    2.0 * x * x
                } else {
                    1.0 - 2.0 * (1.0 - x) * (1.0 - x)
                }
            }
            Self::Seldom => {
                if x <= 0.5 {
                    (0.5 * x).sqrt()
                } else {
                    1.0 - (0.5 * (1.0 - x)).sqrt()
                }
            }
            Self::Any => 1.0,
        }
    }

    /// fuzzylite's word for it.
    pub fn name(self) -> &'static str {
        match self {
            Self::Not => "not",
            Self::Very => "very",
            Self::Somewhat => "somewhat",
            Self::Extremely => "extremely",
            Self::Seldom => "seldom",
            Self::Any => "any",
        }
    }
}

/// fuzzylite's rule block activation: which rules fire, and with what strength, once their
/// strengths are known. MATLAB knows only `General`. Every method fires only rules whose
/// strength is above 0 (and at least [`crate::EngineOptions::firing_threshold`]), as
/// fuzzylite 6 triggers only those; comparisons are exact (fuzzylite's use its 10⁻⁶
/// tolerance).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Activation {
    /// Every rule (fuzzylite's `General`).
    #[default]
    General,
    /// The first `rules` rules, in rule order, whose strength is at least `threshold`.
    First { rules: u32, threshold: f64 },
    /// The last `rules` rules, in rule order, whose strength is at least `threshold`.
    Last { rules: u32, threshold: f64 },
    /// The `rules` rules of highest strength (of equal strengths, the earlier rule).
    Highest { rules: u32 },
    /// The `rules` rules of lowest strength (of equal strengths, the earlier rule).
    Lowest { rules: u32 },
    /// Every rule, its strength divided by the sum of all strengths.
    Proportional,
    /// The rules whose strength compares with `value` as `comparison` says.
    Threshold { comparison: Comparison, value: f64 },
}

/// The comparison of fuzzylite's `Threshold` activation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Comparison {
    Less,
    LessOrEqual,
    Equal,
    NotEqual,
    GreaterOrEqual,
    Greater,
}

impl Comparison {
    /// fuzzylite's spelling (`<`, `<=`, `==`, `!=`, `>=`, `>`).
    pub fn symbol(self) -> &'static str {
        match self {
            Self::Less => "<",
            Self::LessOrEqual => "<=",
            Self::Equal => "==",
            Self::NotEqual => "!=",
            Self::GreaterOrEqual => ">=",
            Self::Greater => ">",
        }
    }

    /// The comparison spelled `s`.
    pub fn from_symbol(s: &str) -> Option<Self> {
        [
            Self::Less,
            Self::LessOrEqual,
            Self::Equal,
            Self::NotEqual,
            Self::GreaterOrEqual,
            Self::Greater,
        ]
        .into_iter()
        .find(|c| c.symbol() == s)
    }

    /// Whether `a` compares with `b` so.
    #[inline]
    pub fn holds(self, a: f64, b: f64) -> bool {
        match self {
            Self::Less => a < b,
            Self::LessOrEqual => a <= b,
            Self::Equal => a == b,
            Self::NotEqual => a != b,
            Self::GreaterOrEqual => a >= b,
            Self::Greater => a > b,
        }
    }
}

/// A fuzzy inference system as plain data, mirroring a .fis file. Method names are kept as
/// strings so that any file reads and writes back unchanged; [`crate::Engine::new`] checks them.
#[derive(Debug, Clone, PartialEq)]
pub struct FuzzySystem {
    pub name: String,
    pub system_type: SystemType,
    /// `Version=` of the `[System]` section, if present (MATLAB writes `2.0`).
    pub version: Option<String>,
    pub and_method: String,
    pub or_method: String,
    pub implication_method: String,
    pub aggregation_method: String,
    pub defuzz_method: String,
    pub inputs: Vec<InputVariable>,
    pub outputs: Vec<OutputVariable>,
    pub rules: Vec<Rule>,
    /// fuzzylite's activation method (`General`, MATLAB's, for a .fis).
    pub activation: Activation,
    /// Where each part was written, for a system read by [`crate::parse_fis`] (empty for one
    /// built in code): lets [`crate::Engine::new`] name the line of what it rejects.
    pub source: SourceLines,
}

/// Where the parts of a system read from a .fis text were written (1-based line numbers), so
/// that errors found after parsing, by [`crate::Engine::new`], can name the line. Empty
/// (`SourceLines::default()`) for a system built in code, whose errors then name no line.
///
/// It only labels the system and takes no part in comparisons: two systems that differ only
/// in where they were read from are equal. Lines whose counts no longer match the system
/// (after rules, variables or terms were added or removed in code) are ignored; after other
/// edits that make them wrong, reset them with `system.source = SourceLines::default()`.
#[derive(Debug, Clone, Default)]
pub struct SourceLines {
    pub(crate) keys: SystemLines,
    pub(crate) inputs: Vec<VariableLines>,
    pub(crate) outputs: Vec<VariableLines>,
    pub(crate) rules: Vec<usize>,
}

impl PartialEq for SourceLines {
    /// Always true: where a system was written is not part of what it is.
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

impl SourceLines {
    /// True for a system built in code (no line is known).
    pub fn is_empty(&self) -> bool {
        self.keys == SystemLines::default()
            && self.inputs.is_empty()
            && self.outputs.is_empty()
            && self.rules.is_empty()
    }
}

/// Lines of the `[System]` entries that are checked after parsing.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub(crate) struct SystemLines {
    pub name: Option<usize>,
    pub num_inputs: Option<usize>,
    pub num_outputs: Option<usize>,
    pub and_method: Option<usize>,
    pub or_method: Option<usize>,
    pub implication_method: Option<usize>,
    pub aggregation_method: Option<usize>,
    pub defuzz_method: Option<usize>,
}

/// Lines of one `[InputN]` or `[OutputN]` section and of its entries.
#[derive(Debug, Clone, Default)]
pub(crate) struct VariableLines {
    pub section: usize,
    pub name: usize,
    pub range: usize,
    /// The `MFk=` line of each term.
    pub terms: Vec<usize>,
}

/// Input or output, for [`Place`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Side {
    Input,
    Output,
}

/// A part of a system whose source line an error may name.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Place {
    /// A `[System]` entry, chosen by a function of [`SystemLines`].
    Key(fn(&SystemLines) -> Option<usize>),
    /// The section of a variable.
    Section(Side, usize),
    /// The `Name=` entry of a variable.
    VariableName(Side, usize),
    /// The `Range=` entry of a variable.
    Range(Side, usize),
    /// The `MFk=` entry of term `.2` of a variable.
    Term(Side, usize, usize),
    /// The line of a rule.
    Rule(usize),
}

impl FuzzySystem {
    /// An empty Mamdani system with MATLAB's defaults (min, max, min, max, centroid).
    pub fn mamdani(name: impl Into<String>) -> Self {
        Self {
            name: name.into(),
            system_type: SystemType::Mamdani,
            version: Some("2.0".to_string()),
            and_method: "min".into(),
            or_method: "max".into(),
            implication_method: "min".into(),
            aggregation_method: "max".into(),
            defuzz_method: "centroid".into(),
            inputs: Vec::new(),
            outputs: Vec::new(),
            rules: Vec::new(),
            activation: Activation::General,
            source: SourceLines::default(),
        }
    }

    /// An empty Sugeno system with MATLAB's defaults (prod, probor, prod, sum, wtaver).
    pub fn sugeno(name: impl Into<String>) -> Self {
        Self {
            name: name.into(),
            system_type: SystemType::Sugeno,
            version: Some("2.0".to_string()),
            and_method: "prod".into(),
            or_method: "probor".into(),
            implication_method: "prod".into(),
            aggregation_method: "sum".into(),
            defuzz_method: "wtaver".into(),
            inputs: Vec::new(),
            outputs: Vec::new(),
            rules: Vec::new(),
            activation: Activation::General,
            source: SourceLines::default(),
        }
    }

    /// Position of the input called `name`.
    pub fn input_index(&self, name: &str) -> Option<usize> {
        self.inputs.iter().position(|v| v.name == name)
    }

    /// Position of the output called `name`.
    pub fn output_index(&self, name: &str) -> Option<usize> {
        self.outputs.iter().position(|v| v.name == name)
    }
}

impl FuzzySystem {
    /// Variable slot `i` of a rule's premise (the inputs, then the outputs, which a chained
    /// system's premises read): whether it is an input, its name and its terms; `None` past
    /// the last output.
    pub(crate) fn premise_variable(&self, i: usize) -> Option<(bool, &str, &[Term])> {
        match self.inputs.get(i) {
            Some(v) => Some((true, &v.name, &v.terms)),
            None => self
                .outputs
                .get(i - self.inputs.len())
                .map(|v| (false, v.name.as_str(), v.terms.as_slice())),
        }
    }

    /// The source line of `place`, if this system was read from a .fis text and the recorded
    /// lines still fit its shape.
    pub(crate) fn line_of(&self, place: Place) -> Option<usize> {
        let src = &self.source;
        let var = |side: Side, i: usize| {
            let (lines, count) = match side {
                Side::Input => (&src.inputs, self.inputs.len()),
                Side::Output => (&src.outputs, self.outputs.len()),
            };
            (lines.len() == count).then(|| lines.get(i)).flatten()
        };
        let terms = |side: Side, i: usize| match side {
            Side::Input => self.inputs.get(i).map(|v| v.terms.len()),
            Side::Output => self.outputs.get(i).map(|v| v.terms.len()),
        };
        match place {
            Place::Key(key) => key(&src.keys),
            Place::Section(side, i) => var(side, i).map(|v| v.section),
            Place::VariableName(side, i) => var(side, i).map(|v| v.name),
            Place::Range(side, i) => var(side, i).map(|v| v.range),
            Place::Term(side, i, t) => var(side, i)
                .filter(|v| Some(v.terms.len()) == terms(side, i))
                .and_then(|v| v.terms.get(t).copied()),
            Place::Rule(r) => (src.rules.len() == self.rules.len())
                .then(|| src.rules.get(r).copied())
                .flatten(),
        }
    }
}
