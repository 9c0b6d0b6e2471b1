//! fuzzylite's FuzzyLite Language: `key: value` lines under `Engine:`, `InputVariable:`,
//! `OutputVariable:` and `RuleBlock:`, `#` comments. fuzzylite 6's keys, with 5's spellings
//! (`accumulation`, `lock-valid`, `activation: <T-norm>` for the implication) and 7/8's
//! (`WeightedAverage` without a type) read as well.

use crate::FuzzyError;
use crate::error::snip;
use crate::number::format_number;
use crate::options::{Maxima, OutOfRange, OutputOptions, Resolution};
use crate::system::{Activation, FuzzySystem, InputVariable, OutputVariable, SystemType, Term};

use super::activation::{activation_text, parse_activation};
use super::rule_text::{parse_rule, rule_text};
use super::terms::{from_fuzzylite, to_fuzzylite};
use super::{Document, Format, check_fuzzylite_semantics, check_names, plain_name};

const FORMAT: &str = "FLL";

fn syntax(line: usize, expected: impl Into<String>, found: &str) -> FuzzyError {
    FuzzyError::Parse {
        line,
        expected: expected.into(),
        found: if found.is_empty() {
            "nothing".into()
        } else {
            format!("{:?}", snip(found))
        },
    }
}

fn unsupported(line: usize, what: String) -> FuzzyError {
    FuzzyError::Unsupported {
        format: FORMAT,
        what,
    }
    .at(Some(line))
}

/// A number as fuzzylite writes it (`nan`, `inf`, `-inf` included).
pub(super) fn number(line: usize, tok: &str, what: &str) -> Result<f64, FuzzyError> {
    match tok.to_ascii_lowercase().as_str() {
        "nan" => Ok(f64::NAN),
        "inf" | "+inf" => Ok(f64::INFINITY),
        "-inf" => Ok(f64::NEG_INFINITY),
        t => t
            .parse::<f64>()
            .ok()
            .filter(|x| x.is_finite())
            .ok_or_else(|| syntax(line, what, tok)),
    }
}

fn boolean(line: usize, v: &str) -> Result<bool, FuzzyError> {
    match v {
        "true" => Ok(true),
        "false" => Ok(false),
        _ => Err(syntax(line, "true or false", v)),
    }
}

#[derive(Default)]
struct Var {
    line: usize,
    name: String,
    range: Option<(usize, [f64; 2])>,
    /// (line, name, class, parameters)
    terms: Vec<(usize, String, String, Vec<f64>)>,
    /// The formulas of its Function terms: (line, name, formula).
    functions: Vec<(usize, String, String)>,
    lock_range: Option<bool>,
    default: Option<f64>,
    lock_previous: bool,
    defuzzifier: Option<(usize, String)>,
    aggregation: Option<(usize, String)>,
}

#[derive(Default)]
struct Block {
    line: usize,
    conjunction: Option<(usize, String)>,
    disjunction: Option<(usize, String)>,
    implication: Option<(usize, String)>,
    activation: Option<(usize, String)>,
    rules: Vec<(usize, String)>,
}

enum Current {
    None,
    Input,
    Output,
    Block,
}

#[derive(Default)]
struct Sections {
    name: String,
    inputs: Vec<Var>,
    outputs: Vec<Var>,
    blocks: Vec<Block>,
}

const T_NORMS: [&str; 2] = ["Minimum", "AlgebraicProduct"];
const OTHER_T_NORMS: [&str; 6] = [
    "BoundedDifference",
    "DrasticProduct",
    "EinsteinProduct",
    "HamacherProduct",
    "NilpotentMinimum",
    "TNormFunction",
];

