//! Reading and writing MATLAB .fis files. Works on strings only: the caller does the I/O.
//!
//! Accepted: what MATLAB's `writefis` produces (`[System]`, `[InputN]`, `[OutputN]`, `[Rules]`,
//! `Version=2.0`, `NumMFs`, `MF1='NB':'trimf',[-3 -3 -2]`, rules like `1 1, 7 4 2 (1) : 1`),
//! plus comments starting with `%` or `#` (outside quotes), names in single or double quotes
//! or unquoted, and rule lines with or without the comma between antecedents and consequents.
//! Unknown keys are ignored. Everything else is an error naming the line and what was expected.
//!
//! Counts in the file (`NumInputs=`, `NumMFs=`, `NumRules=`, ...) are checked against the
//! entries actually there and never used to reserve memory, so a count of 10¹⁸ is an error
//! about a missing entry, not an allocation.

use std::collections::BTreeMap;

use crate::FuzzyError;
use crate::error::snip;
use crate::number::format_number;
use crate::system::{
    Connection, FuzzySystem, InputVariable, OutputVariable, Rule, SourceLines, SystemLines,
    SystemType, Term, VariableLines,
};

/// A parse error whose `found` is a piece of the input: quoted (with `"` and `\` escaped) and
/// cut to 60 characters, or "nothing" when empty.
fn err(line: usize, expected: impl Into<String>, found: impl AsRef<str>) -> FuzzyError {
    let found = found.as_ref();
    let found = if found.is_empty() {
        "nothing".to_string()
    } else {
        format!("{:?}", snip(found))
    };
    said(line, expected, found)
}

/// A parse error whose `found` says in words what is there (not a quote of the input).
fn said(line: usize, expected: impl Into<String>, found: impl Into<String>) -> FuzzyError {
    FuzzyError::Parse {
        line,
        expected: expected.into(),
        found: found.into(),
    }
}

/// Remove a `%` or `#` comment that starts outside quotes.
fn strip_comment(line: &str) -> &str {
    let mut quote: Option<char> = None;
    for (i, ch) in line.char_indices() {
        match quote {
            Some(q) if ch == q => quote = None,
            Some(_) => {}
            None if ch == '\'' || ch == '"' => quote = Some(ch),
            None if ch == '%' || ch == '#' => return &line[..i],
            None => {}
        }
    }
    line
}

/// Key -> (line, raw value) of one section.
type KeyValues<'a> = BTreeMap<String, (usize, &'a str)>;

struct Section<'a> {
    name: &'a str,
    line: usize,
    body: Vec<(usize, &'a str)>,
}

/// The sections of a text, each with its non-blank lines (comments removed), and the line
/// after the last one.
fn sections(text: &str) -> Result<(Vec<Section<'_>>, usize), FuzzyError> {
    let mut sections: Vec<Section<'_>> = Vec::new();
    let mut last_line = 0;
    for (i, raw) in text.lines().enumerate() {
        let line_no = i + 1;
        last_line = line_no;
        let line = strip_comment(raw).trim();
        if line.is_empty() {
            continue;
        }
        if line.starts_with('[') {
            if !line.ends_with(']') {
                return Err(err(line_no, "a section header like [System]", line));
            }
            sections.push(Section {
                name: line[1..line.len() - 1].trim(),
                line: line_no,
                body: Vec::new(),
            });
        } else {
            match sections.last_mut() {
                Some(s) => s.body.push((line_no, line)),
                None => return Err(err(line_no, "the [System] section header", line)),
            }
        }
    }
    if sections.is_empty() {
        return Err(FuzzyError::EmptyFile {
            expected: "a [System] section",
        });
    }
    Ok((sections, last_line + 1))
}

