//! IEC 61131-7 Fuzzy Control Language: `FUNCTION_BLOCK`, `VAR_INPUT`/`VAR_OUTPUT`,
//! `FUZZIFY`, `DEFUZZIFY` (`TERM`, `RANGE`, `METHOD`, `ACCU`, `DEFAULT`), `RULEBLOCK` (`AND`,
//! `OR`, `ACT`, `ACCU`, `RULE n : IF … THEN … [WITH w];`), comments `(* … *)` and `//`.
//! Terms are IEC point lists `(x, μ) …` (read when they are a triangle, trapezoid or ramp of
//! heights 0 and 1), singletons (`TERM t := 2.5;`) and fuzzylite's term classes
//! (`TERM t := Gaussian 0.5 0.1;`).

use crate::FuzzyError;
use crate::error::snip;
use crate::number::format_number;
use crate::options::{Maxima, OutputOptions};
use crate::system::{FuzzySystem, InputVariable, OutputVariable, SystemType, Term};

use super::fll::number;
use super::rule_text::{parse_rule, rule_text};
use super::terms::{from_fuzzylite, to_fuzzylite};
use super::{Document, Format, check_fuzzylite_semantics, check_names, plain_name};

const FORMAT: &str = "FCL";
/// Most tokens read from a file (bounded work and memory whatever its size).
const MAX_TOKENS: usize = 1 << 22;

#[derive(Debug, Clone, Copy)]
struct Tok<'a> {
    line: usize,
    text: &'a str,
    /// The text after the token's start (for a Function's formula, kept as written).
    rest: &'a str,
}

fn syntax(line: usize, expected: impl Into<String>, found: &str) -> FuzzyError {
    FuzzyError::Parse {
        line,
        expected: expected.into(),
        found: if found.is_empty() {
            "the end of the file".into()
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

fn tokenize(text: &str) -> Result<Vec<Tok<'_>>, FuzzyError> {
    let mut out = Vec::new();
    let bytes = text.as_bytes();
    let (mut i, mut line) = (0, 1);
    let word = |c: u8| c.is_ascii_alphanumeric() || matches!(c, b'_' | b'.' | b'+' | b'-');
    while i < bytes.len() {
        let c = bytes[i];
        if c == b'\n' {
            line += 1;
            i += 1;
        } else if c.is_ascii_whitespace() {
            i += 1;
        } else if text[i..].starts_with("(*") {
            let end = text[i + 2..]
                .find("*)")
                .ok_or_else(|| syntax(line, "'*)' closing the comment", ""))?;
            line += text[i..i + 2 + end].matches('\n').count();
            i += end + 4;
        } else if text[i..].starts_with("//") || c == b'#' {
            i += text[i..].find('\n').unwrap_or(text.len() - i);
        } else {
            let start = i;
            if text[i..].starts_with(":=") || text[i..].starts_with("..") {
                i += 2;
            } else if word(c) {
                while i < bytes.len() && word(bytes[i]) && !text[i..].starts_with("..") {
                    i += 1;
                }
            } else {
                // One character (punctuation, or one UTF-8 character that is not valid here).
                i += text[i..].chars().next().map_or(1, char::len_utf8);
            }
            out.push(Tok {
                line,
                text: &text[start..i],
                rest: &text[start..],
            });
            if out.len() > MAX_TOKENS {
                return Err(syntax(line, "a file of at most 2^22 words", "more"));
            }
        }
    }
    Ok(out)
}

struct Cursor<'a> {
    toks: Vec<Tok<'a>>,
    at: usize,
}

impl<'a> Cursor<'a> {
    fn peek(&self) -> Option<Tok<'a>> {
        self.toks.get(self.at).copied()
    }

    fn line(&self) -> usize {
        self.peek()
            .or_else(|| self.toks.last().copied())
            .map_or(1, |t| t.line)
    }

    fn next(&mut self, expected: &str) -> Result<Tok<'a>, FuzzyError> {
        let t = self
            .peek()
            .ok_or_else(|| syntax(self.line(), expected, ""))?;
        self.at += 1;
        Ok(t)
    }

    fn expect(&mut self, word: &str) -> Result<Tok<'a>, FuzzyError> {
        let t = self.next(&format!("'{word}'"))?;
        if t.text.eq_ignore_ascii_case(word) {
            Ok(t)
        } else {
            Err(syntax(t.line, format!("'{word}'"), t.text))
        }
    }

    fn is(&self, word: &str) -> bool {
        self.peek()
            .is_some_and(|t| t.text.eq_ignore_ascii_case(word))
    }

    /// A statement of a rule block: up to the next `;` (consumed), or, as fuzzylite writes
    /// rules without one, up to a line that starts another statement.
    fn block_statement(&mut self) -> Result<Vec<Tok<'a>>, FuzzyError> {
        let mut out: Vec<Tok<'a>> = Vec::new();
        loop {
            let t = self.next("';'")?;
            if t.text == ";" {
                return Ok(out);
            }
            out.push(t);
            if let Some(n) = self.peek()
                && n.line > t.line
                && self.starts_statement()
            {
                return Ok(out);
            }
        }
    }

    /// Whether the next tokens start a rule-block statement (`RULE`, `END_RULEBLOCK`, `AND :`…).
    fn starts_statement(&self) -> bool {
        let word = |k: &str| self.is(k);
        let colon = self.toks.get(self.at + 1).is_some_and(|t| t.text == ":");
        word("RULE")
            || word("END_RULEBLOCK")
            || ((word("AND") || word("OR") || word("ACT") || word("ACCU")) && colon)
    }

    /// Tokens up to (not including) the next `;`, which is consumed.
    fn statement(&mut self) -> Result<Vec<Tok<'a>>, FuzzyError> {
        let mut out = Vec::new();
        loop {
            let t = self.next("';'")?;
            if t.text == ";" {
                return Ok(out);
            }
            out.push(t);
        }
    }
}

