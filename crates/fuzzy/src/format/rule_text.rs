//! Rules written as text, `if e is NB and ec is not PS then du is Z with 0.5`, as FLL and FCL
//! write them (keywords in any case), read into and written from MATLAB's index form.
//!
//! The antecedent is parsed with `and` binding tighter than `or` and parentheses. A flat AND
//! or a flat OR over distinct variables is kept in MATLAB's index form (`any`, always 1, is
//! MATLAB's "don't care" in an AND rule); any other premise (the two mixed, a variable named
//! twice, `any` in an OR) as fuzzylite keeps it, a tree ([`Rule::premise`]), written back
//! with the parentheses its shape needs.

use crate::FuzzyError;
use crate::error::snip;
use crate::number::format_number;
use crate::system::{Connection, FuzzySystem, Hedge, PremiseStep, Rule};

/// Most tokens read from one rule, and most nesting of parentheses (bounded work).
const MAX_TOKENS: usize = 4096;
const MAX_DEPTH: usize = 64;

fn syntax(line: usize, expected: &str, found: &str) -> FuzzyError {
    FuzzyError::Parse {
        line,
        expected: expected.to_string(),
        found: if found.is_empty() {
            "the end of the rule".to_string()
        } else {
            format!("{:?}", snip(found))
        },
    }
}

fn tokens(line: usize, text: &str) -> Result<Vec<&str>, FuzzyError> {
    let mut out = Vec::new();
    for word in text.split_whitespace() {
        let mut rest = word;
        while !rest.is_empty() {
            let cut = rest.find(['(', ')']).unwrap_or(rest.len());
            let (head, tail) = if cut == 0 {
                rest.split_at(1)
            } else {
                rest.split_at(cut)
            };
            out.push(head);
            rest = tail;
            if out.len() > MAX_TOKENS {
                return Err(syntax(line, "a rule of at most 4096 words", "more"));
            }
        }
    }
    Ok(out)
}

enum Node {
    /// Variable slot (inputs, then outputs of a chained system) and term (1-based; negative:
    /// NOT; 0: any), and the hedges other than a
    /// lone NOT in the order they apply (empty for none).
    Leaf(usize, i32, Vec<Hedge>),
    And(Box<Node>, Box<Node>),
    Or(Box<Node>, Box<Node>),
}

struct Reader<'t, 's> {
    format: &'static str,
    line: usize,
    toks: &'t [&'s str],
    at: usize,
    system: &'t FuzzySystem,
}

fn is(tok: Option<&&str>, word: &str) -> bool {
    tok.is_some_and(|t| t.eq_ignore_ascii_case(word))
}