/// The sections by role.
#[derive(Default)]
struct Layout<'s, 'a> {
    system: Option<(usize, KeyValues<'a>)>,
    inputs: BTreeMap<usize, &'s Section<'a>>,
    outputs: BTreeMap<usize, &'s Section<'a>>,
    rules: Option<&'s Section<'a>>,
}

impl<'s, 'a> Layout<'s, 'a> {
    fn of(sections: &'s [Section<'a>]) -> Result<Self, FuzzyError> {
        let mut layout = Layout::default();
        for s in sections {
            let numbered = |prefix: &str| -> Option<Result<usize, FuzzyError>> {
                let rest = s.name.strip_prefix(prefix)?;
                Some(match rest.parse::<usize>() {
                    Ok(n) if n >= 1 => Ok(n),
                    _ => Err(err(
                        s.line,
                        format!("a numbered section like [{prefix}1]"),
                        format!("[{}]", s.name),
                    )),
                })
            };
            if s.name == "System" {
                if layout.system.is_some() {
                    return Err(said(
                        s.line,
                        "a single [System] section",
                        "a second [System]",
                    ));
                }
                layout.system = Some((s.line, key_values(s)?));
            } else if s.name == "Rules" {
                if layout.rules.is_some() {
                    return Err(said(s.line, "a single [Rules] section", "a second [Rules]"));
                }
                layout.rules = Some(s);
            } else if let Some(n) = numbered("Input") {
                let n = n?;
                if layout.inputs.insert(n, s).is_some() {
                    return Err(said(
                        s.line,
                        format!("one [Input{n}] section"),
                        "a second one",
                    ));
                }
            } else if let Some(n) = numbered("Output") {
                let n = n?;
                if layout.outputs.insert(n, s).is_some() {
                    return Err(said(
                        s.line,
                        format!("one [Output{n}] section"),
                        "a second one",
                    ));
                }
            } else {
                return Err(err(
                    s.line,
                    "[System], [InputN], [OutputN] or [Rules]",
                    format!("[{}]", s.name),
                ));
            }
        }
        Ok(layout)
    }
}

/// What the `[System]` section says.
struct Header {
    line: usize,
    name: String,
    system_type: SystemType,
    version: Option<String>,
    /// (line, count) of NumInputs, NumOutputs and NumRules.
    num_inputs: (usize, usize),
    num_outputs: (usize, usize),
    num_rules: (usize, usize),
    /// AND, OR, implication, aggregation and defuzzification method names.
    methods: [String; 5],
    keys: SystemLines,
}

fn header(line: usize, sys: &KeyValues<'_>) -> Result<Header, FuzzyError> {
    let get = |key: &str| -> Result<(usize, &str), FuzzyError> {
        sys.get(key)
            .copied()
            .ok_or_else(|| said(line, format!("a {key}= entry in [System]"), "none"))
    };
    let name = parse_string(get("Name")?)?;
    let (type_line, type_raw) = get("Type")?;
    let system_type = match parse_string((type_line, type_raw))?
        .to_ascii_lowercase()
        .as_str()
    {
        "mamdani" => SystemType::Mamdani,
        "sugeno" => SystemType::Sugeno,
        other => return Err(err(type_line, "Type='mamdani' or Type='sugeno'", other)),
    };
    let version = sys.get("Version").map(|&(_, v)| unquote(v).to_string());
    let count = |key: &str| -> Result<(usize, usize), FuzzyError> {
        let (l, v) = get(key)?;
        Ok((l, parse_count((l, v))?))
    };
    let (num_inputs, num_outputs, num_rules) = (
        count("NumInputs")?,
        count("NumOutputs")?,
        count("NumRules")?,
    );
    let keys = [
        "AndMethod",
        "OrMethod",
        "ImpMethod",
        "AggMethod",
        "DefuzzMethod",
    ];
    let mut methods: [String; 5] = Default::default();
    let mut method_lines = [0; 5];
    for ((key, m), l) in keys.iter().zip(&mut methods).zip(&mut method_lines) {
        let entry = get(key)?;
        *l = entry.0;
        *m = parse_string(entry)?;
    }
    let keys = SystemLines {
        name: sys.get("Name").map(|e| e.0),
        num_inputs: Some(num_inputs.0),
        num_outputs: Some(num_outputs.0),
        and_method: Some(method_lines[0]),
        or_method: Some(method_lines[1]),
        implication_method: Some(method_lines[2]),
        aggregation_method: Some(method_lines[3]),
        defuzz_method: Some(method_lines[4]),
    };
    Ok(Header {
        line,
        name,
        system_type,
        version,
        num_inputs,
        num_outputs,
        num_rules,
        methods,
        keys,
    })
}

