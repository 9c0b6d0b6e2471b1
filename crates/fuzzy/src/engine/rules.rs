//! Stages 3 and 4 of `Engine::new`: the rules' antecedents, and the index that skips rules
//! with a zero premise.

use crate::FuzzyError;
use crate::options::MAX_TABLE_ENTRIES;
use crate::system::{Connection, FuzzySystem, Hedge, Place, PremiseStep, Rule};

use super::compiled::{
    Antecedent, CompiledInput, CompiledRule, PREMISE_STACK, PremiseOp, RuleIndex,
};

/// The compiled rules, their antecedents, the antecedents' hedges and the steps of the
/// general premises.
pub(super) struct Compiled {
    pub(super) rules: Vec<CompiledRule>,
    pub(super) antecedents: Vec<Antecedent>,
    pub(super) hedges: Vec<Hedge>,
    pub(super) premise_ops: Vec<PremiseOp>,
}

/// Each rule's arity, weight and antecedents (with their hedges).
pub(super) fn compile(
    system: &FuzzySystem,
    inputs: &[CompiledInput],
) -> Result<Compiled, FuzzyError> {
    let (n_in, n_out) = (system.inputs.len(), system.outputs.len());
    // Where each antecedent slot's terms are in the membership buffer: the inputs', then (for
    // a chained rule, one with an output in its premise) the outputs' after them.
    let mut slots: Vec<(usize, usize)> = inputs.iter().map(|i| (i.first, i.count)).collect();
    let mut next = inputs.last().map_or(0, |i| i.first + i.count);
    for v in &system.outputs {
        slots.push((next, v.terms.len()));
        next += v.terms.len();
    }
    let mut out = Compiled {
        rules: Vec::with_capacity(system.rules.len()),
        antecedents: Vec::new(),
        hedges: Vec::new(),
        premise_ops: Vec::new(),
    };
    for (r, rule) in system.rules.iter().enumerate() {
        let rule_no = r + 1;
        let at = |e: FuzzyError| e.at(system.line_of(Place::Rule(r)));
        // A chained rule has one antecedent per input and then one per output.
        let n_ante = if rule.antecedents.len() == n_in + n_out && n_out > 0 {
            n_in + n_out
        } else {
            n_in
        };
        for (what, expected, found) in [
            ("input", n_ante, rule.antecedents.len()),
            ("output", n_out, rule.consequents.len()),
            ("hedge list", n_ante, rule.hedges.len()),
            ("consequent hedge list", n_out, rule.consequent_hedges.len()),
        ] {
            if found != expected && !(what.ends_with("hedge list") && found == 0) {
                return Err(at(FuzzyError::RuleArity {
                    rule: rule_no,
                    what,
                    expected,
                    found,
                }));
            }
        }
        if !(rule.weight.is_finite() && (0.0..=1.0).contains(&rule.weight)) {
            return Err(at(FuzzyError::RuleWeight {
                rule: rule_no,
                weight: rule.weight,
            }));
        }
        let start = out.antecedents.len();
        let ops_start = out.premise_ops.len() as u32;
        if rule.premise.is_empty() {
            for (i, &a) in rule.antecedents.iter().enumerate() {
                if a == 0 {
                    // Don't care: the identity of AND (1) and of OR (0), so it can be left out.
                    continue;
                }
                let hedges = rule.hedges.get(i).map_or(&[][..], Vec::as_slice);
                out.push(system, &slots, (rule_no, i, a), hedges)
                    .map_err(at)?;
            }
        } else {
            general(system, &slots, (rule_no, rule), &mut out).map_err(at)?;
        }
        if out.antecedents.len() == start {
            return Err(at(FuzzyError::RuleWithoutPremise { rule: rule_no }));
        }
        out.rules.push(CompiledRule {
            start,
            end: out.antecedents.len(),
            weight: rule.weight,
            or: rule.connection == Connection::Or,
            program: (ops_start, out.premise_ops.len() as u32),
        });
    }
    Ok(out)
}

impl Compiled {
    /// Term `a` of variable slot `i` (signed: negative is NOT) with `hedges`, as the rule's
    /// next antecedent.
    fn push(
        &mut self,
        system: &FuzzySystem,
        slots: &[(usize, usize)],
        (rule, i, a): (usize, usize, i32),
        hedges: &[Hedge],
    ) -> Result<(), FuzzyError> {
        let (input, name, _) = system.premise_variable(i).expect("a checked slot");
        let (what, variable) = (if input { "input" } else { "output" }, name.to_string());
        let (first, count) = slots[i];
        let idx = a.unsigned_abs() as usize;
        if a == 0 || idx > count {
            return Err(FuzzyError::RuleTermIndex {
                rule,
                what,
                variable,
                index: a,
                num_terms: count,
            });
        }
        let h0 = self.hedges.len() as u32;
        self.hedges.extend_from_slice(hedges);
        self.antecedents.push(Antecedent {
            mu: first + idx - 1,
            negate: a < 0,
            hedges: (h0, self.hedges.len() as u32),
        });
        Ok(())
    }
}