/// Read the lines into sections, checking keys and value syntax.
fn sections(text: &str) -> Result<Sections, FuzzyError> {
    let mut s = Sections::default();
    let mut cur = Current::None;
    let mut seen_any = false;
    for (i, raw) in text.lines().enumerate() {
        let line = i + 1;
        let content = raw.split('#').next().unwrap_or("").trim();
        if content.is_empty() {
            continue;
        }
        seen_any = true;
        let Some((key, value)) = content.split_once(':') else {
            return Err(syntax(line, "a 'key: value' line", content));
        };
        let (key, value) = (key.trim(), value.trim());
        match key {
            "Engine" => s.name = value.to_string(),
            "description" => {}
            "InputVariable" | "OutputVariable" => {
                let var = Var {
                    line,
                    name: value.to_string(),
                    ..Var::default()
                };
                if key == "InputVariable" {
                    s.inputs.push(var);
                    cur = Current::Input;
                } else {
                    s.outputs.push(var);
                    cur = Current::Output;
                }
            }
            "RuleBlock" => {
                s.blocks.push(Block {
                    line,
                    ..Block::default()
                });
                cur = Current::Block;
            }
            _ => match cur {
                Current::None => {
                    return Err(syntax(
                        line,
                        "Engine:, InputVariable:, OutputVariable: or RuleBlock:",
                        content,
                    ));
                }
                Current::Input | Current::Output => {
                    let is_input = matches!(cur, Current::Input);
                    let var = if is_input {
                        s.inputs.last_mut()
                    } else {
                        s.outputs.last_mut()
                    }
                    .expect("a section was opened");
                    variable_key(var, is_input, line, key, value)?;
                }
                Current::Block => {
                    let b = s.blocks.last_mut().expect("a section was opened");
                    block_key(b, line, key, value)?;
                }
            },
        }
    }
    if !seen_any {
        return Err(FuzzyError::EmptyFile {
            expected: "an `Engine:` line and variables",
        });
    }
    Ok(s)
}

fn variable_key(
    var: &mut Var,
    is_input: bool,
    line: usize,
    key: &str,
    value: &str,
) -> Result<(), FuzzyError> {
    match (key, is_input) {
        ("enabled", _) => {
            if !boolean(line, value)? {
                return Err(unsupported(line, "a disabled variable".into()));
            }
        }
        ("range", _) => {
            let p: Vec<&str> = value.split_whitespace().collect();
            if p.len() != 2 {
                return Err(syntax(line, "a range 'minimum maximum'", value));
            }
            let lo = number(line, p[0], "a number")?;
            let hi = number(line, p[1], "a number")?;
            var.range = Some((line, [lo, hi]));
        }
        ("lock-range", _) => var.lock_range = Some(boolean(line, value)?),
        ("term", _) => {
            let p: Vec<&str> = value.split_whitespace().collect();
            if p.len() < 2 {
                return Err(syntax(line, "a term 'name Class parameters…'", value));
            }
            if p[1] == "Function" {
                // What follows the name and the class, as written.
                let after_name = value.trim_start()[p[0].len()..].trim_start();
                let formula = after_name[p[1].len()..].trim();
                var.functions
                    .push((line, p[0].to_string(), formula.to_string()));
                var.terms
                    .push((line, p[0].to_string(), "Function".into(), Vec::new()));
                return Ok(());
            }
            if p.len() > 2 + 4096 {
                return Err(syntax(line, "at most 4096 parameters", "more"));
            }
            let params = p[2..]
                .iter()
                .map(|t| number(line, t, "a number"))
                .collect::<Result<Vec<_>, _>>()?;
            var.terms
                .push((line, p[0].to_string(), p[1].to_string(), params));
        }
        ("default", false) => var.default = Some(number(line, value, "a number or nan")?),
        ("lock-previous" | "lock-valid", false) => var.lock_previous = boolean(line, value)?,
        ("defuzzifier", false) => var.defuzzifier = Some((line, value.to_string())),
        ("aggregation" | "accumulation", false) => {
            var.aggregation = Some((line, value.to_string()));
        }
        _ => {
            let expected = if is_input {
                "an input key: enabled, range, lock-range, term"
            } else {
                "an output key: enabled, range, lock-range, aggregation, defuzzifier, default, lock-previous, term"
            };
            return Err(syntax(line, expected, key));
        }
    }
    Ok(())
}