/// `text` without a leading UTF-8 byte-order mark (editors on Windows write one; the URDF,
/// TOML and CSV readers skip it too), for all three readers. It sits on line 1, so line
/// numbers do not change.
pub(crate) fn without_bom(text: &str) -> &str {
    text.strip_prefix('\u{feff}').unwrap_or(text)
}

/// Parse the text of a .fis file.
pub fn parse_fis(text: &str) -> Result<FuzzySystem, FuzzyError> {
    let (sections, end_line) = sections(without_bom(text))?;
    let layout = Layout::of(&sections)?;
    let (sys_line, sys) = layout
        .system
        .as_ref()
        .ok_or_else(|| said(1, "a [System] section", "none in the file"))?;
    let h = header(*sys_line, sys)?;
    let (inputs, input_lines): (Vec<_>, Vec<_>) =
        variables(&layout.inputs, "Input", h.num_inputs, "NumInputs", h.line)?
            .into_iter()
            .map(|((name, range, terms), lines)| (InputVariable { name, range, terms }, lines))
            .unzip();
    let (outputs, output_lines): (Vec<_>, Vec<_>) = variables(
        &layout.outputs,
        "Output",
        h.num_outputs,
        "NumOutputs",
        h.line,
    )?
    .into_iter()
    .map(|((name, range, terms), lines)| (OutputVariable { name, range, terms }, lines))
    .unzip();
    let (rules, rule_lines) = rules(layout.rules, &h, end_line)?;
    let [
        and_method,
        or_method,
        implication_method,
        aggregation_method,
        defuzz_method,
    ] = h.methods;
    Ok(FuzzySystem {
        name: h.name,
        system_type: h.system_type,
        version: h.version,
        and_method,
        or_method,
        implication_method,
        aggregation_method,
        defuzz_method,
        inputs,
        outputs,
        rules,
        activation: crate::system::Activation::General,
        source: SourceLines {
            keys: h.keys,
            inputs: input_lines,
            outputs: output_lines,
            rules: rule_lines,
        },
    })
}

/// The `count` variables `[{what}1]`.. of `map`, in order; a missing one is an error at the
/// `[System]` line, an extra one at its own.
fn variables(
    map: &BTreeMap<usize, &Section<'_>>,
    what: &str,
    (count_line, count): (usize, usize),
    count_key: &str,
    sys_line: usize,
) -> Result<Vec<(Variable, VariableLines)>, FuzzyError> {
    if let Some((&n, s)) = map.iter().find(|(n, _)| **n > count) {
        return Err(said(
            s.line,
            format!(
                "at most {count} [{what}N] sections ({count_key}={count} on line {count_line})"
            ),
            format!("[{what}{n}]"),
        ));
    }
    // Every section numbered 1..=count is in `map` (checked in order below), so the loop
    // runs at most map.len() + 1 times whatever the count says.
    let mut vars = Vec::new();
    for n in 1..=count {
        let s = map.get(&n).ok_or_else(|| {
            said(
                sys_line,
                format!("a [{what}{n}] section ({count_key}={count})"),
                "none",
            )
        })?;
        vars.push(variable(s)?);
    }
    Ok(vars)
}

