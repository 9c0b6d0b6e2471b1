//! The three file formats a system can be read from and written to: MATLAB's `.fis`,
//! fuzzylite's FLL (`fll`) and IEC 61131-7 FCL (`fcl`). All three read into one
//! [`Document`]: a [`FuzzySystem`] (the engine's form) and what a file says beyond it about
//! evaluation (output defaults, the sampling resolution, the input range policy).
//!
//! A reader rejects what the engine cannot evaluate exactly, naming the line and the part
//! ([`FuzzyError::Unsupported`]); a writer rejects what its format cannot express, naming the
//! part ([`FuzzyError::Inexpressible`]). Whatever both accept converts with its evaluation
//! unchanged.

mod activation;
mod beyond_fis;
mod fcl;
mod fll;
mod rule_text;
mod terms;

use std::fmt;
use std::str::FromStr;

use crate::FuzzyError;
use crate::fis::parse_fis;
use crate::options::{EngineOptions, Maxima, OutOfRange, OutputOptions, Resolution};
use crate::system::{FuzzySystem, SystemType};

pub use fcl::parse_fcl;
pub use fll::parse_fll;

/// A file format.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// MATLAB's Fuzzy Logic Toolbox `.fis`.
    Fis,
    /// fuzzylite's FuzzyLite Language `.fll` (fuzzylite 6; 5's and 7/8's spellings read too).
    Fll,
    /// IEC 61131-7 Fuzzy Control Language `.fcl` (with fuzzylite's term classes).
    Fcl,
}

impl Format {
    /// The format of a file name's extension (`fis`, `fll`, `fcl`, any case).
    pub fn from_extension(path: &str) -> Option<Format> {
        let ext = path.rsplit_once('.')?.1;
        ext.parse().ok()
    }

    pub fn as_str(self) -> &'static str {
        match self {
            Self::Fis => "fis",
            Self::Fll => "fll",
            Self::Fcl => "fcl",
        }
    }

    /// What messages call it.
    pub(crate) fn label(self) -> &'static str {
        match self {
            Self::Fis => "a .fis file",
            Self::Fll => "FLL",
            Self::Fcl => "FCL",
        }
    }
}

impl FromStr for Format {
    type Err = FuzzyError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.to_ascii_lowercase().as_str() {
            "fis" => Ok(Self::Fis),
            "fll" => Ok(Self::Fll),
            "fcl" => Ok(Self::Fcl),
            _ => Err(FuzzyError::InvalidOption {
                message: format!(
                    "unknown format '{}' (expected fis, fll or fcl)",
                    crate::error::snip(s)
                ),
            }),
        }
    }
}

impl fmt::Display for Format {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// A system as a file gives it: the system and what the file says about evaluating it.
#[derive(Debug, Clone, PartialEq)]
pub struct Document {
    pub system: FuzzySystem,
    /// Per output, the value it takes when nothing can be defuzzified; `None`: the engine's
    /// default, the middle of the range (a .fis file has none; fuzzylite's `nan` reads as
    /// `None`, see `docs/fuzzy.md`).
    pub output_defaults: Vec<Option<f64>>,
    /// The resolution the file asks for: fuzzylite's integral defuzzifiers sample
    /// `midpoint:N` (FLL `Centroid 200`); `None` when it says nothing (or outputs disagree).
    pub resolution: Option<Resolution>,
    /// fuzzylite's `lock-range` of the inputs: `Clamp` if all are locked, `Unclamped` if none
    /// is; `None` when the file says nothing.
    pub out_of_range: Option<OutOfRange>,
    /// Per output, fuzzylite's settings beyond the system (its own resolution when outputs
    /// ask for different ones); empty when the file says nothing of the kind.
    pub output_options: Vec<OutputOptions>,
    /// Whose definition of mom, som and lom the file's defuzzifiers mean: fuzzylite 6's for
    /// FLL and FCL, `None` (MATLAB's) for a .fis.
    pub maxima: Option<Maxima>,
}

impl Document {
    /// A document with nothing beyond the system.
    pub fn new(system: FuzzySystem) -> Self {
        let n = system.outputs.len();
        Document {
            system,
            output_defaults: vec![None; n],
            resolution: None,
            out_of_range: None,
            output_options: Vec::new(),
            maxima: None,
        }
    }