fn block_key(b: &mut Block, line: usize, key: &str, value: &str) -> Result<(), FuzzyError> {
    let v = Some((line, value.to_string()));
    match key {
        "enabled" => {
            if !boolean(line, value)? {
                return Err(unsupported(line, "a disabled rule block".into()));
            }
        }
        "conjunction" => b.conjunction = v,
        "disjunction" => b.disjunction = v,
        "implication" => b.implication = v,
        // fuzzylite 5 called the implication "activation".
        "activation" if T_NORMS.contains(&value) || OTHER_T_NORMS.contains(&value) => {
            b.implication = v;
        }
        "activation" => b.activation = v,
        "rule" => {
            if b.rules.len() >= 1 << 20 {
                return Err(syntax(line, "at most 2^20 rules", "more"));
            }
            b.rules.push((line, value.to_string()));
        }
        _ => {
            return Err(syntax(
                line,
                "a rule block key: enabled, conjunction, disjunction, implication, activation, rule",
                key,
            ));
        }
    }
    Ok(())
}

/// fuzzylite's norm name as MATLAB's method, for `kind`.
fn method(entry: &Option<(usize, String)>, kind: &str) -> Result<Option<&'static str>, FuzzyError> {
    let Some((line, name)) = entry else {
        return Ok(None);
    };
    // fuzzylite's further norms (written before the match: `if let` guards need Rust 1.94).
    let extra = super::extra_norm(name, false, matches!(kind, "conjunction" | "implication"));
    let m = match (kind, name.as_str()) {
        (_, "none" | "") => return Ok(None),
        ("conjunction" | "implication", "Minimum") => "min",
        ("conjunction" | "implication", "AlgebraicProduct") => "prod",
        ("disjunction" | "aggregation", "Maximum") => "max",
        ("disjunction" | "aggregation", "AlgebraicSum") => "probor",
        ("aggregation", "UnboundedSum") => "sum",
        _ if extra.is_some() => extra.unwrap_or_default(),
        _ => {
            let supported = match kind {
                "conjunction" => {
                    "Minimum, AlgebraicProduct, BoundedDifference, DrasticProduct, EinsteinProduct, HamacherProduct, NilpotentMinimum"
                }
                "implication" => {
                    "Minimum, AlgebraicProduct, BoundedDifference, DrasticProduct, EinsteinProduct, HamacherProduct, NilpotentMinimum"
                }
                "disjunction" => {
                    "Maximum, AlgebraicSum, BoundedSum, DrasticSum, EinsteinSum, HamacherSum, NilpotentMaximum, NormalizedSum"
                }
                _ => {
                    "Maximum, AlgebraicSum, UnboundedSum, BoundedSum, DrasticSum, EinsteinSum, HamacherSum, NilpotentMaximum, NormalizedSum"
                }
            };
            // fuzzylite writes these by class name only: no file carries their formula.
            let why = if matches!(name.as_str(), "TNormFunction" | "SNormFunction") {
                "; FLL names the class without its formula, so no file says which function it is"
            } else {
                ""
            };
            return Err(unsupported(
                *line,
                format!(
                    "{kind} '{}' (supported: {supported}, none{why})",
                    snip(name)
                ),
            ));
        }
    };
    Ok(Some(m))
}

/// All entries agree (or are absent); the first present one, with its line.
fn common<'a>(
    entries: impl Iterator<Item = &'a Option<(usize, String)>>,
    what: &str,
) -> Result<&'a Option<(usize, String)>, FuzzyError> {
    let mut first: Option<&Option<(usize, String)>> = None;
    // `none` (a block or output that does not use the method) agrees with anything.
    for e in entries.filter(|e| e.as_ref().is_none_or(|(_, v)| v != "none" && !v.is_empty())) {
        if let (Some(f), Some((line, v))) = (first.and_then(|f| f.as_ref()), e) {
            if f.1 != *v {
                return Err(unsupported(
                    *line,
                    format!(
                        "{what} '{}' where another says '{}' (the engine has one)",
                        snip(v),
                        snip(&f.1)
                    ),
                ));
            }
        } else if e.is_some() && first.is_none_or(|f| f.is_none()) {
            first = Some(e);
        }
    }
    Ok(first.unwrap_or(&None))
}