/// The rule lines of `[Rules]`, checked against NumRules, and their line numbers.
fn rules(
    section: Option<&Section<'_>>,
    h: &Header,
    end_line: usize,
) -> Result<(Vec<Rule>, Vec<usize>), FuzzyError> {
    let (num_rules_line, num_rules) = h.num_rules;
    let (n_in, n_out) = (h.num_inputs.1, h.num_outputs.1);
    let body = section.map_or(&[][..], |s| &s.body[..]);
    let (mut list, mut lines) = (Vec::new(), Vec::new());
    for &(line, text) in body {
        if list.len() == num_rules {
            return Err(err(
                line,
                format!("no more rules (NumRules={num_rules} on line {num_rules_line})"),
                text,
            ));
        }
        list.push(parse_rule(line, text, n_in, n_out)?);
        lines.push(line);
    }
    if list.len() != num_rules {
        let line = section.map_or(end_line, |s| s.body.last().map_or(s.line, |b| b.0) + 1);
        return Err(said(
            line,
            format!("{num_rules} rule lines (NumRules={num_rules} on line {num_rules_line})"),
            format!("{} rules", list.len()),
        ));
    }
    Ok((list, lines))
}

fn key_values<'a>(s: &Section<'a>) -> Result<KeyValues<'a>, FuzzyError> {
    let mut map = BTreeMap::new();
    for &(line, text) in &s.body {
        let (k, v) = text
            .split_once('=')
            .ok_or_else(|| err(line, format!("Key=value in [{}]", snip(s.name)), text))?;
        let k = k.trim();
        if map.insert(k.to_string(), (line, v.trim())).is_some() {
            return Err(said(
                line,
                format!("one {}= entry in [{}]", snip(k), snip(s.name)),
                "a second one",
            ));
        }
    }
    Ok(map)
}

fn unquote(v: &str) -> &str {
    let v = v.trim();
    for q in ['\'', '"'] {
        if v.len() >= 2 && v.starts_with(q) && v.ends_with(q) {
            return &v[1..v.len() - 1];
        }
    }
    v
}

fn parse_string((line, v): (usize, &str)) -> Result<String, FuzzyError> {
    let v = v.trim();
    let starts = v.starts_with('\'') || v.starts_with('"');
    if starts {
        let q = v.chars().next().unwrap_or('\'');
        if v.len() < 2 || !v.ends_with(q) || v[1..v.len() - 1].contains(q) {
            return Err(err(line, "a quoted name like 'abc'", v));
        }
    }
    Ok(unquote(v).to_string())
}

fn parse_count((line, v): (usize, &str)) -> Result<usize, FuzzyError> {
    v.trim()
        .parse::<usize>()
        .map_err(|_| err(line, "a whole number", v))
}

fn parse_number(line: usize, tok: &str, what: &str) -> Result<f64, FuzzyError> {
    match tok.parse::<f64>() {
        Ok(x) if x.is_finite() => Ok(x),
        _ => Err(err(line, format!("a finite number ({what})"), tok)),
    }
}

/// `[a b c]`, numbers separated by spaces and/or commas.
fn parse_array(line: usize, v: &str, what: &str) -> Result<Vec<f64>, FuzzyError> {
    let v = v.trim();
    let inner = v
        .strip_prefix('[')
        .and_then(|r| r.strip_suffix(']'))
        .ok_or_else(|| {
            err(
                line,
                format!("a bracketed list of numbers like [0 1] ({what})"),
                v,
            )
        })?;
    inner
        .split(|c: char| c.is_whitespace() || c == ',')
        .filter(|t| !t.is_empty())
        .map(|t| parse_number(line, t, what))
        .collect()
}