    /// Engine options saying what the file says (the engine's defaults elsewhere).
    pub fn options(&self) -> EngineOptions {
        let d = EngineOptions::default();
        EngineOptions {
            resolution: self.resolution.unwrap_or(d.resolution),
            out_of_range: self.out_of_range.unwrap_or(d.out_of_range),
            output_defaults: self.output_defaults.clone(),
            output_options: self.output_options.clone(),
            firing_threshold: d.firing_threshold,
            maxima: self.maxima.unwrap_or(d.maxima),
        }
    }

    /// The resolution output `k` is evaluated at, when the document says (its own, else the
    /// document's).
    pub(crate) fn output_resolution(&self, k: usize) -> Option<Resolution> {
        self.output_options
            .get(k)
            .and_then(|o| o.resolution)
            .or(self.resolution)
    }

    /// The defuzzifier of output `k`: its own, else the system's.
    pub(crate) fn defuzzifier_of(&self, k: usize) -> &str {
        match self.output_options.get(k).and_then(|o| o.defuzzifier) {
            Some(d) => d.as_str(),
            None => &self.system.defuzz_method,
        }
    }

    /// The default of output `k` as the engine takes it.
    pub(crate) fn default_of(&self, k: usize) -> f64 {
        let r = self.system.outputs[k].range;
        self.output_defaults
            .get(k)
            .copied()
            .flatten()
            .unwrap_or(0.5 * (r[0] + r[1]))
    }
}

/// Read `text` in `format`.
pub fn parse(text: &str, format: Format) -> Result<Document, FuzzyError> {
    match format {
        Format::Fis => parse_fis(text).map(Document::new),
        Format::Fll => parse_fll(text),
        Format::Fcl => parse_fcl(text),
    }
}

/// Write `doc` in `format`, or say what of it the format cannot express.
pub fn write(doc: &Document, format: Format) -> Result<String, FuzzyError> {
    let activation = doc.system.activation;
    if activation != crate::system::Activation::General && format != Format::Fll {
        return Err(FuzzyError::Inexpressible {
            format: format.label(),
            what: format!(
                "fuzzylite's activation {} (only FLL carries an activation method)",
                activation::activation_text(activation)
            ),
        });
    }
    match format {
        Format::Fis => {
            beyond_fis::check(doc)?;
            check_maxima(doc, Maxima::Matlab, Format::Fis.label())?;
            write_fis(doc)
        }
        Format::Fll => fll::write_fll(doc),
        Format::Fcl => fcl::write_fcl(doc),
    }
}

/// `doc` as a .fis text, or what of it MATLAB cannot express. A Discrete term whose points are
/// a triangle, trapezoid or ramp of heights 0 and 1 goes as that MATLAB function.
fn write_fis(doc: &Document) -> Result<String, FuzzyError> {
    let sys = fcl::matlab_polylines(&doc.system);
    check_matlab_terms(&sys)?;
    if let Some(r) = sys.rules.iter().position(|r| {
        r.hedges
            .iter()
            .chain(&r.consequent_hedges)
            .any(|h| !h.is_empty())
    }) {
        return Err(FuzzyError::Inexpressible {
            format: Format::Fis.label(),
            what: format!("rule {}: fuzzylite's hedges (MATLAB has only NOT)", r + 1),
        });
    }
    for (kind, m) in [
        ("AND", &sys.and_method),
        ("OR", &sys.or_method),
        ("implication", &sys.implication_method),
        ("aggregation", &sys.aggregation_method),
    ] {
        if let Some(class) = extra_norm_name(m, false) {
            return Err(FuzzyError::Inexpressible {
                format: Format::Fis.label(),
                what: format!("{kind} method {class} (fuzzylite's; MATLAB has no such method)"),
            });
        }
    }
    for (k, v) in sys.outputs.iter().enumerate() {
        let mid = 0.5 * (v.range[0] + v.range[1]);
        if let Some(d) = doc.output_defaults.get(k).copied().flatten()
            && d != mid
        {
            return Err(FuzzyError::Inexpressible {
                format: Format::Fis.label(),
                what: format!(
                    "output '{}': a default of {} (MATLAB always takes the middle of the range)",
                    crate::error::snip(&v.name),
                    crate::number::format_number(d)
                ),
            });
        }
    }
    Ok(sys.to_fis())
}

/// fuzzylite's norms beyond MATLAB's: the engine's method name, fuzzylite's class, FCL's
/// keyword, and whether it is a T-norm (AND and implication; else an S-norm, OR and
/// aggregation).
pub(crate) const FUZZYLITE_NORMS: [(&str, &str, &str, bool); 11] = [
    ("bounded_difference", "BoundedDifference", "BDIF", true),
    ("drastic_product", "DrasticProduct", "DPROD", true),
    ("einstein_product", "EinsteinProduct", "EPROD", true),
    ("hamacher_product", "HamacherProduct", "HPROD", true),
    ("nilpotent_minimum", "NilpotentMinimum", "NMIN", true),
    ("bounded_sum", "BoundedSum", "BSUM", false),
    ("drastic_sum", "DrasticSum", "DSUM", false),
    ("einstein_sum", "EinsteinSum", "ESUM", false),
    ("hamacher_sum", "HamacherSum", "HSUM", false),
    ("nilpotent_maximum", "NilpotentMaximum", "NMAX", false),
    ("normalized_sum", "NormalizedSum", "NSUM", false),
];

/// The engine's name of fuzzylite's norm `class` (its class or, `fcl`, its FCL keyword) in
/// the role `tnorm` (AND/implication) or not (OR/aggregation).
pub(crate) fn extra_norm(class: &str, fcl: bool, tnorm: bool) -> Option<&'static str> {
    FUZZYLITE_NORMS
        .iter()
        .find(|n| {
            (if fcl {
                n.2.eq_ignore_ascii_case(class)
            } else {
                n.1 == class
            }) && n.3 == tnorm
        })
        .map(|n| n.0)
}