impl<'s> Reader<'_, 's> {
    fn peek(&self) -> Option<&&'s str> {
        self.toks.get(self.at)
    }

    fn next(&mut self, expected: &str) -> Result<&'s str, FuzzyError> {
        let t = self
            .peek()
            .copied()
            .ok_or_else(|| syntax(self.line, expected, ""))?;
        self.at += 1;
        Ok(t)
    }

    fn unsupported(&self, what: String) -> FuzzyError {
        FuzzyError::Unsupported {
            format: self.format,
            what,
        }
        .at(Some(self.line))
    }

    fn or_expr(&mut self, depth: usize) -> Result<Node, FuzzyError> {
        let mut left = self.and_expr(depth)?;
        while is(self.peek(), "or") {
            self.at += 1;
            left = Node::Or(Box::new(left), Box::new(self.and_expr(depth)?));
        }
        Ok(left)
    }

    fn and_expr(&mut self, depth: usize) -> Result<Node, FuzzyError> {
        let mut left = self.factor(depth)?;
        while is(self.peek(), "and") {
            self.at += 1;
            left = Node::And(Box::new(left), Box::new(self.factor(depth)?));
        }
        Ok(left)
    }

    fn factor(&mut self, depth: usize) -> Result<Node, FuzzyError> {
        if self.peek() == Some(&"(") {
            if depth >= MAX_DEPTH {
                return Err(syntax(self.line, "at most 64 nested parentheses", "more"));
            }
            self.at += 1;
            let node = self.or_expr(depth + 1)?;
            let t = self.next("')'")?;
            if t != ")" {
                return Err(syntax(self.line, "')'", t));
            }
            return Ok(node);
        }
        let name = self.next("an input variable")?;
        // An output in a premise (a chained system) takes the slot after the inputs.
        let n_in = self.system.inputs.len();
        let (i, var) = match self.system.input_index(name) {
            Some(i) => (i, &self.system.inputs[i].terms),
            None => match self.system.output_index(name) {
                Some(k) => (n_in + k, &self.system.outputs[k].terms),
                None => {
                    return Err(syntax(
                        self.line,
                        "the name of an input or output variable",
                        name,
                    ));
                }
            },
        };
        let (negate, any, term, chain) = self.hedges_and_term("a term of the variable")?;
        let value = if any {
            0
        } else {
            let t = var.iter().position(|t| t.name == term).ok_or_else(|| {
                syntax(
                    self.line,
                    &format!("a term of variable '{}'", snip(name)),
                    term,
                )
            })?;
            let t = t as i32 + 1;
            if negate && chain.is_empty() { -t } else { t }
        };
        Ok(Node::Leaf(i, value, chain))
    }

    /// `is [hedges] term`: whether negated an odd number of times, whether `any`, the term,
    /// and, when a hedge other than `not` is present, every hedge in the order they apply
    /// (from the term outward; else empty).
    fn hedges_and_term(
        &mut self,
        what: &str,
    ) -> Result<(bool, bool, &'s str, Vec<Hedge>), FuzzyError> {
        let t = self.next("'is'")?;
        if !t.eq_ignore_ascii_case("is") {
            return Err(syntax(self.line, "'is'", t));
        }
        let mut negate = false;
        let mut words = Vec::new();
        loop {
            let t = self.next(what)?;
            let hedge = match t.to_ascii_lowercase().as_str() {
                "not" => Hedge::Not,
                "very" => Hedge::Very,
                "somewhat" => Hedge::Somewhat,
                "extremely" => Hedge::Extremely,
                "seldom" => Hedge::Seldom,
                "any" => {
                    if !words.is_empty() {
                        return Err(self.unsupported("a hedge on 'any'".into()));
                    }
                    return Ok((false, true, t, Vec::new()));
                }
                _ => {
                    let plain = words.iter().all(|h| *h == Hedge::Not);
                    words.reverse();
                    let chain = if plain { Vec::new() } else { words };
                    return Ok((negate, false, t, chain));
                }
            };
            if words.len() >= 16 {
                return Err(syntax(self.line, "at most 16 hedges", t));
            }
            negate ^= hedge == Hedge::Not;
            words.push(hedge);
        }
    }
}

fn leaves(node: &Node, or: bool, out: &mut Vec<(usize, i32, Vec<Hedge>)>) -> bool {
    match node {
        Node::Leaf(i, t, h) => {
            out.push((*i, *t, h.clone()));
            true
        }
        Node::And(a, b) if !or => leaves(a, or, out) && leaves(b, or, out),
        Node::Or(a, b) if or => leaves(a, or, out) && leaves(b, or, out),
        _ => false,
    }
}

/// `any` stands on the first term of variable slot `i` (1 whatever its degree): it needs one.
fn any_term(r: &Reader<'_, '_>, system: &FuzzySystem, i: usize) -> Result<(), FuzzyError> {
    match system.premise_variable(i) {
        Some((_, _, terms)) if !terms.is_empty() => Ok(()),
        _ => Err(r.unsupported("'any' of a variable without terms".into())),
    }
}

/// A premise of only `any`: a rule that always fires, kept as fuzzylite's hedge on the first
/// term of the first such variable (MATLAB's all-don't-care rule has no premise).
fn always(
    r: &Reader<'_, '_>,
    system: &FuzzySystem,
    first_any: Option<usize>,
    antecedents: &mut [i32],
    hedges: &mut Vec<Vec<Hedge>>,
) -> Result<(), FuzzyError> {
    let i = first_any.ok_or_else(|| r.unsupported("a premise of nothing".into()))?;
    any_term(r, system, i)?;
    antecedents[i] = 1;
    hedges.resize(antecedents.len(), Vec::new());
    hedges[i] = vec![Hedge::Any];
    Ok(())
}

