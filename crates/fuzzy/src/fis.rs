//! Reading and writing MATLAB .fis files. Works on strings only: the caller does the I/O.
//!
//! Accepted: what MATLAB's `writefis` produces (`[System]`, `[InputN]`, `[OutputN]`, `[Rules]`,
//! `Version=2.0`, `NumMFs`, `MF1='NB':'trimf',[-3 -3 -2]`, rules like `1 1, 7 4 2 (1) : 1`),
//! plus comments starting with `%` or `#` (outside quotes), names in single or double quotes
//! or unquoted, and rule lines with or without the comma between antecedents and consequents.
//! Unknown keys are ignored. Everything else is an error naming the line and what was expected.

use std::collections::BTreeMap;

use crate::FuzzyError;
use crate::system::{
    Connection, FuzzySystem, InputVariable, OutputVariable, Rule, SystemType, Term,
};

fn err(line: usize, expected: impl Into<String>, found: impl AsRef<str>) -> FuzzyError {
    let found = found.as_ref();
    let found = if found.is_empty() {
        "nothing".to_string()
    } else {
        let mut s: String = found.chars().take(60).collect();
        if found.chars().count() > 60 {
            s.push('…');
        }
        format!("'{s}'")
    };
    FuzzyError::Parse {
        line,
        expected: expected.into(),
        found,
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

/// Parse the text of a .fis file.
pub fn parse_fis(text: &str) -> Result<FuzzySystem, FuzzyError> {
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
    let end_line = last_line + 1;

    let mut system: Option<(usize, KeyValues<'_>)> = None;
    let mut inputs: BTreeMap<usize, &Section<'_>> = BTreeMap::new();
    let mut outputs: BTreeMap<usize, &Section<'_>> = BTreeMap::new();
    let mut rules: Option<&Section<'_>> = None;
    for s in &sections {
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
            if system.is_some() {
                return Err(err(
                    s.line,
                    "a single [System] section",
                    "a second [System]",
                ));
            }
            system = Some((s.line, key_values(s)?));
        } else if s.name == "Rules" {
            if rules.is_some() {
                return Err(err(s.line, "a single [Rules] section", "a second [Rules]"));
            }
            rules = Some(s);
        } else if let Some(n) = numbered("Input") {
            let n = n?;
            if inputs.insert(n, s).is_some() {
                return Err(err(
                    s.line,
                    format!("one [Input{n}] section"),
                    "a second one",
                ));
            }
        } else if let Some(n) = numbered("Output") {
            let n = n?;
            if outputs.insert(n, s).is_some() {
                return Err(err(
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

    let (sys_line, sys) = system.ok_or_else(|| err(1, "a [System] section", "none in the file"))?;
    let get = |key: &str| -> Result<(usize, &str), FuzzyError> {
        sys.get(key)
            .copied()
            .ok_or_else(|| err(sys_line, format!("a {key}= entry in [System]"), "none"))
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
    let num_inputs = parse_count(get("NumInputs")?)?;
    let num_outputs = parse_count(get("NumOutputs")?)?;
    let (num_rules_line, num_rules_raw) = get("NumRules")?;
    let num_rules = parse_count((num_rules_line, num_rules_raw))?;
    let and_method = parse_string(get("AndMethod")?)?;
    let or_method = parse_string(get("OrMethod")?)?;
    let implication_method = parse_string(get("ImpMethod")?)?;
    let aggregation_method = parse_string(get("AggMethod")?)?;
    let defuzz_method = parse_string(get("DefuzzMethod")?)?;

    let variables =
        |map: &BTreeMap<usize, &Section<'_>>, what: &str, count: usize, count_key: &str| {
            let mut vars = Vec::with_capacity(count);
            for n in 1..=count {
                let s = map.get(&n).ok_or_else(|| {
                    err(
                        sys_line,
                        format!("a [{what}{n}] section ({count_key}={count})"),
                        "none",
                    )
                })?;
                vars.push(variable(s)?);
            }
            if let Some((&n, s)) = map.iter().find(|(n, _)| **n > count) {
                return Err(err(
                    s.line,
                    format!("at most {count} [{what}N] sections ({count_key}={count})"),
                    format!("[{what}{n}]"),
                ));
            }
            Ok::<_, FuzzyError>(vars)
        };
    let inputs: Vec<InputVariable> = variables(&inputs, "Input", num_inputs, "NumInputs")?
        .into_iter()
        .map(|(name, range, terms)| InputVariable { name, range, terms })
        .collect();
    let outputs: Vec<OutputVariable> = variables(&outputs, "Output", num_outputs, "NumOutputs")?
        .into_iter()
        .map(|(name, range, terms)| OutputVariable { name, range, terms })
        .collect();

    let mut rule_list = Vec::with_capacity(num_rules);
    if let Some(s) = rules {
        for &(line, text) in &s.body {
            if rule_list.len() == num_rules {
                return Err(err(
                    line,
                    format!("no more rules (NumRules={num_rules} on line {num_rules_line})"),
                    text,
                ));
            }
            rule_list.push(parse_rule(line, text, num_inputs, num_outputs)?);
        }
    }
    if rule_list.len() != num_rules {
        let line = rules.map_or(end_line, |s| s.body.last().map_or(s.line, |b| b.0) + 1);
        return Err(err(
            line,
            format!("{num_rules} rule lines (NumRules={num_rules} on line {num_rules_line})"),
            format!("{} rules", rule_list.len()),
        ));
    }

    Ok(FuzzySystem {
        name,
        system_type,
        version,
        and_method,
        or_method,
        implication_method,
        aggregation_method,
        defuzz_method,
        inputs,
        outputs,
        rules: rule_list,
    })
}

fn key_values<'a>(s: &Section<'a>) -> Result<KeyValues<'a>, FuzzyError> {
    let mut map = BTreeMap::new();
    for &(line, text) in &s.body {
        let (k, v) = text
            .split_once('=')
            .ok_or_else(|| err(line, format!("Key=value in [{}]", s.name), text))?;
        let k = k.trim();
        if map.insert(k.to_string(), (line, v.trim())).is_some() {
            return Err(err(
                line,
                format!("one {k}= entry in [{}]", s.name),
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

fn variable(s: &Section<'_>) -> Result<Variable, FuzzyError> {
    let mut name: Option<String> = None;
    let mut range: Option<[f64; 2]> = None;
    let mut num_mfs: Option<(usize, usize)> = None;
    let mut terms: BTreeMap<usize, (usize, Term)> = BTreeMap::new();
    for &(line, text) in &s.body {
        let (k, v) = text
            .split_once('=')
            .ok_or_else(|| err(line, format!("Key=value in [{}]", s.name), text))?;
        let k = k.trim();
        match k {
            "Name" => name = Some(parse_string((line, v))?),
            "Range" => {
                let r = parse_array(line, v, "the range")?;
                if r.len() != 2 {
                    return Err(err(line, "Range=[min max] with two numbers", v.trim()));
                }
                range = Some([r[0], r[1]]);
            }
            "NumMFs" => num_mfs = Some((line, parse_count((line, v))?)),
            _ if k.starts_with("MF") && k[2..].parse::<usize>().is_ok() => {
                let idx: usize = k[2..].parse().unwrap_or(0);
                if idx == 0 {
                    return Err(err(line, "MF1, MF2, ... (numbered from 1)", k));
                }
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
                let term = Term {
                    name: term_name.to_string(),
                    mf_type: mf_type.to_string(),
                    params,
                };
                if terms.insert(idx, (line, term)).is_some() {
                    return Err(err(
                        line,
                        format!("one MF{idx}= entry in [{}]", s.name),
                        "a second one",
                    ));
                }
            }
            _ => {} // unknown keys are ignored (newer toolboxes may add fields)
        }
    }
    let name = name.ok_or_else(|| err(s.line, format!("a Name= entry in [{}]", s.name), "none"))?;
    let range =
        range.ok_or_else(|| err(s.line, format!("a Range= entry in [{}]", s.name), "none"))?;
    let (mfs_line, num_mfs) =
        num_mfs.ok_or_else(|| err(s.line, format!("a NumMFs= entry in [{}]", s.name), "none"))?;
    if let Some((&idx, &(line, _))) = terms.iter().find(|(i, _)| **i > num_mfs) {
        return Err(err(
            line,
            format!("at most {num_mfs} terms (NumMFs={num_mfs} on line {mfs_line})"),
            format!("MF{idx}"),
        ));
    }
    let mut list = Vec::with_capacity(num_mfs);
    for i in 1..=num_mfs {
        match terms.remove(&i) {
            Some((_, t)) => list.push(t),
            None => {
                return Err(err(
                    s.line,
                    format!(
                        "an MF{i}= entry in [{}] (NumMFs={num_mfs} on line {mfs_line})",
                        s.name
                    ),
                    "none",
                ));
            }
        }
    }
    Ok((name, range, list))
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
    let (antecedents, consequents) = if let Some((a, c)) = indices.split_once(',') {
        let (a, c) = (tokens(a)?, tokens(c)?);
        if a.len() != n_in {
            return Err(err(
                line,
                format!("{n_in} input term indices before ','"),
                format!("{} in '{}'", a.len(), indices.trim()),
            ));
        }
        if c.len() != n_out {
            return Err(err(
                line,
                format!("{n_out} output term indices after ','"),
                format!("{} in '{}'", c.len(), indices.trim()),
            ));
        }
        (a, c)
    } else {
        let all = tokens(indices)?;
        if all.len() != n_in + n_out {
            return Err(err(
                line,
                format!(
                    "{} term indices ({n_in} inputs, {n_out} outputs)",
                    n_in + n_out
                ),
                format!("{} in '{}'", all.len(), indices.trim()),
            ));
        }
        (all[..n_in].to_vec(), all[n_in..].to_vec())
    };
    Ok(Rule {
        antecedents,
        consequents,
        weight,
        connection,
    })
}

/// Shortest text that parses back to the same `f64`, bit for bit; exponent form only for very
/// large or small magnitudes. MATLAB's reader accepts both forms.
pub(crate) fn format_number(x: f64) -> String {
    let a = x.abs();
    if a != 0.0 && !(1e-5..1e16).contains(&a) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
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
    /// that [`parse_fis`] returns an identical system.
    pub fn to_fis(&self) -> String {
        use std::fmt::Write as _;
        let mut out = String::new();
        let _ = writeln!(out, "[System]");
        let _ = writeln!(out, "Name={}", quote(&self.name));
        let _ = writeln!(out, "Type={}", quote(self.system_type.as_str()));
        if let Some(v) = &self.version {
            let _ = writeln!(out, "Version={v}");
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