#[derive(Default)]
struct Var {
    line: usize,
    name: String,
    range: Option<[f64; 2]>,
    terms: Vec<(usize, Term)>,
    method: Option<(usize, String)>,
    accu: Option<(usize, String)>,
    default: Option<f64>,
    /// `DEFAULT := x | NC`: no change, fuzzylite's `lock-previous`.
    no_change: bool,
}

#[derive(Default)]
struct Block {
    and: Option<(usize, String)>,
    or: Option<(usize, String)>,
    act: Option<(usize, String)>,
    accu: Option<(usize, String)>,
    rules: Vec<(usize, String)>,
}

#[derive(Default)]
struct Parsed {
    name: String,
    inputs: Vec<String>,
    outputs: Vec<String>,
    fuzzify: Vec<Var>,
    defuzzify: Vec<Var>,
    blocks: Vec<Block>,
}

/// Read an FCL text.
pub fn parse_fcl(text: &str) -> Result<Document, FuzzyError> {
    let toks = tokenize(crate::fis::without_bom(text))?;
    if toks.is_empty() {
        return Err(FuzzyError::EmptyFile {
            expected: "a FUNCTION_BLOCK",
        });
    }
    let mut c = Cursor { toks, at: 0 };
    let p = blocks(&mut c)?;
    build(p)
}

fn blocks(c: &mut Cursor<'_>) -> Result<Parsed, FuzzyError> {
    let mut p = Parsed::default();
    c.expect("FUNCTION_BLOCK")?;
    if let Some(t) = c.peek()
        && !is_section(t.text)
    {
        p.name = t.text.to_string();
        c.at += 1;
    }
    loop {
        let t = c.next("a section or END_FUNCTION_BLOCK")?;
        match t.text.to_ascii_uppercase().as_str() {
            "END_FUNCTION_BLOCK" => break,
            "VAR_INPUT" => p.inputs.extend(declarations(c)?),
            "VAR_OUTPUT" => p.outputs.extend(declarations(c)?),
            "FUZZIFY" => p.fuzzify.push(variable(c, t.line, false)?),
            "DEFUZZIFY" => p.defuzzify.push(variable(c, t.line, true)?),
            "RULEBLOCK" => p.blocks.push(rule_block(c, t.line)?),
            _ => {
                return Err(syntax(
                    t.line,
                    "VAR_INPUT, VAR_OUTPUT, FUZZIFY, DEFUZZIFY, RULEBLOCK or END_FUNCTION_BLOCK",
                    t.text,
                ));
            }
        }
    }
    if let Some(t) = c.peek() {
        return Err(syntax(t.line, "nothing after END_FUNCTION_BLOCK", t.text));
    }
    Ok(p)
}

fn is_section(w: &str) -> bool {
    [
        "VAR_INPUT",
        "VAR_OUTPUT",
        "FUZZIFY",
        "DEFUZZIFY",
        "RULEBLOCK",
        "END_FUNCTION_BLOCK",
    ]
    .iter()
    .any(|s| s.eq_ignore_ascii_case(w))
}

/// `name : REAL ;` … `END_VAR`
fn declarations(c: &mut Cursor<'_>) -> Result<Vec<String>, FuzzyError> {
    let mut names = Vec::new();
    while !c.is("END_VAR") {
        let s = c.statement()?;
        match s.as_slice() {
            [name, colon, ty, ..] if colon.text == ":" && ty.text.eq_ignore_ascii_case("REAL") => {
                names.push(name.text.to_string());
            }
            [first, ..] => {
                return Err(syntax(
                    first.line,
                    "a declaration 'name : REAL;'",
                    first.text,
                ));
            }
            [] => return Err(syntax(c.line(), "a declaration 'name : REAL;'", ";")),
        }
    }
    c.at += 1;
    Ok(names)
}