/// Read one rule: `if ANTECEDENT then CONSEQUENT [with WEIGHT]`, keywords in any case.
pub(crate) fn parse_rule(
    format: &'static str,
    line: usize,
    text: &str,
    system: &FuzzySystem,
) -> Result<Rule, FuzzyError> {
    let toks = tokens(line, text)?;
    let mut r = Reader {
        format,
        line,
        toks: &toks,
        at: 0,
        system,
    };
    let first = r.next("'if'")?;
    if !first.eq_ignore_ascii_case("if") {
        return Err(syntax(line, "'if'", first));
    }
    let tree = r.or_expr(0)?;
    let t = r.next("'then'")?;
    if !t.eq_ignore_ascii_case("then") {
        return Err(syntax(line, "'and', 'or' or 'then'", t));
    }
    let (antecedents, connection, hedges, premise) = match flat_premise(&r, system, &tree)? {
        Some((antecedents, connection, hedges)) => (antecedents, connection, hedges, Vec::new()),
        None => (
            vec![0; system.inputs.len()],
            Connection::And,
            Vec::new(),
            general_premise(&r, system, &tree)?,
        ),
    };
    let (consequents, consequent_hedges) = consequents(&mut r)?;
    let weight = match r.peek() {
        Some(t) if t.eq_ignore_ascii_case("with") => {
            r.at += 1;
            let w = r.next("a weight")?;
            w.parse::<f64>()
                .ok()
                .filter(|w| w.is_finite())
                .ok_or_else(|| syntax(line, "a weight (a number in [0, 1])", w))?
        }
        _ => 1.0,
    };
    if let Some(t) = r.peek() {
        return Err(syntax(line, "'and', 'with' or the end of the rule", t));
    }
    Ok(Rule {
        antecedents,
        consequents,
        weight,
        connection,
        hedges,
        consequent_hedges,
        premise,
    })
}

type Flat = (Vec<i32>, Connection, Vec<Vec<Hedge>>);

/// A rule that combines degrees with `and` (or `or`) needs the rule block's conjunction (or
/// disjunction): fuzzylite refuses to evaluate it without one, so the reader refuses it too
/// rather than supply MATLAB's default. `(conjunction, disjunction)` say which are given.
pub(crate) fn check_norms(
    format: &'static str,
    line: usize,
    rule: &Rule,
    (conjunction, disjunction): (bool, bool),
) -> Result<(), FuzzyError> {
    let combined = rule.antecedents.iter().filter(|&&a| a != 0).count() > 1;
    let uses = |step: PremiseStep, connection: Connection| {
        rule.premise.contains(&step) || (combined && rule.connection == connection)
    };
    for (given, step, connection, word, key) in [
        (
            conjunction,
            PremiseStep::And,
            Connection::And,
            "and",
            "conjunction",
        ),
        (
            disjunction,
            PremiseStep::Or,
            Connection::Or,
            "or",
            "disjunction",
        ),
    ] {
        if !given && uses(step, connection) {
            return Err(FuzzyError::Unsupported {
                format,
                what: format!(
                    "a rule with '{word}' in a rule block whose {key} is none or missing (fuzzylite cannot evaluate it; name the {key})"
                ),
            }
            .at(Some(line)));
        }
    }
    Ok(())
}

/// The premise in MATLAB's index form (a flat AND or a flat OR naming each variable once),
/// or `None` when that form cannot say it.
fn flat_premise(
    r: &Reader<'_, '_>,
    system: &FuzzySystem,
    tree: &Node,
) -> Result<Option<Flat>, FuzzyError> {
    let or = matches!(tree, Node::Or(..));
    let mut flat = Vec::new();
    if !leaves(tree, or, &mut flat) {
        return Ok(None);
    }
    let n_in = system.inputs.len();
    let slots = n_in + system.outputs.len();
    let mut seen = vec![false; slots];
    for (i, _, _) in &flat {
        if std::mem::replace(&mut seen[*i], true) {
            return Ok(None);
        }
    }
    let mut antecedents = vec![0; slots];
    let mut first_any: Option<usize> = None;
    let mut hedges = Vec::new();
    for (i, t, chain) in flat {
        if !chain.is_empty() {
            hedges.resize(slots, Vec::new());
            hedges[i] = chain;
        }
        if t == 0 && or {
            // fuzzylite's `any` in a disjunction makes the rule always fire; MATLAB's 0
            // would leave the input out.
            return Ok(None);
        }
        if t == 0 {
            first_any.get_or_insert(i);
        }
        antecedents[i] = t;
    }
    if antecedents.iter().all(|&a| a == 0) {
        always(r, system, first_any, &mut antecedents, &mut hedges)?;
    }
    // Only a chained rule (an output in its premise) keeps the output slots.
    if antecedents[n_in..].iter().all(|&a| a == 0)
        && hedges[n_in.min(hedges.len())..].iter().all(Vec::is_empty)
    {
        antecedents.truncate(n_in);
    }
    if !hedges.is_empty() {
        hedges.resize(antecedents.len(), Vec::new());
    }
    let connection = if or { Connection::Or } else { Connection::And };
    Ok(Some((antecedents, connection, hedges)))
}