/// A quoted (or bare, up to `stop`) string at the start of `s`; returns it and the rest.
fn take_string<'a>(
    line: usize,
    s: &'a str,
    what: &str,
    stop: char,
) -> Result<(&'a str, &'a str), FuzzyError> {
    let s = s.trim_start();
    let mut chars = s.chars();
    match chars.next() {
        Some(q @ ('\'' | '"')) => {
            let body = &s[1..];
            let end = body
                .find(q)
                .ok_or_else(|| err(line, format!("a closing {q} after the {what}"), s))?;
            Ok((&body[..end], &body[end + 1..]))
        }
        _ => {
            let end = s.find(stop).unwrap_or(s.len());
            let name = s[..end].trim();
            if name.is_empty() {
                return Err(err(line, format!("a quoted {what}"), s));
            }
            Ok((name, &s[end..]))
        }
    }
}

type Variable = (String, [f64; 2], Vec<Term>);

/// `'NB':'trimf',[-3 -3 -2]`, the value of an `MFk=` entry.
fn mf_entry(line: usize, v: &str) -> Result<Term, FuzzyError> {
    let (term_name, rest) = take_string(line, v, "term name", ':')?;
    let rest = rest.trim_start().strip_prefix(':').ok_or_else(|| {
        err(
            line,
            "':' between the term name and its type, as in 'NB':'trimf',[...]",
            rest.trim(),
        )
    })?;
    let (mf_type, rest) = take_string(line, rest, "membership function type", ',')?;
    let rest = rest.trim_start().strip_prefix(',').ok_or_else(|| {
        err(
            line,
            "',' before the parameter list, as in 'trimf',[0 1 2]",
            rest.trim(),
        )
    })?;
    let params = parse_array(line, rest, "membership function parameters")?;
    Ok(Term {
        name: term_name.to_string(),
        mf_type: mf_type.to_string(),
        params,
        formula: None,
    })
}

fn variable(s: &Section<'_>) -> Result<(Variable, VariableLines), FuzzyError> {
    let section = snip(s.name);
    let mut name: Option<(usize, String)> = None;
    let mut range: Option<(usize, [f64; 2])> = None;
    let mut num_mfs: Option<(usize, usize)> = None;
    let mut terms: BTreeMap<usize, (usize, Term)> = BTreeMap::new();
    for &(line, text) in &s.body {
        let (k, v) = text
            .split_once('=')
            .ok_or_else(|| err(line, format!("Key=value in [{section}]"), text))?;
        let k = k.trim();
        match k {
            "Name" => name = Some((line, parse_string((line, v))?)),
            "Range" => {
                let r = parse_array(line, v, "the range")?;
                if r.len() != 2 {
                    return Err(err(line, "Range=[min max] with two numbers", v.trim()));
                }
                range = Some((line, [r[0], r[1]]));
            }
            "NumMFs" => num_mfs = Some((line, parse_count((line, v))?)),
            _ if k.starts_with("MF") && k[2..].parse::<usize>().is_ok() => {
                let idx: usize = k[2..].parse().unwrap_or(0);
                if idx == 0 {
                    return Err(err(line, "MF1, MF2, ... (numbered from 1)", k));
                }
                if terms.insert(idx, (line, mf_entry(line, v)?)).is_some() {
                    return Err(said(
                        line,
                        format!("one MF{idx}= entry in [{section}]"),
                        "a second one",
                    ));
                }
            }
            _ => {} // unknown keys are ignored (newer toolboxes may add fields)
        }
    }
    let missing = |key: &str| said(s.line, format!("a {key}= entry in [{section}]"), "none");
    let (name_line, name) = name.ok_or_else(|| missing("Name"))?;
    let (range_line, range) = range.ok_or_else(|| missing("Range"))?;
    let (mfs_line, num_mfs) = num_mfs.ok_or_else(|| missing("NumMFs"))?;
    if let Some((&idx, &(line, _))) = terms.iter().find(|(i, _)| **i > num_mfs) {
        return Err(said(
            line,
            format!("at most {num_mfs} terms (NumMFs={num_mfs} on line {mfs_line})"),
            format!("MF{idx}"),
        ));
    }
    // Every key is at most num_mfs now, so this loop ends at the first gap, after at most
    // terms.len() + 1 steps, whatever NumMFs says.
    let (mut list, mut lines) = (Vec::new(), Vec::new());
    for i in 1..=num_mfs {
        let Some((line, t)) = terms.remove(&i) else {
            return Err(said(
                s.line,
                format!("an MF{i}= entry in [{section}] (NumMFs={num_mfs} on line {mfs_line})"),
                "none",
            ));
        };
        list.push(t);
        lines.push(line);
    }
    let lines = VariableLines {
        section: s.line,
        name: name_line,
        range: range_line,
        terms: lines,
    };
    Ok(((name, range, list), lines))
}