fn variable(c: &mut Cursor<'_>, line: usize, output: bool) -> Result<Var, FuzzyError> {
    let name = c.next("a variable name")?;
    let end = if output {
        "END_DEFUZZIFY"
    } else {
        "END_FUZZIFY"
    };
    let mut v = Var {
        line,
        name: name.text.to_string(),
        ..Var::default()
    };
    while !c.is(end) {
        let s = c.statement()?;
        let Some(first) = s.first() else {
            continue;
        };
        let key = first.text.to_ascii_uppercase();
        let rest = &s[1..];
        let after = |sep: &str| -> Result<&[Tok<'_>], FuzzyError> {
            match rest.split_first() {
                Some((t, r)) if t.text == sep => Ok(r),
                Some((t, _)) => Err(syntax(t.line, format!("'{sep}'"), t.text)),
                None => Err(syntax(first.line, format!("'{sep}'"), ";")),
            }
        };
        match key.as_str() {
            "TERM" => v.terms.push(term(rest, first.line)?),
            "RANGE" => v.range = Some(range(after(":=")?, first.line)?),
            "METHOD" if output => v.method = Some((first.line, word(after(":")?, first.line)?)),
            "ACCU" if output => v.accu = Some((first.line, word(after(":")?, first.line)?)),
            "DEFAULT" if output => {
                let r = after(":=")?;
                let (value, flags) = r
                    .split_first()
                    .ok_or_else(|| syntax(first.line, "a default value", ";"))?;
                match flags {
                    [] => {}
                    [bar, nc] if bar.text == "|" && nc.text.eq_ignore_ascii_case("NC") => {
                        v.no_change = true;
                    }
                    [t, ..] => return Err(syntax(t.line, "';' or '| NC'", t.text)),
                }
                v.default = Some(number(value.line, value.text, "a number or nan")?);
            }
            "LOCK" => {
                return Err(unsupported(
                    first.line,
                    "LOCK (keeping previous values)".into(),
                ));
            }
            "ENABLED" => {
                let r = after(":")?;
                if !r
                    .first()
                    .is_some_and(|t| t.text.eq_ignore_ascii_case("TRUE"))
                {
                    return Err(unsupported(first.line, "a disabled variable".into()));
                }
            }
            _ => {
                let expected = if output {
                    "TERM, RANGE, METHOD, ACCU, DEFAULT or END_DEFUZZIFY"
                } else {
                    "TERM, RANGE or END_FUZZIFY"
                };
                return Err(syntax(first.line, expected, first.text));
            }
        }
        if v.terms.len() > 1 << 16 {
            return Err(syntax(first.line, "at most 65536 terms", "more"));
        }
    }
    c.at += 1;
    Ok(v)
}