/// Read an FLL text.
pub fn parse_fll(text: &str) -> Result<Document, FuzzyError> {
    let s = sections(crate::fis::without_bom(text))?;
    let sugeno = system_type(&s)?;
    let mut system = if sugeno {
        FuzzySystem::sugeno(name_or(&s.name))
    } else {
        FuzzySystem::mamdani(name_or(&s.name))
    };
    system.version = None;
    for v in &s.inputs {
        let (range, terms) = variable(v, &s.inputs)?;
        system.inputs.push(InputVariable {
            name: v.name.clone(),
            range,
            terms,
        });
    }
    let mut defaults = Vec::new();
    for v in &s.outputs {
        let (range, terms) = variable(v, &s.inputs)?;
        system.outputs.push(OutputVariable {
            name: v.name.clone(),
            range,
            terms,
        });
        defaults.push(v.default.filter(|d| !d.is_nan()));
    }
    let (own, norms) = methods(&s, &mut system, sugeno)?;
    let (resolution, output_options) = resolutions(own);
    for b in &s.blocks {
        for (line, text) in &b.rules {
            let rule = parse_rule(FORMAT, *line, text, &system)?;
            super::rule_text::check_norms(FORMAT, *line, &rule, norms)?;
            system.rules.push(rule);
        }
    }
    let locks: Vec<bool> = s
        .inputs
        .iter()
        .map(|v| v.lock_range.unwrap_or(false))
        .collect();
    let out_of_range = if locks.iter().all(|&l| l) {
        Some(OutOfRange::Clamp)
    } else if locks.iter().all(|&l| !l) {
        Some(OutOfRange::Unclamped)
    } else {
        let v = s
            .inputs
            .iter()
            .find(|v| v.lock_range == Some(true))
            .expect("one is locked");
        return Err(unsupported(
            v.line,
            "lock-range on some inputs and not on others (the engine has one policy)".into(),
        ));
    };
    let mut doc = Document {
        output_defaults: defaults,
        system,
        resolution,
        out_of_range,
        output_options,
        maxima: Some(Maxima::Fuzzylite),
    };
    let lines: Vec<Vec<usize>> = s
        .outputs
        .iter()
        .map(|v| v.terms.iter().map(|t| t.0).collect())
        .collect();
    super::check_formulas(&doc.system, &lines)?;
    super::average_own_rules(&mut doc);
    Ok(doc)
}

fn name_or(name: &str) -> String {
    if name.is_empty() {
        "fuzzylite".into()
    } else {
        name.to_string()
    }
}

/// Whether an output's terms are Takagi-Sugeno's (Constant, Linear): all or none of them.
fn crisp_terms(v: &Var) -> Result<bool, FuzzyError> {
    // A Function is a Takagi-Sugeno term under a weighted defuzzifier, else a fuzzy set.
    let weighted = v
        .defuzzifier
        .as_ref()
        .is_some_and(|d| d.1.trim_start().starts_with("Weighted"));
    let crisp = |c: &str| c == "Constant" || c == "Linear" || (c == "Function" && weighted);
    let n = v.terms.iter().filter(|t| crisp(&t.2)).count();
    if n != 0 && n != v.terms.len() {
        let t = v.terms.iter().find(|t| !crisp(&t.2)).expect("one is fuzzy");
        return Err(unsupported(
            t.0,
            format!(
                "output '{}' mixing Takagi-Sugeno (Constant, Linear) and fuzzy terms",
                snip(&v.name)
            ),
        ));
    }
    Ok(n != 0)
}

