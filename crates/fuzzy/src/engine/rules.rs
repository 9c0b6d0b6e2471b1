//! Stages 3 and 4 of `Engine::new`: the rules' antecedents, and the index that skips rules
//! with a zero premise.

use crate::FuzzyError;
use crate::options::MAX_TABLE_ENTRIES;
use crate::system::{Connection, FuzzySystem, Hedge, Place};

use super::compiled::{Antecedent, CompiledInput, CompiledRule, RuleIndex};

/// The compiled rules, their antecedents, and the antecedents' hedges.
type Compiled = (Vec<CompiledRule>, Vec<Antecedent>, Vec<Hedge>);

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
    let mut rules = Vec::with_capacity(system.rules.len());
    let mut antecedents = Vec::new();
    let mut hedges = Vec::new();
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
        let start = antecedents.len();
        for (i, &a) in rule.antecedents.iter().enumerate() {
            if a == 0 {
                // Don't care: the identity of AND (1) and of OR (0), so it can be left out.
                continue;
            }
            let (first, count) = slots[i];
            let idx = a.unsigned_abs() as usize;
            if idx > count {
                let (what, variable) = match system.inputs.get(i) {
                    Some(v) => ("input", v.name.clone()),
                    None => ("output", system.outputs[i - n_in].name.clone()),
                };
                return Err(at(FuzzyError::RuleTermIndex {
                    rule: rule_no,
                    what,
                    variable,
                    index: a,
                    num_terms: count,
                }));
            }
            let h0 = hedges.len() as u32;
            hedges.extend(rule.hedges.get(i).into_iter().flatten());
            antecedents.push(Antecedent {
                mu: first + idx - 1,
                negate: a < 0,
                hedges: (h0, hedges.len() as u32),
            });
        }
        if antecedents.len() == start {
            return Err(at(FuzzyError::RuleWithoutPremise { rule: rule_no }));
        }
        rules.push(CompiledRule {
            start,
            end: antecedents.len(),
            weight: rule.weight,
            or: rule.connection == Connection::Or,
        });
    }
    Ok((rules, antecedents, hedges))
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