fn word(r: &[Tok<'_>], line: usize) -> Result<String, FuzzyError> {
    match r {
        [t] => Ok(t.text.to_string()),
        [_, t, ..] => Err(syntax(t.line, "';'", t.text)),
        [] => Err(syntax(line, "a name", ";")),
    }
}

/// `( lo .. hi )`
fn range(r: &[Tok<'_>], line: usize) -> Result<[f64; 2], FuzzyError> {
    match r {
        [o, lo, dots, hi, cl] if o.text == "(" && dots.text == ".." && cl.text == ")" => Ok([
            number(lo.line, lo.text, "a number")?,
            number(hi.line, hi.text, "a number")?,
        ]),
        _ => Err(syntax(
            r.first().map_or(line, |t| t.line),
            "a range '(minimum .. maximum)'",
            &r.iter().map(|t| t.text).collect::<Vec<_>>().join(" "),
        )),
    }
}

/// `name := definition` (held as the term with its class for now; the input count is
/// known later).
fn term(r: &[Tok<'_>], line: usize) -> Result<(usize, Term), FuzzyError> {
    let [name, assign, def @ ..] = r else {
        return Err(syntax(line, "a term 'TERM name := definition;'", ";"));
    };
    if assign.text != ":=" {
        return Err(syntax(assign.line, "':='", assign.text));
    }
    let Some(first) = def.first() else {
        return Err(syntax(line, "a term definition", ";"));
    };
    let params = |ts: &[Tok<'_>]| {
        ts.iter()
            .map(|t| number(t.line, t.text, "a number"))
            .collect::<Result<Vec<f64>, _>>()
    };
    let t = if first.text == "Function" {
        // The formula as written: from its first word to the end of its last.
        let formula = match (def.get(1), def.last()) {
            (Some(a), Some(b)) => &a.rest[..a.rest.len() - b.rest.len() + b.text.len()],
            _ => "",
        };
        let mut t = Term::function(name.text, formula);
        t.mf_type = "@Function".into();
        t
    } else if first.text == "(" {
        Term::new(name.text, "@points", points(def)?)
    } else if first.text.starts_with(|c: char| c.is_ascii_alphabetic())
        && number(line, first.text, "").is_err()
    {
        Term::new(name.text, format!("@{}", first.text), params(&def[1..])?)
    } else {
        Term::new(name.text, "@Constant", params(def)?)
    };
    Ok((line, t))
}

/// `(x, y) (x, y) …` as [x0, y0, x1, y1, …].
fn points(def: &[Tok<'_>]) -> Result<Vec<f64>, FuzzyError> {
    let mut out = Vec::new();
    for chunk in def.chunks(5) {
        match chunk {
            [o, x, comma, y, cl] if o.text == "(" && comma.text == "," && cl.text == ")" => {
                out.push(number(x.line, x.text, "a number")?);
                out.push(number(y.line, y.text, "a membership degree")?);
            }
            _ => {
                return Err(syntax(
                    chunk[0].line,
                    "points '(x, degree)'",
                    &chunk.iter().map(|t| t.text).collect::<Vec<_>>().join(" "),
                ));
            }
        }
    }
    Ok(out)
}

/// `system` with every Discrete term that [`from_points`] reads as a MATLAB function replaced
/// by it (the same function: the same degrees at the points, linear between them, held
/// outside; equal up to the rounding of the interpolation).
pub(super) fn matlab_polylines(system: &FuzzySystem) -> FuzzySystem {
    let mut s = system.clone();
    let inputs = s.inputs.iter_mut().map(|v| &mut v.terms);
    for terms in inputs.chain(s.outputs.iter_mut().map(|v| &mut v.terms)) {
        for t in terms.iter_mut() {
            if t.mf_type == "discrete"
                && let Some(m) = from_points(&t.name, &t.params)
            {
                *t = m;
            }
        }
    }
    s
}

/// An IEC point list as a MATLAB term: a triangle, a trapezoid or a ramp (shoulders), each
/// of heights 0 and 1, x strictly increasing. The degree before the first point and after
/// the last is that point's (IEC 61131-7). Any other list is a `discrete` term (the
/// polyline; fuzzylite reads every list so), see [`terms_of`].
fn from_points(name: &str, p: &[f64]) -> Option<Term> {
    let xs: Vec<f64> = p.iter().step_by(2).copied().collect();
    let ys: Vec<f64> = p.iter().skip(1).step_by(2).copied().collect();
    if xs.windows(2).any(|w| w[0] >= w[1]) {
        return None;
    }
    let t = |ty: &str, ps: Vec<f64>| Some(Term::new(name, ty, ps));
    match ys.as_slice() {
        [0.0, 1.0, 0.0] => t("trimf", xs),
        [0.0, 1.0, 1.0, 0.0] => t("trapmf", xs),
        [0.0, 1.0] => t("linsmf", xs),
        [1.0, 0.0] => t("linzmf", xs),
        [0.0, 1.0, 1.0] => t("linsmf", xs[..2].to_vec()),
        [1.0, 1.0, 0.0] => t("linzmf", xs[1..].to_vec()),
        _ => None,
    }
}

fn rule_block(c: &mut Cursor<'_>, line: usize) -> Result<Block, FuzzyError> {
    let _ = line;
    let mut b = Block::default();
    if let Some(t) = c.peek()
        && !["AND", "OR", "ACT", "ACCU", "RULE", "END_RULEBLOCK"]
            .iter()
            .any(|k| t.text.eq_ignore_ascii_case(k))
    {
        c.at += 1; // the block's name
    }
    while !c.is("END_RULEBLOCK") {
        let s = c.block_statement()?;
        let Some(first) = s.first() else {
            continue;
        };
        let key = first.text.to_ascii_uppercase();
        let value = || -> Result<(usize, String), FuzzyError> {
            match &s[1..] {
                [colon, v] if colon.text == ":" => Ok((first.line, v.text.to_string())),
                _ => Err(syntax(
                    first.line,
                    format!("'{key} : METHOD;'"),
                    &s.iter().map(|t| t.text).collect::<Vec<_>>().join(" "),
                )),
            }
        };
        match key.as_str() {
            "AND" => b.and = Some(value()?),
            "OR" => b.or = Some(value()?),
            "ACT" => b.act = Some(value()?),
            "ACCU" => b.accu = Some(value()?),
            "RULE" => {
                // RULE n : IF … ; (the number is optional in practice)
                let colon = s
                    .iter()
                    .position(|t| t.text == ":")
                    .ok_or_else(|| syntax(first.line, "'RULE n :'", ";"))?;
                let text: Vec<&str> = s[colon + 1..].iter().map(|t| t.text).collect();
                if b.rules.len() >= 1 << 20 {
                    return Err(syntax(first.line, "at most 2^20 rules", "more"));
                }
                b.rules.push((first.line, text.join(" ")));
            }
            "ENABLED" => {}
            _ => {
                return Err(syntax(
                    first.line,
                    "AND, OR, ACT, ACCU, RULE or END_RULEBLOCK",
                    first.text,
                ));
            }
        }
    }
    c.at += 1;
    Ok(b)
}

/// FCL's name of a method as MATLAB's.
fn method((line, name): &(usize, String), kind: &str) -> Result<&'static str, FuzzyError> {
    let upper = name.to_ascii_uppercase();
    // fuzzylite's further norms (written before the match: `if let` guards need Rust 1.94).
    let extra = super::extra_norm(&upper, true, matches!(kind, "AND" | "ACT"));
    let m = match (kind, upper.as_str()) {
        ("AND" | "ACT", "MIN") => "min",
        ("AND" | "ACT", "PROD") => "prod",
        ("OR" | "ACCU", "MAX") => "max",
        ("OR" | "ACCU", "ASUM") => "probor",
        ("ACCU", "UNBOUNDEDSUM" | "SUM") => "sum",
        _ if extra.is_some() => extra.unwrap_or_default(),
        ("METHOD", "COG") => "centroid",
        ("METHOD", "COA") => "bisector",
        ("METHOD", "MM") => "mom",
        ("METHOD", "LM") => "som",
        ("METHOD", "RM") => "lom",
        ("METHOD", "COGS") => "wtaver",
        ("METHOD", "COGSS") => "wtsum",
        _ => {
            let supported = match kind {
                "AND" => "MIN, PROD, BDIF, DPROD, EPROD, HPROD, NMIN",
                "ACT" => "MIN, PROD, BDIF, DPROD, EPROD, HPROD, NMIN",
                "OR" => "MAX, ASUM, BSUM, DSUM, ESUM, HSUM, NMAX, NSUM",
                "ACCU" => "MAX, ASUM, UnboundedSum, BSUM, DSUM, ESUM, HSUM, NMAX, NSUM",
                _ => "COG, COA, MM, LM, RM, COGS, COGSS",
            };
            return Err(unsupported(
                *line,
                format!("{kind} '{}' (supported: {supported})", snip(name)),
            ));
        }
    };
    Ok(m)
}

/// Whether term `t` of output `v` is a Takagi-Sugeno term: a singleton, a Linear, or a
/// Function under COGS or COGSS (under another method a Function is a fuzzy set).
fn crisp_term(v: &Var, t: &Term) -> bool {
    let weighted = v
        .method
        .as_ref()
        .is_some_and(|m| m.1.eq_ignore_ascii_case("COGS") || m.1.eq_ignore_ascii_case("COGSS"));
    matches!(t.mf_type.as_str(), "@Constant" | "@Linear") || (t.mf_type == "@Function" && weighted)
}

fn build(p: Parsed) -> Result<Document, FuzzyError> {
    let crisp = crisp_term;
    let mut sugeno = !p.defuzzify.is_empty();
    for v in &p.defuzzify {
        let n = v.terms.iter().filter(|t| crisp(v, &t.1)).count();
        if n != 0 && n != v.terms.len() {
            let t = v
                .terms
                .iter()
                .find(|t| !crisp(v, &t.1))
                .expect("one is fuzzy");
            return Err(unsupported(
                t.0,
                format!(
                    "output '{}' mixing singletons and fuzzy terms",
                    snip(&v.name)
                ),
            ));
        }
        sugeno &= n != 0;
    }
    let name = if p.name.is_empty() {
        "fcl".to_string()
    } else {
        p.name.clone()
    };
    let mut system = if sugeno {
        FuzzySystem::sugeno(name)
    } else {
        FuzzySystem::mamdani(name)
    };
    system.version = None;
    let n_in = p.inputs.len();
    for name in &p.inputs {
        let v = p.fuzzify.iter().find(|v| &v.name == name).ok_or_else(|| {
            syntax(
                p.fuzzify.last().map_or(1, |v| v.line),
                format!("FUZZIFY {}", snip(name)),
                "none",
            )
        })?;
        let (range, terms) = terms_of(v, n_in)?;
        system.inputs.push(InputVariable {
            name: name.clone(),
            range,
            terms,
        });
    }
    let mut defaults = Vec::new();
    for name in &p.outputs {
        let v = p
            .defuzzify
            .iter()
            .find(|v| &v.name == name)
            .ok_or_else(|| {
                syntax(
                    p.defuzzify.last().map_or(1, |v| v.line),
                    format!("DEFUZZIFY {}", snip(name)),
                    "none",
                )
            })?;
        let (range, terms) = terms_of(v, n_in)?;
        system.outputs.push(OutputVariable {
            name: name.clone(),
            range,
            terms,
        });
        defaults.push(v.default.filter(|d| !d.is_nan()));
    }
    for v in p.fuzzify.iter().chain(&p.defuzzify) {
        if !p.inputs.contains(&v.name) && !p.outputs.contains(&v.name) {
            return Err(syntax(
                v.line,
                "a variable declared in VAR_INPUT or VAR_OUTPUT",
                &v.name,
            ));
        }
    }
    let output_options = methods(&p, &mut system, sugeno)?;
    for b in &p.blocks {
        for (line, text) in &b.rules {
            system.rules.push(parse_rule(FORMAT, *line, text, &system)?);
        }
    }
    let mut doc = Document {
        output_defaults: defaults,
        system,
        resolution: None,
        out_of_range: None,
        output_options,
        maxima: Some(Maxima::Fuzzylite),
    };
    let lines: Vec<Vec<usize>> = p
        .defuzzify_in_order(&p.outputs)
        .map(|v| v.terms.iter().map(|t| t.0).collect())
        .collect();
    super::check_formulas(&doc.system, &lines)?;
    super::average_own_rules(&mut doc);
    Ok(doc)
}

/// The range and terms of a variable; without a RANGE, the span of its terms' points.
fn terms_of(v: &Var, n_in: usize) -> Result<([f64; 2], Vec<Term>), FuzzyError> {
    let mut terms = Vec::with_capacity(v.terms.len());
    for (line, t) in &v.terms {
        let what = format!("variable '{}', term '{}'", snip(&v.name), snip(&t.name));
        let class = &t.mf_type[1..];
        let term = if class == "Function" {
            let formula = t.formula.as_deref().unwrap_or("");
            super::terms::function_term(&v.name, &t.name, formula).map_err(|e| e.at(Some(*line)))?
        } else if class == "points" {
            match from_points(&t.name, &t.params) {
                Some(term) => term,
                None => {
                    crate::discrete::points(&t.params).map_err(|why| {
                        unsupported(*line, format!("{what}: a point list: {why}"))
                    })?;
                    Term::new(&t.name, "discrete", t.params.clone())
                }
            }
        } else {
            from_fuzzylite(FORMAT, &what, &t.name, class, &t.params, n_in)
                .map_err(|e| e.at(Some(*line)))?
        };
        terms.push(term);
    }
    let range = match v.range {
        Some(r) => r,
        None => {
            let xs = v
                .terms
                .iter()
                .filter(|t| t.1.mf_type == "@points")
                .flat_map(|t| t.1.params.iter().step_by(2));
            let lo = xs.clone().copied().fold(f64::INFINITY, f64::min);
            let hi = xs.copied().fold(f64::NEG_INFINITY, f64::max);
            if lo >= hi || lo.is_nan() || hi.is_nan() {
                return Err(syntax(
                    v.line,
                    format!("a RANGE for '{}'", snip(&v.name)),
                    "none",
                ));
            }
            [lo, hi]
        }
    };
    Ok((range, terms))
}

fn one<'a>(
    entries: impl Iterator<Item = &'a Option<(usize, String)>>,
    what: &str,
) -> Result<Option<&'a (usize, String)>, FuzzyError> {
    let mut first: Option<&(usize, String)> = None;
    for e in entries.flatten() {
        match first {
            Some(f) if !f.1.eq_ignore_ascii_case(&e.1) => {
                return Err(unsupported(
                    e.0,
                    format!(
                        "{what} '{}' where another says '{}' (the engine has one)",
                        snip(&e.1),
                        snip(&f.1)
                    ),
                ));
            }
            Some(_) => {}
            None => first = Some(e),
        }
    }
    Ok(first)
}

/// The rule blocks' and outputs' methods, into `system`; each output's own settings (its
/// METHOD where it differs from the system's, NC).
fn methods(
    p: &Parsed,
    system: &mut FuzzySystem,
    sugeno: bool,
) -> Result<Vec<OutputOptions>, FuzzyError> {
    if let Some(e) = one(p.blocks.iter().map(|b| &b.and), "AND")? {
        system.and_method = method(e, "AND")?.into();
    }
    if let Some(e) = one(p.blocks.iter().map(|b| &b.or), "OR")? {
        system.or_method = method(e, "OR")?.into();
    }
    if let Some(e) = one(p.blocks.iter().map(|b| &b.act), "ACT")? {
        system.implication_method = method(e, "ACT")?.into();
    }
    // Each output's method, checked against its terms (weighted on fuzzy terms: Tsukamoto).
    let mut own = Vec::with_capacity(system.outputs.len());
    for (v, out) in p.defuzzify_in_order(&p.outputs).zip(&system.outputs) {
        let Some(m) = &v.method else {
            return Err(syntax(v.line, "METHOD : COG (or another);", "none"));
        };
        let name = method(m, "METHOD")?;
        let weighted = matches!(name, "wtaver" | "wtsum");
        let crisp = v.terms.iter().any(|t| crisp_term(v, &t.1));
        if crisp && !weighted {
            return Err(unsupported(
                m.0,
                format!("METHOD {} with singleton terms", m.1),
            ));
        }
        if weighted && !crisp {
            let monotonic = ["linsmf", "linzmf", "sigmf", "smf", "zmf", "concave"];
            if let Some(t) = out
                .terms
                .iter()
                .position(|t| !monotonic.contains(&t.mf_type.as_str()))
            {
                return Err(unsupported(
                    v.terms[t].0,
                    format!(
                        "output '{}', term '{}': not monotonic, in a Tsukamoto output (METHOD {} on fuzzy terms needs {})",
                        snip(&out.name),
                        snip(&out.terms[t].name),
                        m.1,
                        super::fll::MONOTONIC
                    ),
                ));
            }
        }
        own.push((name, v));
    }
    let integral = |n: &str| !matches!(n, "wtaver" | "wtsum");
    let accu = one(
        p.blocks.iter().map(|b| &b.accu).chain(
            own.iter()
                .filter(|(n, _)| integral(n))
                .map(|(_, v)| &v.accu),
        ),
        "ACCU",
    )?;
    if let Some(e) = accu
        && !sugeno
    {
        system.aggregation_method = method(e, "ACCU")?.into();
    }
    let base = if sugeno {
        own.first().map_or("wtaver", |o| o.0)
    } else {
        own.iter()
            .map(|o| o.0)
            .find(|n| integral(n))
            .unwrap_or("centroid")
    };
    system.defuzz_method = base.into();
    let options: Vec<OutputOptions> = own
        .iter()
        .map(|&(name, v)| OutputOptions {
            defuzzifier: (name != base).then(|| name.parse().expect("a known name")),
            lock_previous: v.no_change,
            ..OutputOptions::default()
        })
        .collect();
    if options.iter().all(|o| *o == OutputOptions::default()) {
        return Ok(Vec::new());
    }
    Ok(options)
}

impl Parsed {
    /// The DEFUZZIFY sections in the order `names` declares the outputs (each was found).
    fn defuzzify_in_order<'a>(&'a self, names: &'a [String]) -> impl Iterator<Item = &'a Var> {
        names
            .iter()
            .filter_map(|n| self.defuzzify.iter().find(|v| &v.name == n))
    }
}

fn inexpressible(what: String) -> FuzzyError {
    FuzzyError::Inexpressible {
        format: Format::Fcl.label(),
        what,
    }
}

/// An IEC point list for the piecewise-linear terms that have one exactly, else `None`.
fn to_points(t: &Term) -> Option<String> {
    let p = &t.params;
    let pts: Vec<(f64, f64)> = match (t.mf_type.as_str(), p.len()) {
        ("trimf", 3) if p[0] < p[1] && p[1] < p[2] => vec![(p[0], 0.0), (p[1], 1.0), (p[2], 0.0)],
        ("trapmf", 4) if p[0] < p[1] && p[1] < p[2] && p[2] < p[3] => {
            vec![(p[0], 0.0), (p[1], 1.0), (p[2], 1.0), (p[3], 0.0)]
        }
        ("linsmf", 2) if p[0] < p[1] => vec![(p[0], 0.0), (p[1], 1.0)],
        ("linzmf", 2) if p[0] < p[1] => vec![(p[0], 1.0), (p[1], 0.0)],
        // A Discrete whose points read back as one of the four above is written as the
        // class instead (`Discrete x y …`), so that it reads back as itself.
        ("discrete", n) if n >= 2 && n % 2 == 0 && from_points(&t.name, p).is_none() => {
            p.chunks_exact(2).map(|c| (c[0], c[1])).collect()
        }
        _ => return None,
    };
    Some(
        pts.iter()
            .map(|(x, y)| format!("({}, {})", format_number(*x), format_number(*y)))
            .collect::<Vec<_>>()
            .join(" "),
    )
}

/// A term as FCL: a point list where one is exact, unless `points` is false (a Tsukamoto
/// output: fuzzylite reads a point list as a Discrete term, which it cannot invert).
fn term_text(sys: &FuzzySystem, var: &str, t: &Term, points: bool) -> Result<String, FuzzyError> {
    if let Some(formula) = super::terms::function_text(sys, var, t, Format::Fcl.label())? {
        return Ok(format!("Function {formula}"));
    }
    if let Some(pts) = to_points(t).filter(|_| points) {
        return Ok(pts);
    }
    if t.mf_type == "constant" && t.params.len() == 1 {
        return Ok(format_number(t.params[0]));
    }
    if let Some(f) = t.formula.as_deref().filter(|_| t.mf_type == "function") {
        if f.contains(';') || f.contains("(*") || f.contains("//") || f.trim().is_empty() {
            return Err(inexpressible(format!(
                "variable '{}', term '{}': a formula that is empty or holds ';' or a comment",
                snip(var),
                snip(&t.name)
            )));
        }
        return Ok(format!("Function {}", f.trim()));
    }
    let (class, p) = to_fuzzylite(t).map_err(|why| {
        inexpressible(format!(
            "variable '{}', term '{}': {why}",
            snip(var),
            snip(&t.name)
        ))
    })?;
    let mut s = class.to_string();
    for x in p {
        s.push(' ');
        s.push_str(&format_number(x));
    }
    Ok(s)
}

fn fcl_method(kind: &str, m: &str) -> Result<&'static str, FuzzyError> {
    let extra = matches!(kind, "and" | "or" | "implication" | "aggregation")
        .then(|| super::extra_norm_name(m, true))
        .flatten();
    Ok(match (kind, m) {
        ("and" | "implication", "min") => "MIN",
        ("and" | "implication", "prod") => "PROD",
        ("or" | "aggregation", "max") => "MAX",
        ("or" | "aggregation", "probor") => "ASUM",
        ("aggregation", "sum") => "UnboundedSum",
        _ if extra.is_some() => extra.unwrap_or_default(),
        ("defuzz", "centroid") => "COG",
        ("defuzz", "bisector") => "COA",
        ("defuzz", "mom") => "MM",
        ("defuzz", "som") => "LM",
        ("defuzz", "lom") => "RM",
        ("defuzz", "wtaver") => "COGS",
        ("defuzz", "wtsum") => "COGSS",
        _ => return Err(inexpressible(format!("{kind} method '{}'", snip(m)))),
    })
}