/// Sugeno when every output's terms are Constant or Linear; else Mamdani, whose outputs of
/// such terms are the Takagi-Sugeno outputs of a hybrid engine.
fn system_type(s: &Sections) -> Result<bool, FuzzyError> {
    let mut all = !s.outputs.is_empty();
    for v in &s.outputs {
        all &= crisp_terms(v)?;
    }
    Ok(all)
}

fn variable(v: &Var, inputs: &[Var]) -> Result<([f64; 2], Vec<Term>), FuzzyError> {
    let Some((rline, range)) = v.range else {
        return Err(syntax(
            v.line,
            format!("a range for '{}'", snip(&v.name)),
            "none",
        ));
    };
    if range.iter().any(|x| !x.is_finite()) {
        return Err(unsupported(rline, "an infinite range".into()));
    }
    let mut terms = Vec::with_capacity(v.terms.len());
    for (line, name, class, params) in &v.terms {
        if class == "Function" {
            let f = v.functions.iter().find(|f| f.0 == *line).expect("kept");
            let t =
                super::terms::function_term(&v.name, name, &f.2).map_err(|e| e.at(Some(*line)))?;
            terms.push(t);
            continue;
        }
        let what = format!("variable '{}', term '{}'", snip(&v.name), snip(name));
        let t = from_fuzzylite(FORMAT, &what, name, class, params, inputs.len())
            .map_err(|e| e.at(Some(*line)))?;
        terms.push(t);
    }
    Ok((range, terms))
}

/// The rule blocks' activation method, into `system`.
fn activation(s: &Sections, system: &mut FuzzySystem) -> Result<(), FuzzyError> {
    let act = common(s.blocks.iter().map(|b| &b.activation), "activation")?;
    if let Some((line, a)) = act
        && a != "none"
    {
        system.activation = parse_activation(a).map_err(|why| syntax(*line, why, a))?;
        // fuzzylite activates each rule block apart: merged, First, Highest, Proportional …
        // would choose among all the rules at once.
        if s.blocks.len() > 1 && system.activation != Activation::General {
            return Err(unsupported(
                s.blocks[1].line,
                format!(
                    "several rule blocks with activation {} (fuzzylite activates each block \
                     apart; the engine has one block)",
                    snip(a)
                ),
            ));
        }
    }
    Ok(())
}

/// The methods of the rule blocks and outputs, into `system`; the resolution they ask for,
/// and whether a conjunction and a disjunction are given (not `none` nor missing).
fn methods(
    s: &Sections,
    system: &mut FuzzySystem,
    sugeno: bool,
) -> Result<(Vec<OutputOptions>, (bool, bool)), FuzzyError> {
    let conj = common(s.blocks.iter().map(|b| &b.conjunction), "conjunction")?;
    let disj = common(s.blocks.iter().map(|b| &b.disjunction), "disjunction")?;
    let imp = common(s.blocks.iter().map(|b| &b.implication), "implication")?;
    activation(s, system)?;
    let (and, or) = (method(conj, "conjunction")?, method(disj, "disjunction")?);
    if let Some(m) = and {
        system.and_method = m.into();
    }
    if let Some(m) = or {
        system.or_method = m.into();
    }
    let integral_output = s.outputs.iter().any(|v| {
        v.defuzzifier
            .as_ref()
            .is_some_and(|d| !d.1.trim_start().starts_with("Weighted"))
    });
    match method(imp, "implication")? {
        Some(m) => system.implication_method = m.into(),
        None if !sugeno && integral_output && !s.blocks.is_empty() => {
            let line = imp.as_ref().map_or(s.blocks[0].line, |e| e.0);
            return Err(syntax(
                line,
                "an implication (Minimum or AlgebraicProduct)",
                "none",
            ));
        }
        None => {}
    }
    let integral = |v: &&Var| {
        v.defuzzifier
            .as_ref()
            .is_some_and(|d| !d.1.trim_start().starts_with("Weighted"))
    };
    // Only the outputs defuzzified from their fuzzy set aggregate it.
    let agg = common(
        s.outputs.iter().filter(integral).map(|v| &v.aggregation),
        "aggregation",
    )?;
    if let Some(m) = method(agg, "aggregation")? {
        system.aggregation_method = m.into();
    } else if let Some(v) = s.outputs.iter().find(integral) {
        let line = agg.as_ref().map_or(v.line, |e| e.0);
        return Err(syntax(
            line,
            "an aggregation (Maximum, AlgebraicSum or UnboundedSum)",
            "none",
        ));
    }
    let mut own = Vec::with_capacity(s.outputs.len());
    for v in &s.outputs {
        let resolution = defuzzifier(v, crisp_terms(v)?)?;
        let entry = v.defuzzifier.as_ref().expect("checked");
        let name = defuzzifier_name(entry)?;
        own.push((name, resolution));
    }
    // The system's defuzzifier: the first output's, or a Mamdani system's first integral
    // one (centroid if none is: a Tsukamoto engine); outputs that differ have their own.
    let weighted = |n: &str| n == "wtaver" || n == "wtsum";
    let base = if sugeno {
        own.first().map_or("wtaver", |o| o.0)
    } else {
        own.iter()
            .map(|o| o.0)
            .find(|n| !weighted(n))
            .unwrap_or("centroid")
    };
    system.defuzz_method = base.into();
    let options = own
        .iter()
        .zip(&s.outputs)
        .map(|(&(name, resolution), v)| {
            let d: crate::system::Defuzzifier = name.parse().expect("a known name");
            OutputOptions {
                resolution: resolution.map(Resolution::Midpoint),
                defuzzifier: (name != base).then_some(d),
                lock_previous: v.lock_previous,
                lock_range: v.lock_range == Some(true),
            }
        })
        .collect();
    Ok((options, (and.is_some(), or.is_some())))
}

