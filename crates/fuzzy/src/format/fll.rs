//! fuzzylite's FuzzyLite Language: `key: value` lines under `Engine:`, `InputVariable:`,
//! `OutputVariable:` and `RuleBlock:`, `#` comments. fuzzylite 6's keys, with 5's spellings
//! (`accumulation`, `lock-valid`, `activation: <T-norm>` for the implication) and 7/8's
//! (`WeightedAverage` without a type) read as well.

use crate::FuzzyError;
use crate::error::snip;
use crate::number::format_number;
use crate::options::{OutOfRange, Resolution};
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
    lock_range: Option<bool>,
    default: Option<f64>,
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
        return Err(FuzzyError::EmptyFile);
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
        ("lock-previous" | "lock-valid", false) => {
            if boolean(line, value)? {
                return Err(unsupported(
                    line,
                    "lock-previous: true (an output that keeps its last value: evaluation with state)"
                        .into(),
                ));
            }
        }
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
    let m = match (kind, name.as_str()) {
        (_, "none" | "") => return Ok(None),
        ("conjunction" | "implication", "Minimum") => "min",
        ("conjunction" | "implication", "AlgebraicProduct") => "prod",
        ("disjunction" | "aggregation", "Maximum") => "max",
        ("disjunction" | "aggregation", "AlgebraicSum") => "probor",
        ("aggregation", "UnboundedSum") => "sum",
        (k, class)
            if let Some(m) =
                super::extra_norm(class, false, matches!(k, "conjunction" | "implication")) =>
        {
            m
        }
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
            return Err(unsupported(
                *line,
                format!("{kind} '{}' (supported: {supported}, none)", snip(name)),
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
    for e in entries {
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
    let s = sections(text)?;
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
        if sugeno && v.lock_range == Some(true) {
            return Err(unsupported(
                v.line,
                format!(
                    "lock-range: true on Takagi-Sugeno output '{}'",
                    snip(&v.name)
                ),
            ));
        }
        system.outputs.push(OutputVariable {
            name: v.name.clone(),
            range,
            terms,
        });
        defaults.push(v.default.filter(|d| !d.is_nan()));
    }
    let resolution = methods(&s, &mut system, sugeno)?;
    for b in &s.blocks {
        for (line, text) in &b.rules {
            let rule = parse_rule(FORMAT, *line, text, &system)?;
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
    Ok(Document {
        output_defaults: defaults,
        system,
        resolution,
        out_of_range,
    })
}

fn name_or(name: &str) -> String {
    if name.is_empty() {
        "fuzzylite".into()
    } else {
        name.to_string()
    }
}

/// Sugeno when every output term is Constant or Linear, Mamdani when none is.
fn system_type(s: &Sections) -> Result<bool, FuzzyError> {
    let crisp = |c: &str| c == "Constant" || c == "Linear";
    let all = s.outputs.iter().flat_map(|v| &v.terms);
    let n_crisp = all.clone().filter(|t| crisp(&t.2)).count();
    if n_crisp != 0 && n_crisp != all.clone().count() {
        let t = all
            .clone()
            .find(|t| !crisp(&t.2))
            .expect("one is not crisp");
        return Err(unsupported(
            t.0,
            "outputs mixing Takagi-Sugeno (Constant, Linear) and fuzzy terms (a hybrid engine)"
                .into(),
        ));
    }
    if n_crisp == 0 {
        // Fuzzy output terms with a weighted defuzzifier: fuzzylite's Tsukamoto engine.
        let weighted = s.outputs.iter().find_map(|v| {
            v.defuzzifier
                .as_ref()
                .filter(|d| d.1.trim_start().starts_with("Weighted"))
        });
        if let Some((line, _)) = weighted {
            return Err(unsupported(
                *line,
                "a Tsukamoto engine (fuzzy output terms with a weighted defuzzifier)".into(),
            ));
        }
    }
    Ok(n_crisp != 0)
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
        let what = format!("variable '{}', term '{}'", snip(&v.name), snip(name));
        let t = from_fuzzylite(FORMAT, &what, name, class, params, inputs.len())
            .map_err(|e| e.at(Some(*line)))?;
        terms.push(t);
    }
    Ok((range, terms))
}

/// The methods of the rule blocks and outputs, into `system`; the resolution they ask for.
fn methods(
    s: &Sections,
    system: &mut FuzzySystem,
    sugeno: bool,
) -> Result<Option<Resolution>, FuzzyError> {
    let conj = common(s.blocks.iter().map(|b| &b.conjunction), "conjunction")?;
    let disj = common(s.blocks.iter().map(|b| &b.disjunction), "disjunction")?;
    let imp = common(s.blocks.iter().map(|b| &b.implication), "implication")?;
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
    if let Some(m) = method(conj, "conjunction")? {
        system.and_method = m.into();
    }
    if let Some(m) = method(disj, "disjunction")? {
        system.or_method = m.into();
    }
    match method(imp, "implication")? {
        Some(m) => system.implication_method = m.into(),
        None if !sugeno && !s.blocks.is_empty() => {
            let line = imp.as_ref().map_or(s.blocks[0].line, |e| e.0);
            return Err(syntax(
                line,
                "an implication (Minimum or AlgebraicProduct)",
                "none",
            ));
        }
        None => {}
    }
    let agg = common(s.outputs.iter().map(|v| &v.aggregation), "aggregation")?;
    if let Some(m) = method(agg, "aggregation")? {
        if sugeno {
            // fuzzylite ignores it for Takagi-Sugeno outputs, as MATLAB does.
        } else {
            system.aggregation_method = m.into();
        }
    } else if !sugeno && !s.outputs.is_empty() {
        let line = agg.as_ref().map_or(s.outputs[0].line, |e| e.0);
        return Err(syntax(
            line,
            "an aggregation (Maximum, AlgebraicSum or UnboundedSum)",
            "none",
        ));
    }
    let Some(first) = s.outputs.first() else {
        return Ok(None);
    };
    let resolutions: Vec<Option<usize>> = s
        .outputs
        .iter()
        .map(|v| defuzzifier(v, sugeno))
        .collect::<Result<_, _>>()?;
    let class = |v: &Var| {
        v.defuzzifier
            .as_ref()
            .and_then(|d| d.1.split_whitespace().next().map(str::to_string))
    };
    if let Some(v) = s.outputs.iter().find(|v| class(v) != class(first)) {
        return Err(unsupported(
            v.line,
            format!(
                "output '{}' defuzzified otherwise than output '{}' (the engine has one defuzzifier)",
                snip(&v.name),
                snip(&first.name)
            ),
        ));
    }
    system.defuzz_method = defuzzifier_name(
        s.outputs[0].defuzzifier.as_ref().expect("checked"),
        sugeno,
        &system.outputs,
    )?
    .into();
    Ok(match resolutions.first() {
        Some(Some(n)) if resolutions.iter().all(|r| *r == Some(*n)) => {
            Some(Resolution::Midpoint(*n))
        }
        _ => None,
    })
}

/// The resolution an output's integral defuzzifier asks for (checked).
fn defuzzifier(v: &Var, sugeno: bool) -> Result<Option<usize>, FuzzyError> {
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
    if integral == sugeno
        && matches!(
            class,
            "Centroid"
                | "Bisector"
                | "MeanOfMaximum"
                | "SmallestOfMaximum"
                | "LargestOfMaximum"
                | "WeightedAverage"
                | "WeightedSum"
        )
    {
        return Err(unsupported(
            *line,
            format!(
                "defuzzifier {class} on {} output '{}'",
                if sugeno {
                    "a Takagi-Sugeno"
                } else {
                    "a Mamdani"
                },
                snip(&v.name)
            ),
        ));
    }
    if !integral {
        return match arg {
            None | Some("Automatic" | "TakagiSugeno") => Ok(None),
            Some(a) => Err(unsupported(
                *line,
                format!(
                    "{class} of type '{}' (supported: Automatic, TakagiSugeno)",
                    snip(a)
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

fn defuzzifier_name(
    (line, text): &(usize, String),
    sugeno: bool,
    outputs: &[OutputVariable],
) -> Result<&'static str, FuzzyError> {
    let class = text.split_whitespace().next().unwrap_or("");
    let by_position = |m: &'static str| {
        if let Some(v) = outputs.iter().find(|v| v.range[0] < 0.0) {
            return Err(unsupported(
                *line,
                format!(
                    "{class} on output '{}', whose range reaches below 0 (fuzzylite picks by position, MATLAB's {m} by magnitude)",
                    snip(&v.name)
                ),
            ));
        }
        Ok(m)
    };
    match (class, sugeno) {
        ("Centroid", false) => Ok("centroid"),
        ("Bisector", false) => Ok("bisector"),
        ("MeanOfMaximum", false) => Ok("mom"),
        ("SmallestOfMaximum", false) => by_position("som"),
        ("LargestOfMaximum", false) => by_position("lom"),
        ("WeightedAverage", true) => Ok("wtaver"),
        ("WeightedSum", true) => Ok("wtsum"),
        _ => Err(unsupported(
            *line,
            format!(
                "defuzzifier '{}' (supported: Centroid, Bisector, MeanOfMaximum, SmallestOfMaximum, LargestOfMaximum; WeightedAverage, WeightedSum for Takagi-Sugeno)",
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
    Ok(match (kind, m) {
        ("and" | "implication", "min") => "Minimum",
        ("and" | "implication", "prod") => "AlgebraicProduct",
        ("or" | "aggregation", "max") => "Maximum",
        ("or" | "aggregation", "probor") => "AlgebraicSum",
        ("aggregation", "sum") => "UnboundedSum",
        ("and" | "or" | "implication" | "aggregation", m)
            if let Some(class) = super::extra_norm_name(m, false) =>
        {
            class
        }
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

/// Write a document as FLL (fuzzylite 6 syntax, which 7 and 8 read).
pub(super) fn write_fll(doc: &Document) -> Result<String, FuzzyError> {
    let sys = &doc.system;
    check_fuzzylite_semantics(sys, Format::Fll.label())?;
    check_names(sys, Format::Fll.label())?;
    let sugeno = sys.system_type == SystemType::Sugeno;
    let lock_inputs = doc.out_of_range != Some(OutOfRange::Unclamped);
    let resolution = match doc.resolution {
        Some(Resolution::Midpoint(n)) => n,
        _ => 100,
    };
    let mut out = format!("Engine: {}\n", plain_name(&sys.name, false));
    let term_line = |out: &mut String, var: &str, t: &Term| -> Result<(), FuzzyError> {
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
    };
    for v in &sys.inputs {
        out.push_str(&format!(
            "InputVariable: {}\n  enabled: true\n  range: {} {}\n  lock-range: {lock_inputs}\n",
            v.name,
            format_number(v.range[0]),
            format_number(v.range[1])
        ));
        for t in &v.terms {
            term_line(&mut out, &v.name, t)?;
        }
    }
    let defuzz = fuzzylite_method("defuzz", &sys.defuzz_method)?;
    for (k, v) in sys.outputs.iter().enumerate() {
        let (agg, def) = if sugeno {
            ("none".to_string(), format!("{defuzz} TakagiSugeno"))
        } else {
            (
                fuzzylite_method("aggregation", &sys.aggregation_method)?.to_string(),
                format!("{defuzz} {resolution}"),
            )
        };
        out.push_str(&format!(
            "OutputVariable: {}\n  enabled: true\n  range: {} {}\n  lock-range: false\n  aggregation: {agg}\n  defuzzifier: {def}\n  default: {}\n  lock-previous: false\n",
            v.name,
            format_number(v.range[0]),
            format_number(v.range[1]),
            format_number(doc.default_of(k)),
        ));
        for t in &v.terms {
            term_line(&mut out, &v.name, t)?;
        }
    }
    let implication = if sugeno {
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