/// Write a document as FCL.
pub(super) fn write_fcl(doc: &Document) -> Result<String, FuzzyError> {
    let sys = &doc.system;
    check_fuzzylite_semantics(doc, Format::Fcl.label())?;
    check_names(sys, Format::Fcl.label())?;
    let sugeno = sys.system_type == SystemType::Sugeno;
    let mut out = format!(
        "FUNCTION_BLOCK {}\n\nVAR_INPUT\n",
        plain_name(&sys.name, true)
    );
    for v in &sys.inputs {
        out.push_str(&format!("  {}: REAL;\n", v.name));
    }
    out.push_str("END_VAR\n\nVAR_OUTPUT\n");
    for v in &sys.outputs {
        out.push_str(&format!("  {}: REAL;\n", v.name));
    }
    out.push_str("END_VAR\n\n");
    for v in &sys.inputs {
        out.push_str(&format!(
            "FUZZIFY {}\n  RANGE := ({} .. {});\n",
            v.name,
            format_number(v.range[0]),
            format_number(v.range[1])
        ));
        for t in &v.terms {
            out.push_str(&format!(
                "  TERM {} := {};\n",
                t.name,
                term_text(sys, &v.name, t, true)?
            ));
        }
        out.push_str("END_FUZZIFY\n\n");
    }
    let weighted = |k: usize| matches!(doc.defuzzifier_of(k), "wtaver" | "wtsum");
    for (k, v) in sys.outputs.iter().enumerate() {
        let own = doc.output_options.get(k).copied().unwrap_or_default();
        if own.lock_range {
            return Err(inexpressible(format!(
                "lock-range on output '{}' (fuzzylite's clamping of an output to its range; FCL has none)",
                snip(&v.name)
            )));
        }
        out.push_str(&format!(
            "DEFUZZIFY {}\n  RANGE := ({} .. {});\n",
            v.name,
            format_number(v.range[0]),
            format_number(v.range[1])
        ));
        for t in &v.terms {
            out.push_str(&format!(
                "  TERM {} := {};\n",
                t.name,
                term_text(sys, &v.name, t, !weighted(k))?
            ));
        }
        let method = fcl_method("defuzz", doc.defuzzifier_of(k))?;
        out.push_str(&format!("  METHOD : {method};\n"));
        if !sugeno && !weighted(k) {
            out.push_str(&format!(
                "  ACCU : {};\n",
                fcl_method("aggregation", &sys.aggregation_method)?
            ));
        }
        let nc = if own.lock_previous { " | NC" } else { "" };
        out.push_str(&format!(
            "  DEFAULT := {}{nc};\nEND_DEFUZZIFY\n\n",
            format_number(doc.default_of(k))
        ));
    }
    out.push_str(&format!(
        "RULEBLOCK rules\n  AND : {};\n  OR : {};\n",
        fcl_method("and", &sys.and_method)?,
        fcl_method("or", &sys.or_method)?
    ));
    if !sugeno && !(0..sys.outputs.len()).all(weighted) {
        out.push_str(&format!(
            "  ACT : {};\n",
            fcl_method("implication", &sys.implication_method)?
        ));
    }
    // Lower case: IEC 61131-7's keywords are case-insensitive, and fuzzylite reads rules only so.
    let kw = ["if", "then", "and", "or", "is", "not", "with"];
    let mut n = 0;
    for (r, rule) in sys.rules.iter().enumerate() {
        if rule.consequents.iter().all(|&c| c == 0) && !sugeno {
            continue;
        }
        n += 1;
        let text = rule_text(sys, rule, kw)
            .map_err(|why| inexpressible(format!("rule {}: {why}", r + 1)))?;
        out.push_str(&format!("  RULE {n} : {text};\n"));
    }
    out.push_str("END_RULEBLOCK\n\nEND_FUNCTION_BLOCK\n");
    Ok(out)
}