/// One resolution for the document when every integral output asks for the same (kept out
/// of the outputs' options), else each output's own; no options when none has any.
fn resolutions(mut own: Vec<OutputOptions>) -> (Option<Resolution>, Vec<OutputOptions>) {
    let mut asked = own.iter().filter_map(|o| o.resolution);
    let common = match asked.next() {
        Some(r) if asked.all(|x| x == r) => Some(r),
        _ => None,
    };
    if common.is_some() {
        for o in &mut own {
            o.resolution = None;
        }
    }
    if own.iter().all(|o| *o == OutputOptions::default()) {
        own.clear();
    }
    (common, own)
}

/// The resolution an output's integral defuzzifier asks for (checked).
fn defuzzifier(v: &Var, crisp: bool) -> Result<Option<usize>, FuzzyError> {
    let Some((line, text)) = &v.defuzzifier else {
        return Err(syntax(
            v.line,
            format!("a defuzzifier for '{}'", snip(&v.name)),
            "none",
        ));
    };
    let mut p = text.split_whitespace();
    let class = p.next().unwrap_or("");
    let arg = p.next();
    if let Some(extra) = p.next() {
        return Err(syntax(*line, "a defuzzifier 'Class [parameter]'", extra));
    }
    let integral = matches!(
        class,
        "Centroid" | "Bisector" | "MeanOfMaximum" | "SmallestOfMaximum" | "LargestOfMaximum"
    );
    if integral && crisp {
        return Err(unsupported(
            *line,
            format!(
                "defuzzifier {class} on a Takagi-Sugeno output '{}'",
                snip(&v.name)
            ),
        ));
    }
    if !integral {
        // Weighted: Takagi-Sugeno on Constant and Linear terms, Tsukamoto on fuzzy ones.
        let own = if crisp { "TakagiSugeno" } else { "Tsukamoto" };
        if !crisp {
            check_monotonic(v)?;
        }
        return match arg {
            None | Some("Automatic") => Ok(None),
            Some(a) if a == own => Ok(None),
            Some(a) => Err(unsupported(
                *line,
                format!(
                    "{class} of type '{}' on output '{}' (supported: Automatic, {own})",
                    snip(a),
                    snip(&v.name)
                ),
            )),
        };
    }
    match arg {
        None => Ok(Some(100)),
        Some(a) => {
            let n = number(*line, a, "a resolution (a whole number from 1 to 1000000)")?;
            if !(n >= 1.0 && n <= crate::options::MAX_SAMPLES as f64 && n.fract() == 0.0) {
                return Err(syntax(
                    *line,
                    "a resolution (a whole number from 1 to 1000000)",
                    a,
                ));
            }
            Ok(Some(n as usize))
        }
    }
}