/// The premise as fuzzylite keeps it, a tree, in postfix order. `any` is its hedge on the
/// variable's first term (1 whatever the degree).
fn general_premise(
    r: &Reader<'_, '_>,
    system: &FuzzySystem,
    tree: &Node,
) -> Result<Vec<PremiseStep>, FuzzyError> {
    fn walk(
        r: &Reader<'_, '_>,
        system: &FuzzySystem,
        node: &Node,
        out: &mut Vec<PremiseStep>,
    ) -> Result<(), FuzzyError> {
        match node {
            Node::Leaf(i, 0, _) => {
                any_term(r, system, *i)?;
                out.push(PremiseStep::Is {
                    variable: *i,
                    term: 1,
                    hedges: vec![Hedge::Any],
                });
            }
            Node::Leaf(i, t, h) => out.push(PremiseStep::Is {
                variable: *i,
                term: *t,
                hedges: h.clone(),
            }),
            Node::And(a, b) | Node::Or(a, b) => {
                walk(r, system, a, out)?;
                walk(r, system, b, out)?;
                out.push(if matches!(node, Node::And(..)) {
                    PremiseStep::And
                } else {
                    PremiseStep::Or
                });
            }
        }
        Ok(())
    }
    let mut out = Vec::new();
    walk(r, system, tree, &mut out)?;
    Ok(out)
}

/// Each output's consequent term (+ 1; 0: none) and the hedges on the firing strength for it
/// (empty when no conclusion has one). fuzzylite 6 hedges the strength in place, conclusion
/// after conclusion, so each list holds the hedges written up to its conclusion.
fn consequents(r: &mut Reader<'_, '_>) -> Result<(Vec<i32>, Vec<Vec<Hedge>>), FuzzyError> {
    let system = r.system;
    let mut out = vec![0; system.outputs.len()];
    let mut hedges = vec![Vec::new(); system.outputs.len()];
    let mut running = Vec::new();
    loop {
        let name = r.next("an output variable")?;
        let k = system
            .output_index(name)
            .ok_or_else(|| syntax(r.line, "the name of an output variable", name))?;
        let (negate, any, term, chain) = r.hedges_and_term("a term of the output")?;
        if any {
            return Err(r.unsupported(
                "'any' in a consequent (fuzzylite would set the firing strength to 1)".into(),
            ));
        }
        // A lone `not` (or an odd number of them) is fuzzylite's 1 − strength here.
        if chain.is_empty() && negate {
            running.push(Hedge::Not);
        }
        running.extend(chain);
        hedges[k].clone_from(&running);
        let t = system.outputs[k]
            .terms
            .iter()
            .position(|t| t.name == term)
            .ok_or_else(|| {
                syntax(
                    r.line,
                    &format!("a term of output '{}'", snip(&system.outputs[k].name)),
                    term,
                )
            })?;
        if out[k] != 0 {
            return Err(r.unsupported(format!(
                "output '{}' named twice in one conclusion",
                snip(&system.outputs[k].name)
            )));
        }
        out[k] = t as i32 + 1;
        if is(r.peek(), "and") {
            r.at += 1;
        } else {
            if running.is_empty() {
                hedges.clear();
            }
            return Ok((out, hedges));
        }
    }
}

/// The text of rule `rule` (`if … then … [with w]`) with keywords as `kw` spells them
/// (`["if", "then", "and", "or", "is", "not", "with"]`), or why the target cannot say it.
pub(crate) fn rule_text(
    system: &FuzzySystem,
    rule: &Rule,
    kw: [&str; 7],
) -> Result<String, String> {
    let [k_if, k_then, k_and, k_or, k_is, k_not, k_with] = kw;
    let mut premise = Vec::new();
    for (i, &a) in rule.antecedents.iter().enumerate() {
        if a != 0 {
            let hedges = rule.hedges.get(i).map_or(&[][..], Vec::as_slice);
            premise.push(proposition(system, (i, a, hedges), [k_is, k_not])?);
        }
    }
    if !rule.premise.is_empty() {
        premise = vec![general_text(
            system,
            &rule.premise,
            [k_and, k_or, k_is, k_not],
        )?];
    }
    let mut conclusion = Vec::new();
    let mut said: &[Hedge] = &[];
    for k in conclusion_order(rule)? {
        let c = rule.consequents[k];
        let v = system
            .outputs
            .get(k)
            .ok_or("a consequent past the last output")?;
        let t = v
            .terms
            .get(c as usize - 1)
            .ok_or("a term index past the last term")?;
        let chain = rule.consequent_hedges.get(k).map_or(&[][..], Vec::as_slice);
        let mut hedged = String::new();
        // The hedges this conclusion adds to those before it, outermost first.
        for h in chain[said.len()..].iter().rev() {
            hedged.push(' ');
            hedged.push_str(if *h == Hedge::Not { k_not } else { h.name() });
        }
        said = chain;
        conclusion.push(format!("{} {k_is}{hedged} {}", v.name, t.name));
    }
    if premise.is_empty() || conclusion.is_empty() {
        return Err("a rule without a premise or without a conclusion".into());
    }
    let join = if rule.connection == Connection::Or {
        k_or
    } else {
        k_and
    };
    let mut s = format!(
        "{k_if} {} {k_then} {}",
        premise.join(&format!(" {join} ")),
        conclusion.join(&format!(" {k_and} "))
    );
    if rule.weight != 1.0 {
        s.push_str(&format!(" {k_with} {}", format_number(rule.weight)));
    }
    Ok(s)
}