fn parse_index(line: usize, tok: &str) -> Result<i32, FuzzyError> {
    if let Ok(i) = tok.parse::<i32>() {
        return Ok(i);
    }
    match tok.parse::<f64>() {
        Ok(x) if x.fract() == 0.0 && x.abs() < 1e9 => Ok(x as i32),
        _ => Err(err(line, "an integer term index", tok)),
    }
}

fn parse_rule(line: usize, text: &str, n_in: usize, n_out: usize) -> Result<Rule, FuzzyError> {
    let shape = "a rule like '1 2, 3 (1) : 1' (input terms, output terms, (weight) : connection)";
    let (body, conn) = text
        .rsplit_once(':')
        .ok_or_else(|| err(line, shape, text))?;
    let connection = match conn.trim() {
        "1" => Connection::And,
        "2" => Connection::Or,
        other => return Err(err(line, "connection 1 (AND) or 2 (OR) after ':'", other)),
    };
    let open = body
        .find('(')
        .ok_or_else(|| err(line, "a weight in parentheses, like (1)", body.trim()))?;
    let close = body[open..]
        .find(')')
        .map(|c| c + open)
        .ok_or_else(|| err(line, "')' closing the rule weight", &body[open..]))?;
    if !body[close + 1..].trim().is_empty() {
        return Err(err(
            line,
            "':' right after the weight",
            body[close + 1..].trim(),
        ));
    }
    let weight = parse_number(line, body[open + 1..close].trim(), "the rule weight")?;
    let indices = &body[..open];
    let tokens = |s: &str| -> Result<Vec<i32>, FuzzyError> {
        s.split_whitespace().map(|t| parse_index(line, t)).collect()
    };
    // "3 in rule "1 1 1, 1"": the count found, then the rule's indices as written.
    let arity = |expected: String, found: usize| {
        said(
            line,
            expected,
            format!("{found} in rule {:?}", snip(indices.trim())),
        )
    };
    let (antecedents, consequents) = if let Some((a, c)) = indices.split_once(',') {
        let (a, c) = (tokens(a)?, tokens(c)?);
        if a.len() != n_in {
            return Err(arity(
                format!("{n_in} input term indices before ','"),
                a.len(),
            ));
        }
        if c.len() != n_out {
            return Err(arity(
                format!("{n_out} output term indices after ','"),
                c.len(),
            ));
        }
        (a, c)
    } else {
        let all = tokens(indices)?;
        // Compared without adding: the counts come from the file.
        if all.len() < n_in || all.len() - n_in != n_out {
            return Err(arity(
                format!(
                    "{} term indices ({n_in} inputs, {n_out} outputs)",
                    n_in.saturating_add(n_out)
                ),
                all.len(),
            ));
        }
        (all[..n_in].to_vec(), all[n_in..].to_vec())
    };
    Ok(Rule {
        antecedents,
        consequents,
        weight,
        connection,
        hedges: Vec::new(),
        consequent_hedges: Vec::new(),
        premise: Vec::new(),
    })
}

/// How to write a `Version=` value so that it reads back as `v`: bare (MATLAB's `2.0`) when
/// that works, else in quotes. One of the three is the text `v` was read from, so for a
/// version that came from [`parse_fis`] one always works.
fn version_text(v: &str) -> String {
    let reads_back = |text: &str| unquote(strip_comment(text).trim()) == v;
    [v.to_string(), format!("'{v}'"), format!("\"{v}\"")]
        .into_iter()
        .find(|t| reads_back(t))
        .unwrap_or_else(|| format!("'{v}'"))
}