/// fuzzylite's term classes Tsukamoto's inference inverts.
pub(super) const MONOTONIC: &str = "Ramp, Sigmoid, SShape, ZShape, Concave";

/// Every term of a Tsukamoto output (fuzzy terms, weighted defuzzifier) is monotonic.
fn check_monotonic(v: &Var) -> Result<(), FuzzyError> {
    for (line, name, class, _) in &v.terms {
        if !MONOTONIC.split(", ").any(|c| c == class) {
            return Err(unsupported(
                *line,
                format!(
                    "output '{}', term '{}': {class} in a Tsukamoto output (a weighted defuzzifier on fuzzy terms needs monotonic ones: {MONOTONIC})",
                    snip(&v.name),
                    snip(name)
                ),
            ));
        }
    }
    Ok(())
}

fn defuzzifier_name((line, text): &(usize, String)) -> Result<&'static str, FuzzyError> {
    let class = text.split_whitespace().next().unwrap_or("");
    match class {
        "Centroid" => Ok("centroid"),
        "Bisector" => Ok("bisector"),
        "MeanOfMaximum" => Ok("mom"),
        "SmallestOfMaximum" => Ok("som"),
        "LargestOfMaximum" => Ok("lom"),
        "WeightedAverage" => Ok("wtaver"),
        "WeightedSum" => Ok("wtsum"),
        _ => Err(unsupported(
            *line,
            format!(
                "defuzzifier '{}' (supported: Centroid, Bisector, MeanOfMaximum, SmallestOfMaximum, LargestOfMaximum, WeightedAverage, WeightedSum)",
                snip(class)
            ),
        )),
    }
}

fn inexpressible(what: String) -> FuzzyError {
    FuzzyError::Inexpressible {
        format: Format::Fll.label(),
        what,
    }
}

/// fuzzylite's name of a MATLAB method.
pub(super) fn fuzzylite_method(kind: &str, m: &str) -> Result<&'static str, FuzzyError> {
    let extra = matches!(kind, "and" | "or" | "implication" | "aggregation")
        .then(|| super::extra_norm_name(m, false))
        .flatten();
    Ok(match (kind, m) {
        ("and" | "implication", "min") => "Minimum",
        ("and" | "implication", "prod") => "AlgebraicProduct",
        ("or" | "aggregation", "max") => "Maximum",
        ("or" | "aggregation", "probor") => "AlgebraicSum",
        ("aggregation", "sum") => "UnboundedSum",
        _ if extra.is_some() => extra.unwrap_or_default(),
        ("defuzz", "centroid") => "Centroid",
        ("defuzz", "bisector") => "Bisector",
        ("defuzz", "mom") => "MeanOfMaximum",
        ("defuzz", "som") => "SmallestOfMaximum",
        ("defuzz", "lom") => "LargestOfMaximum",
        ("defuzz", "wtaver") => "WeightedAverage",
        ("defuzz", "wtsum") => "WeightedSum",
        _ => return Err(inexpressible(format!("{kind} method '{}'", snip(m)))),
    })
}

/// Whether an output's terms are all Takagi-Sugeno's (`constant`, `linear`).
pub(super) fn crisp_output(v: &OutputVariable) -> bool {
    !v.terms.is_empty()
        && v.terms
            .iter()
            .all(|t| matches!(t.mf_type.as_str(), "constant" | "linear" | "function"))
}