pub(crate) fn extra_norm_name(method: &str, fcl: bool) -> Option<&'static str> {
    FUZZYLITE_NORMS
        .iter()
        .find(|n| n.0 == method)
        .map(|n| if fcl { n.2 } else { n.1 })
}

/// The terms MATLAB has no function for (fuzzylite's own shapes) cannot go into a .fis.
fn check_matlab_terms(system: &FuzzySystem) -> Result<(), FuzzyError> {
    let inputs = system.inputs.iter().map(|v| (&v.name, &v.terms));
    let vars = inputs.chain(system.outputs.iter().map(|v| (&v.name, &v.terms)));
    for (name, terms) in vars {
        for t in terms {
            if matches!(
                t.mf_type.as_str(),
                "rectangle" | "spike" | "cosine" | "concave" | "binary" | "function" | "discrete"
            ) {
                return Err(FuzzyError::Inexpressible {
                    format: Format::Fis.label(),
                    what: format!(
                        "variable '{}', term '{}': fuzzylite's {} has no MATLAB membership function{}",
                        crate::error::snip(name),
                        crate::error::snip(&t.name),
                        t.mf_type,
                        if t.mf_type == "discrete" {
                            " (only a triangle, trapezoid or ramp of heights 0 and 1 with increasing x has one)"
                        } else {
                            ""
                        }
                    ),
                });
            }
        }
    }
    Ok(())
}

/// Checks every writer of fuzzylite's semantics makes: Sugeno rules must conclude on every
/// output (fuzzylite averages over the rules that conclude on an output, MATLAB over all
/// rules), and mom, som and lom must mean fuzzylite 6's (see [`check_maxima`]).
pub(crate) fn check_fuzzylite_semantics(
    doc: &Document,
    format: &'static str,
) -> Result<(), FuzzyError> {
    let system = &doc.system;
    let inexpressible = |what: String| FuzzyError::Inexpressible { format, what };
    if system.system_type == SystemType::Sugeno {
        // An output with its own defuzzifier already averages fuzzylite's way.
        let matlab = |k: usize| {
            doc.output_options
                .get(k)
                .is_none_or(|o| o.defuzzifier.is_none())
        };
        for (r, rule) in system.rules.iter().enumerate() {
            if let Some(k) =
                (0..rule.consequents.len()).find(|&k| rule.consequents[k] == 0 && matlab(k))
            {
                return Err(inexpressible(format!(
                    "rule {}: no consequent for output {} of a Sugeno system (MATLAB counts the rule's firing strength in the weighted average, fuzzylite does not)",
                    r + 1,
                    k + 1
                )));
            }
        }
    }
    check_maxima(doc, Maxima::Fuzzylite, format)
}