/// A general premise: its propositions as antecedents in postfix order, its operators as
/// steps, checked to leave exactly one degree within the fixed stack.
fn general(
    system: &FuzzySystem,
    slots: &[(usize, usize)],
    (rule_no, rule): (usize, &Rule),
    out: &mut Compiled,
) -> Result<(), FuzzyError> {
    let fail = |what: String| FuzzyError::RulePremise {
        rule: rule_no,
        what,
    };
    if rule.antecedents.iter().any(|&a| a != 0) || !rule.hedges.is_empty() {
        return Err(fail(
            "is given twice (as a tree and as term indices; one of them must be empty)".into(),
        ));
    }
    let mut depth = 0usize;
    for step in &rule.premise {
        match step {
            PremiseStep::Is {
                variable,
                term,
                hedges,
            } => {
                if *variable >= slots.len() {
                    return Err(fail(format!(
                        "reads variable slot {variable}, past the {} inputs and outputs",
                        slots.len()
                    )));
                }
                out.push(system, slots, (rule_no, *variable, *term), hedges)?;
                out.premise_ops.push(PremiseOp::Push);
                depth += 1;
                if depth > PREMISE_STACK {
                    return Err(fail(format!(
                        "keeps more than {PREMISE_STACK} degrees at once (nested too deep)"
                    )));
                }
            }
            PremiseStep::And | PremiseStep::Or => {
                if depth < 2 {
                    return Err(fail("has an operator without two operands".into()));
                }
                depth -= 1;
                out.premise_ops.push(if *step == PremiseStep::And {
                    PremiseOp::And
                } else {
                    PremiseOp::Or
                });
            }
        }
    }
    if depth != 1 {
        return Err(fail(format!(
            "leaves {depth} degrees where one is expected (an operator is missing)"
        )));
    }
    Ok(())
}

impl RuleIndex {
    /// Index AND rules by the pair of input-0 and input-1 terms when both are set and not
    /// negated (and the dense pair table stays small), else by the input-0 term.
    pub(super) fn new(system: &FuzzySystem, inputs: &[CompiledInput]) -> Self {
        let n0 = inputs[0].count;
        let n1 = inputs.get(1).map_or(0, |i| i.count);
        // A dense table of term pairs is only worth its memory next to the rules it indexes;
        // its size comes from the file, so it is checked, not trusted.
        let limit = system
            .rules
            .len()
            .saturating_mul(16)
            .clamp(4096, MAX_TABLE_ENTRIES);
        let pair_n1 = match n0.checked_mul(n1) {
            Some(cells) if cells <= limit => n1,
            _ => 0,
        };
        let mut by_term: Vec<Vec<usize>> = vec![Vec::new(); n0];
        let mut by_pair: Vec<Vec<usize>> = vec![Vec::new(); n0 * pair_n1];
        let mut always = Vec::new();
        for (r, rule) in system.rules.iter().enumerate() {
            // A hedged antecedent is indexed as its term only if no NOT is among its hedges
            // (every other hedge keeps 0 at 0).
            // (`any` is 1 where its term is 0: not indexed either.)
            let negated = |i: usize| {
                rule.hedges
                    .get(i)
                    .is_some_and(|h| h.contains(&Hedge::Not) || h.contains(&Hedge::Any))
            };
            let a = if negated(0) { 0 } else { rule.antecedents[0] };
            let b = rule.antecedents.get(1).copied().unwrap_or(0);
            let b = if negated(1) { 0 } else { b };
            match (
                rule.connection == Connection::And,
                a > 0,
                b > 0 && pair_n1 > 0,
            ) {
                (true, true, true) => by_pair[(a as usize - 1) * pair_n1 + b as usize - 1].push(r),
                (true, true, false) => by_term[a as usize - 1].push(r),
                _ => always.push(r),
            }
        }
        let flatten = |lists: &[Vec<usize>]| {
            let mut start = vec![0];
            let mut flat = Vec::with_capacity(system.rules.len());
            for list in lists {
                flat.extend_from_slice(list);
                start.push(flat.len());
            }
            (flat, start)
        };
        let (pivot, pivot_start) = flatten(&by_term);
        let (pairs, pairs_start) = flatten(&by_pair);
        RuleIndex {
            pivot,
            pivot_start,
            pairs,
            pairs_start,
            pair_n1,
            always,
        }
    }
}