/// One `term:` line of variable `var`.
fn term_line(out: &mut String, sys: &FuzzySystem, var: &str, t: &Term) -> Result<(), FuzzyError> {
    if let Some(formula) = super::terms::function_text(sys, var, t, Format::Fll.label())? {
        out.push_str(&format!("  term: {} Function {formula}\n", t.name));
        return Ok(());
    }
    let (class, p) = to_fuzzylite(t).map_err(|why| {
        inexpressible(format!(
            "variable '{}', term '{}': {why}",
            snip(var),
            snip(&t.name)
        ))
    })?;
    out.push_str(&format!("  term: {} {class}", t.name));
    for x in p {
        out.push(' ');
        out.push_str(&format_number(x));
    }
    out.push('\n');
    Ok(())
}

/// Write a document as FLL (fuzzylite 6 syntax, which 7 and 8 read).
pub(super) fn write_fll(doc: &Document) -> Result<String, FuzzyError> {
    let sys = &doc.system;
    check_fuzzylite_semantics(doc, Format::Fll.label())?;
    check_names(sys, Format::Fll.label())?;
    let sugeno = sys.system_type == SystemType::Sugeno;
    let lock_inputs = doc.out_of_range != Some(OutOfRange::Unclamped);
    let resolution = |k: usize| match doc.output_resolution(k) {
        Some(Resolution::Midpoint(n)) => n,
        _ => 100,
    };
    let mut out = format!("Engine: {}\n", plain_name(&sys.name, false));
    for v in &sys.inputs {
        out.push_str(&format!(
            "InputVariable: {}\n  enabled: true\n  range: {} {}\n  lock-range: {lock_inputs}\n",
            v.name,
            format_number(v.range[0]),
            format_number(v.range[1])
        ));
        for t in &v.terms {
            term_line(&mut out, sys, &v.name, t)?;
        }
    }
    for (k, v) in sys.outputs.iter().enumerate() {
        let own = doc.output_options.get(k).copied().unwrap_or_default();
        let name = doc.defuzzifier_of(k);
        let defuzz = fuzzylite_method("defuzz", name)?;
        let (agg, def) = if name == "wtaver" || name == "wtsum" {
            let kind = if sugeno || crisp_output(v) {
                "TakagiSugeno"
            } else {
                "Tsukamoto"
            };
            ("none".to_string(), format!("{defuzz} {kind}"))
        } else {
            (
                fuzzylite_method("aggregation", &sys.aggregation_method)?.to_string(),
                format!("{defuzz} {}", resolution(k)),
            )
        };
        out.push_str(&format!(
            "OutputVariable: {}\n  enabled: true\n  range: {} {}\n  lock-range: {}\n  aggregation: {agg}\n  defuzzifier: {def}\n  default: {}\n  lock-previous: {}\n",
            v.name,
            format_number(v.range[0]),
            format_number(v.range[1]),
            own.lock_range,
            format_number(doc.default_of(k)),
            own.lock_previous,
        ));
        for t in &v.terms {
            term_line(&mut out, sys, &v.name, t)?;
        }
    }
    let integral =
        (0..sys.outputs.len()).any(|k| !matches!(doc.defuzzifier_of(k), "wtaver" | "wtsum"));
    let implication = if sugeno || !integral {
        "none"
    } else {
        fuzzylite_method("implication", &sys.implication_method)?
    };
    out.push_str(&format!(
        "RuleBlock: rules\n  enabled: true\n  conjunction: {}\n  disjunction: {}\n  implication: {implication}\n  activation: {}\n",
        fuzzylite_method("and", &sys.and_method)?,
        fuzzylite_method("or", &sys.or_method)?,
        activation_text(sys.activation),
    ));
    let kw = ["if", "then", "and", "or", "is", "not", "with"];
    for (r, rule) in sys.rules.iter().enumerate() {
        if rule.consequents.iter().all(|&c| c == 0) && !sugeno {
            continue; // contributes to no output
        }
        let text = rule_text(sys, rule, kw)
            .map_err(|why| inexpressible(format!("rule {}: {why}", r + 1)))?;
        out.push_str(&format!("  rule: {text}\n"));
    }
    Ok(out)
}
