//! Chained systems, fuzzylite's way: a rule's premise may read an output (`if Power is LOW
//! then InversePower is HIGH`).
//!
//! fuzzylite 6 (`Engine::process`) clears every output's fuzzy set, then activates the rule
//! blocks in order, and in each block the rules in order; each rule that fires adds its
//! consequents (term, firing strength) to their outputs at once. Only after all rules have
//! fired are the outputs defuzzified. A premise `Power is LOW` is therefore not a membership
//! degree of Power's crisp value: it is the activation degree of the term LOW in Power's fuzzy
//! set *so far* — the output's aggregation S-norm (a sum when it has none) over the firing
//! strengths of the rules **before this one** that concluded `Power is LOW`, 0 if there are
//! none. Nothing is carried from one evaluation to the next.
//!
//! The engine keeps those degrees in the membership buffer after the input terms, one slot
//! per output term, zeroed at the start of each evaluation and raised as each rule fires, so
//! a chained premise reads its degree like any input term.

use crate::defuzz::aggregate;
use crate::system::{AggregationMethod, FuzzySystem, SystemType};

use super::compiled::{Chain, Compiled};
use super::workspace::Workspace;

impl Chain {
    /// `None` unless some rule reads an output (a premise variable past the inputs).
    pub(super) fn new(system: &FuzzySystem, base: usize, agg: AggregationMethod) -> Option<Chain> {
        let n_in = system.inputs.len();
        if !system
            .rules
            .iter()
            .any(|r| r.premise_variables().any(|i| i >= n_in))
        {
            return None;
        }
        let mut first = Vec::with_capacity(system.outputs.len());
        let mut slots = 0;
        for v in &system.outputs {
            first.push(base + slots);
            slots += v.terms.len();
        }
        let mut targets = Vec::new();
        let mut start = vec![0];
        for rule in &system.rules {
            // A negated consequent (MATLAB's complement, which FLL and FCL cannot write) is
            // another set than the term: it raises no term's degree.
            for (k, &c) in rule.consequents.iter().enumerate() {
                if c > 0 {
                    targets.push((first[k] + c as usize - 1, k));
                }
            }
            start.push(targets.len());
        }
        let agg = match system.system_type {
            SystemType::Mamdani => agg,
            SystemType::Sugeno => AggregationMethod::Sum,
        };
        Some(Chain {
            base,
            slots,
            targets,
            start,
            agg,
        })
    }
}

impl Compiled {
    /// Firing strengths of every rule in order, each chained premise reading the degrees the
    /// rules before it gave the output's terms.
    pub(super) fn fire_chained(&self, chain: &Chain, ws: &mut Workspace) {
        ws.mu[chain.base..chain.base + chain.slots].fill(0.0);
        for r in 0..self.rules.len() {
            let w = self.fires(self.rules[r].weight * self.strength(r, &ws.mu));
            ws.firing[r] = w;
            if w > 0.0 {
                ws.fired.push(r);
                for &(s, k) in &chain.targets[chain.start[r]..chain.start[r + 1]] {
                    // What the rule gives the term: its strength through the conclusion's
                    // hedges (`then y is very A` adds very(w)), as fuzzylite's consequent does.
                    let w = self.outputs[k]
                        .consequent_hedges()
                        .map_or(w, |h| h.apply(r, w));
                    ws.mu[s] = aggregate(chain.agg, ws.mu[s], w);
                }
            }
        }
    }
}