/// `variable is [hedges] term` for term `a` (signed: negative is NOT) of slot `i`.
fn proposition(
    system: &FuzzySystem,
    (i, a, hedges): (usize, i32, &[Hedge]),
    [k_is, k_not]: [&str; 2],
) -> Result<String, String> {
    let (_, name, terms) = system
        .premise_variable(i)
        .ok_or("an antecedent past the last output")?;
    let t = (a != 0)
        .then(|| terms.get(a.unsigned_abs() as usize - 1))
        .flatten()
        .ok_or("a term index past the last term")?;
    if hedges == [Hedge::Any] {
        return Ok(format!("{name} {k_is} any"));
    }
    let mut not = if a < 0 {
        format!(" {k_not}")
    } else {
        String::new()
    };
    // The hedges are written outermost first.
    for h in hedges.iter().rev() {
        not.push(' ');
        not.push_str(if *h == Hedge::Not { k_not } else { h.name() });
    }
    Ok(format!("{name} {k_is}{not} {}", t.name))
}

/// A general premise in infix, with the parentheses that make it read back as the same tree
/// (`and` binds tighter than `or`, both group from the left).
fn general_text(
    system: &FuzzySystem,
    steps: &[PremiseStep],
    [k_and, k_or, k_is, k_not]: [&str; 4],
) -> Result<String, String> {
    // (text, operator at its root: None for a proposition)
    let mut stack: Vec<(String, Option<bool>)> = Vec::new();
    for step in steps {
        let or = match step {
            PremiseStep::Is {
                variable,
                term,
                hedges,
            } => {
                let text = proposition(system, (*variable, *term, hedges), [k_is, k_not])?;
                stack.push((text, None));
                continue;
            }
            PremiseStep::And => false,
            PremiseStep::Or => true,
        };
        let (b, b_or) = stack.pop().ok_or("an operator without operands")?;
        let (a, a_or) = stack.pop().ok_or("an operator without operands")?;
        let a = if !or && a_or == Some(true) {
            format!("({a})")
        } else {
            a
        };
        let b = match b_or {
            // Only an AND right of an OR needs none.
            Some(b_or) if !or || b_or => format!("({b})"),
            _ => b,
        };
        let k = if or { k_or } else { k_and };
        stack.push((format!("{a} {k} {b}"), Some(or)));
    }
    match (stack.pop(), stack.is_empty()) {
        (Some((text, _)), true) => Ok(text),
        _ => Err("a premise that does not reduce to one degree".into()),
    }
}

/// The outputs a rule concludes on, in an order in which fuzzylite's in-place hedging of the
/// firing strength gives each its `consequent_hedges` list (each list extends the one before),
/// or why there is none.
fn conclusion_order(rule: &Rule) -> Result<Vec<usize>, String> {
    let mut ks = Vec::new();
    for (k, &c) in rule.consequents.iter().enumerate() {
        if c < 0 {
            return Err("a negated consequent (MATLAB complements the set; fuzzylite's 'not' would act on the firing strength)".into());
        }
        if c > 0 {
            ks.push(k);
        }
    }
    let hedges = &rule.consequent_hedges;
    if hedges.is_empty() {
        return Ok(ks);
    }
    if hedges.len() != rule.consequents.len() {
        return Err("consequent hedge lists that do not match the outputs".into());
    }
    ks.sort_by_key(|&k| hedges[k].len());
    if ks
        .windows(2)
        .any(|w| !hedges[w[1]].starts_with(&hedges[w[0]]))
    {
        return Err("hedges on conclusions that fuzzylite cannot say (it hedges the firing strength in place, so each conclusion's hedges must extend those of the one before)".into());
    }
    Ok(ks)
}