/// The maxima a target format's readers take (`target`) say what `doc`'s mom, som and lom
/// mean, or the conversion is refused where the two definitions can differ: mom always
/// (several plateaus), som and lom on a range reaching below 0 (magnitude or position).
pub(crate) fn check_maxima(
    doc: &Document,
    target: Maxima,
    format: &'static str,
) -> Result<(), FuzzyError> {
    let own = doc.maxima.unwrap_or_default();
    if own == target {
        return Ok(());
    }
    let says = |m: Maxima| match m {
        Maxima::Matlab => "MATLAB's",
        Maxima::Fuzzylite => "fuzzylite 6's",
    };
    for (k, v) in doc.system.outputs.iter().enumerate() {
        let name = crate::error::snip(&v.name);
        let why = match doc.defuzzifier_of(k) {
            "mom" => {
                "one takes the mean of every maximal x, the other the middle of the first maximal plateau"
            }
            "som" | "lom" if v.range[0] < 0.0 => {
                "its range reaches below 0, where one picks by magnitude and the other by position"
            }
            _ => continue,
        };
        return Err(FuzzyError::Inexpressible {
            format,
            what: format!(
                "{} on output '{name}' as {} definition, which the target reads as {} ({why})",
                doc.defuzzifier_of(k),
                says(own),
                says(target)
            ),
        });
    }
    Ok(())
}

/// Every Function term's formula parses and names what it can read; an error names the
/// line of the term (`lines[k][t]` for term t of output k).
pub(crate) fn check_formulas(system: &FuzzySystem, lines: &[Vec<usize>]) -> Result<(), FuzzyError> {
    for (k, v) in system.outputs.iter().enumerate() {
        for (t, term) in v.terms.iter().enumerate() {
            if term.mf_type == "function" {
                crate::function::compile(system, k, term)
                    .map_err(|e| e.at(lines.get(k).and_then(|l| l.get(t)).copied()))?;
            }
        }
    }
    Ok(())
}

/// fuzzylite averages a Takagi-Sugeno output over the rules that conclude on it: in a Sugeno
/// document read from FLL or FCL, an output some rule leaves out gets its own defuzzifier (the
/// system's), which makes the engine average it so (MATLAB averages over every rule).
pub(crate) fn average_own_rules(doc: &mut Document) {
    if doc.system.system_type != SystemType::Sugeno {
        return;
    }
    let Ok(d) = doc
        .system
        .defuzz_method
        .parse::<crate::system::Defuzzifier>()
    else {
        return;
    };
    for k in 0..doc.system.outputs.len() {
        if doc
            .system
            .rules
            .iter()
            .any(|r| r.consequents.get(k) == Some(&0))
        {
            if doc.output_options.len() <= k {
                doc.output_options
                    .resize(doc.system.outputs.len(), OutputOptions::default());
            }
            doc.output_options[k].defuzzifier.get_or_insert(d);
        }
    }
}

/// Words the rule grammar of FLL and FCL reserves (in any case).
const KEYWORDS: [&str; 13] = [
    "if",
    "then",
    "and",
    "or",
    "is",
    "not",
    "with",
    "any",
    "very",
    "somewhat",
    "extremely",
    "seldom",
    "none",
];

/// Check that a variable or term name can be written as one word of FLL or FCL: ASCII letters,
/// digits and `_`, not starting with a digit, not a keyword.
pub(crate) fn check_name(format: &'static str, what: &str, name: &str) -> Result<(), FuzzyError> {
    let word = !name.is_empty()
        && !name.starts_with(|c: char| c.is_ascii_digit())
        && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
    let keyword = KEYWORDS.iter().any(|k| k.eq_ignore_ascii_case(name));
    if word && !keyword {
        return Ok(());
    }
    Err(FuzzyError::Inexpressible {
        format,
        what: format!(
            "{what} name {:?} (a name must be one word of letters, digits and _, not a keyword)",
            crate::error::snip(name)
        ),
    })
}

/// Every variable and term name of `system` checked with [`check_name`].
pub(crate) fn check_names(system: &FuzzySystem, format: &'static str) -> Result<(), FuzzyError> {
    let vars = system
        .inputs
        .iter()
        .map(|v| ("input", &v.name, &v.terms))
        .chain(system.outputs.iter().map(|v| ("output", &v.name, &v.terms)));
    for (kind, name, terms) in vars {
        check_name(format, kind, name)?;
        for t in terms {
            check_name(
                format,
                &format!("{kind} '{}': term", crate::error::snip(name)),
                &t.name,
            )?;
        }
    }
    Ok(())
}

/// The system's name as one word (FCL) or one line (FLL): anything else becomes `_`. The
/// name takes no part in evaluation.
pub(crate) fn plain_name(name: &str, one_word: bool) -> String {
    let s: String = name
        .chars()
        .map(|c| {
            let ok = if one_word {
                c.is_ascii_alphanumeric() || c == '_'
            } else {
                !c.is_control() && c != '#'
            };
            if ok { c } else { '_' }
        })
        .collect();
    if s.trim().is_empty() {
        "system".into()
    } else {
        s.trim().to_string()
    }
}