fn quote(s: &str) -> String {
    if s.contains('\'') {
        format!("\"{s}\"")
    } else {
        format!("'{s}'")
    }
}

fn write_numbers(out: &mut String, xs: &[f64]) {
    out.push('[');
    for (i, x) in xs.iter().enumerate() {
        if i > 0 {
            out.push(' ');
        }
        out.push_str(&format_number(*x));
    }
    out.push(']');
}

impl FuzzySystem {
    /// The system as .fis text, in the layout MATLAB's `writefis` uses. Numbers are written so
    /// that [`parse_fis`] returns an identical system — for a system a .fis can carry (one
    /// read from a .fis, or MATLAB's vocabulary). Only MATLAB's index form is written: what
    /// fuzzylite adds (hedges, general premises, its terms and norms) is not, so for a system
    /// read from FLL or FCL use [`crate::write`] with [`crate::Format::Fis`], which names what
    /// a .fis cannot carry instead of leaving it out.
    pub fn to_fis(&self) -> String {
        use std::fmt::Write as _;
        let mut out = String::new();
        let _ = writeln!(out, "[System]");
        let _ = writeln!(out, "Name={}", quote(&self.name));
        let _ = writeln!(out, "Type={}", quote(self.system_type.as_str()));
        if let Some(v) = &self.version {
            let _ = writeln!(out, "Version={}", version_text(v));
        }
        let _ = writeln!(out, "NumInputs={}", self.inputs.len());
        let _ = writeln!(out, "NumOutputs={}", self.outputs.len());
        let _ = writeln!(out, "NumRules={}", self.rules.len());
        let _ = writeln!(out, "AndMethod={}", quote(&self.and_method));
        let _ = writeln!(out, "OrMethod={}", quote(&self.or_method));
        let _ = writeln!(out, "ImpMethod={}", quote(&self.implication_method));
        let _ = writeln!(out, "AggMethod={}", quote(&self.aggregation_method));
        let _ = writeln!(out, "DefuzzMethod={}", quote(&self.defuzz_method));
        let var =
            |out: &mut String, header: String, name: &str, range: &[f64; 2], terms: &[Term]| {
                let _ = writeln!(out, "\n[{header}]");
                let _ = writeln!(out, "Name={}", quote(name));
                out.push_str("Range=");
                write_numbers(out, range);
                out.push('\n');
                let _ = writeln!(out, "NumMFs={}", terms.len());
                for (i, t) in terms.iter().enumerate() {
                    let _ = write!(out, "MF{}={}:{},", i + 1, quote(&t.name), quote(&t.mf_type));
                    write_numbers(out, &t.params);
                    out.push('\n');
                }
            };
        for (i, v) in self.inputs.iter().enumerate() {
            var(
                &mut out,
                format!("Input{}", i + 1),
                &v.name,
                &v.range,
                &v.terms,
            );
        }
        for (i, v) in self.outputs.iter().enumerate() {
            var(
                &mut out,
                format!("Output{}", i + 1),
                &v.name,
                &v.range,
                &v.terms,
            );
        }
        let _ = writeln!(out, "\n[Rules]");
        for r in &self.rules {
            let ante: Vec<String> = r.antecedents.iter().map(|i| i.to_string()).collect();
            let cons: Vec<String> = r.consequents.iter().map(|i| i.to_string()).collect();
            let conn = match r.connection {
                Connection::And => 1,
                Connection::Or => 2,
            };
            let _ = writeln!(
                out,
                "{}, {} ({}) : {}",
                ante.join(" "),
                cons.join(" "),
                format_number(r.weight),
                conn
            );
        }
        out
    }
}
