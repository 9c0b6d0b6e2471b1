//! Evaluation: fuzzify, fire, defuzzify; no allocation.

use crate::FuzzyError;
use crate::defuzz::{self, Strategy, chain_centroid, weighted};
use crate::options::{Evaluation, OutOfRange, VarSet};
use crate::system::{AggregationMethod, AndMethod, Defuzzifier, OrMethod, SystemType};

use super::compiled::{Antecedent, Compiled, OutputKind, PREMISE_STACK, PremiseOp};
use super::state::State;
use super::workspace::Workspace;

/// Rule bases up to this size are fired rule by rule: for so few rules, gathering the
/// candidates from the index (and sorting them) costs more than it skips.
const DIRECT_RULES: usize = 16;

impl Compiled {
    /// See [`crate::Engine::evaluate`].
    pub fn evaluate(
        &self,
        inputs: &[f64],
        outputs: &mut [f64],
        ws: &mut Workspace,
        state: Option<&mut State>,
    ) -> Result<Evaluation, FuzzyError> {
        let d = self;
        if inputs.len() != d.inputs.len() {
            return Err(FuzzyError::WrongLength {
                what: "inputs",
                expected: d.inputs.len(),
                found: inputs.len(),
            });
        }
        if outputs.len() != d.outputs.len() {
            return Err(FuzzyError::WrongLength {
                what: "outputs",
                expected: d.outputs.len(),
                found: outputs.len(),
            });
        }
        if ws.shape != d.shape {
            return Err(FuzzyError::WorkspaceMismatch);
        }
        if let Some(s) = &state {
            self.check_state(s)?;
        }
        let mut ev = Evaluation::default();
        self.fuzzify(inputs, ws, &mut ev)?;

        // Firing strengths, combining the inputs in order as evalfis does (rounding included).
        ws.fired.clear();
        if d.grid2 {
            ws.firing.fill(0.0);
            self.fire_grid2(ws);
        } else if let Some(chain) = &d.chain {
            self.fire_chained(chain, ws);
        } else {
            self.fire_candidates(ws);
        }
        if !self.general {
            self.activate(ws);
        }

        let mut state = state;
        match d.system_type {
            SystemType::Sugeno => self.sugeno(outputs, ws, &mut ev, &mut state),
            SystemType::Mamdani => {
                for k in 0..d.outputs.len() {
                    outputs[k] = match d.outputs[k].kind {
                        OutputKind::Weighted { .. } => self.weighted(k, ws, &mut ev),
                        _ => self.mamdani(k, ws, &mut ev),
                    };
                    if d.per_output {
                        self.finish(k, &mut outputs[k], &mut ev, state.as_deref_mut(), ws);
                    }
                }
            }
        }

        for (k, y) in outputs.iter().enumerate() {
            if !y.is_finite() {
                return Err(FuzzyError::NonFiniteOutput {
                    index: k,
                    name: d.system.outputs[k].name.clone(),
                    value: *y,
                });
            }
        }
        Ok(ev)
    }

    /// Apply the out-of-range policy to each input (into `ws.x`) and evaluate its terms
    /// (into `ws.mu`).
    fn fuzzify(
        &self,
        inputs: &[f64],
        ws: &mut Workspace,
        ev: &mut Evaluation,
    ) -> Result<(), FuzzyError> {
        let d = self;
        for (i, inp) in d.inputs.iter().enumerate() {
            let mut x = inputs[i];
            if !x.is_finite() {
                return Err(FuzzyError::NonFiniteInput { index: i, value: x });
            }
            if x < inp.lo || x > inp.hi {
                ev.out_of_range_inputs.insert(i);
                match d.options.out_of_range {
                    OutOfRange::Clamp => x = x.clamp(inp.lo, inp.hi),
                    OutOfRange::Unclamped => {}
                    OutOfRange::Error => {
                        return Err(FuzzyError::InputOutOfRange {
                            index: i,
                            name: d.system.inputs[i].name.clone(),
                            value: x,
                            min: inp.lo,
                            max: inp.hi,
                        });
                    }
                }
            }
            ws.x[i] = x;
            // Exact (a power of two, at most 1), so the terms see the same number rescaled.
            let x = x * inp.scale;
            let terms = inp.first..inp.first + inp.count;
            for ((mu, mf), &(lo, hi)) in ws.mu[terms.clone()]
                .iter_mut()
                .zip(&d.input_mfs[terms.clone()])
                .zip(&d.input_support[terms])
            {
                *mu = if x >= lo && x <= hi { mf.eval(x) } else { 0.0 };
            }
        }
        Ok(())
    }

    /// Firing strengths on the two-input grid (see `Compiled::grid2`): every rule is in the pair
    /// table, and only the pairs of active terms are visited.
    fn fire_grid2(&self, ws: &mut Workspace) {
        let d = self;
        let ix = &d.index;
        let (i0, i1) = (&d.inputs[0], &d.inputs[1]);
        let (mu0, mu1) = ws.mu.split_at(i1.first);
        let (mu0, mu1) = (&mu0[i0.first..i0.first + i0.count], &mu1[..i1.count]);
        for (t, &m0) in mu0.iter().enumerate().filter(|(_, m)| **m > 0.0) {
            for (u, &m1) in mu1.iter().enumerate().filter(|(_, m)| **m > 0.0) {
                let k = t * i1.count + u;
                let both = m0.min(m1);
                for &r in &ix.pairs[ix.pairs_start[k]..ix.pairs_start[k + 1]] {
                    let w = d.fires(d.rules[r].weight * both);
                    ws.firing[r] = w;
                    if w > 0.0 {
                        ws.fired.push(r);
                    }
                }
            }
        }
    }

    /// Firing strengths of the rules that may fire (those not ruled out by the index), taken
    /// in rule order when the order fixes the rounding of sums.
    fn fire_candidates(&self, ws: &mut Workspace) {
        let d = self;
        if d.rules.len() <= DIRECT_RULES {
            // Every rule in order, each firing strength written (no fill, no candidate list).
            for r in 0..d.rules.len() {
                let w = d.fires(d.rules[r].weight * self.strength(r, &ws.mu));
                ws.firing[r] = w;
                if w > 0.0 {
                    ws.fired.push(r);
                }
            }
            return;
        }
        ws.firing.fill(0.0);
        let ix = &d.index;
        ws.candidates.clear();
        ws.candidates.extend_from_slice(&ix.always);
        let inp0 = &d.inputs[0];
        let n1 = ix.pair_n1;
        for t in 0..inp0.count {
            if ws.mu[inp0.first + t] > 0.0 {
                ws.candidates
                    .extend_from_slice(&ix.pivot[ix.pivot_start[t]..ix.pivot_start[t + 1]]);
                if n1 > 0 {
                    let first1 = d.inputs[1].first;
                    for u in 0..n1 {
                        if ws.mu[first1 + u] > 0.0 {
                            let k = t * n1 + u;
                            ws.candidates.extend_from_slice(
                                &ix.pairs[ix.pairs_start[k]..ix.pairs_start[k + 1]],
                            );
                        }
                    }
                }
            }
        }
        if d.ordered {
            // Rule order fixes the rounding of sums. The candidates are distinct rule indices
            // (each rule is in exactly one list, each list taken at most once), so sorting
            // them gives the one increasing order; in place, O(n log n), no allocation.
            ws.candidates.sort_unstable();
        }
        for &r in &ws.candidates {
            let w = d.fires(d.rules[r].weight * self.strength(r, &ws.mu));
            ws.firing[r] = w;
            if w > 0.0 {
                ws.fired.push(r);
            }
        }
    }

    /// Rule `r`'s premise over the membership degrees `mu` (before its weight).
    #[inline(always)]
    pub(super) fn strength(&self, r: usize, mu: &[f64]) -> f64 {
        let d = self;
        let rule = &d.rules[r];
        if rule.program.1 > rule.program.0 {
            return self.general_strength(r, mu);
        }
        let antecedents = &d.antecedents[rule.start..rule.end];
        let value = |a: &Antecedent| d.degree(a, mu);
        let mut acc = value(&antecedents[0]);
        for a in &antecedents[1..] {
            let v = value(a);
            acc = if rule.or {
                match d.methods.or {
                    OrMethod::Max => acc.max(v),
                    OrMethod::ProbOr => acc + v - acc * v,
                    or => or.s_norm().apply(acc, v),
                }
            } else {
                match d.methods.and {
                    AndMethod::Min => acc.min(v),
                    AndMethod::Prod => acc * v,
                    and => and.t_norm().apply(acc, v),
                }
            };
            if acc == 0.0 && !rule.or {
                break; // T(0, v) = 0 for every T-norm: the rest cannot change it
            }
        }
        acc
    }

    /// Rule `r`'s general premise (see [`crate::Rule::premise`]), its steps in postfix order
    /// on a fixed stack (its depth was checked when the engine was built).
    #[inline(never)]
    fn general_strength(&self, r: usize, mu: &[f64]) -> f64 {
        let d = self;
        let rule = &d.rules[r];
        let mut stack = [0.0; PREMISE_STACK];
        let (mut top, mut next) = (0, rule.start);
        for op in &d.premise_ops[rule.program.0 as usize..rule.program.1 as usize] {
            match op {
                PremiseOp::Push => {
                    stack[top] = d.degree(&d.antecedents[next], mu);
                    top += 1;
                    next += 1;
                }
                PremiseOp::And | PremiseOp::Or => {
                    top -= 1;
                    let (a, b) = (stack[top - 1], stack[top]);
                    stack[top - 1] = if *op == PremiseOp::And {
                        d.methods.and.t_norm().apply(a, b)
                    } else {
                        d.methods.or.s_norm().apply(a, b)
                    };
                }
            }
        }
        stack[0]
    }

    /// The degree of one antecedent: its term's membership, negated, then hedged.
    #[inline(always)]
    fn degree(&self, a: &Antecedent, mu: &[f64]) -> f64 {
        let m = mu[a.mu];
        let mut m = if a.negate { 1.0 - m } else { m };
        if a.hedges.1 > a.hedges.0 {
            for h in &self.hedges[a.hedges.0 as usize..a.hedges.1 as usize] {
                m = h.apply(m);
            }
        }
        m
    }

    /// The strength `w` if the rule fires with it, else 0 (see
    /// [`crate::EngineOptions::firing_threshold`]).
    #[inline]
    pub(super) fn fires(&self, w: f64) -> f64 {
        if w >= self.least_firing { w } else { 0.0 }
    }

    fn sugeno(
        &self,
        outputs: &mut [f64],
        ws: &mut Workspace,
        ev: &mut Evaluation,
        state: &mut Option<&mut State>,
    ) {
        let d = self;
        let total_w: f64 = ws.fired.iter().map(|&r| ws.firing[r]).sum();
        if total_w == 0.0 {
            ev.no_rule_fired = VarSet::first_n(d.outputs.len());
            for (k, (y, o)) in outputs.iter_mut().zip(&d.outputs).enumerate() {
                *y = o.default;
                if d.per_output {
                    self.finish(k, y, ev, state.as_deref_mut(), ws);
                }
            }
            return;
        }
        for (k, o) in d.outputs.iter().enumerate() {
            let (terms, cons, hedges) = match &o.kind {
                OutputKind::Sugeno {
                    terms,
                    cons,
                    hedges,
                } => (terms, cons, hedges),
                OutputKind::Weighted { .. } => {
                    outputs[k] = self.weighted(k, ws, ev);
                    if d.per_output {
                        self.finish(k, &mut outputs[k], ev, state.as_deref_mut(), ws);
                    }
                    continue;
                }
                OutputKind::Mamdani { .. } => unreachable!("Sugeno system with Mamdani output"),
            };
            outputs[k] = if !hedges.is_empty() {
                self.sugeno_hedged(k, ws, ev)
            } else {
                let num = weighted::sum(&ws.fired, &ws.firing, cons, terms, &ws.x);
                match o.defuzz {
                    Defuzzifier::WeightedSum => num,
                    _ => num / total_w,
                }
            };
            if d.per_output {
                self.finish(k, &mut outputs[k], ev, state.as_deref_mut(), ws);
            }
        }
    }

    /// Output `k` of a Sugeno system whose conclusions hedge the firing strengths: each rule
    /// weighs in with its hedged strength, in the numerator and the denominator (fuzzylite's
    /// weighted average of its activated terms).
    fn sugeno_hedged(&self, k: usize, ws: &Workspace, ev: &mut Evaluation) -> f64 {
        let d = self;
        let o = &d.outputs[k];
        let OutputKind::Sugeno {
            terms,
            cons,
            hedges,
        } = &o.kind
        else {
            unreachable!("Sugeno system with Mamdani output")
        };
        let (mut num, mut den) = (0.0, 0.0);
        for &r in &ws.fired {
            let w = hedges.apply(r, ws.firing[r]);
            den += w;
            if cons[r] != 0 {
                num += w * terms[cons[r] - 1].eval(&ws.x);
            }
        }
        match o.defuzz {
            Defuzzifier::WeightedSum => num,
            _ if den == 0.0 => {
                ev.empty_output_set.insert(k);
                o.default
            }
            _ => num / den,
        }
    }

    fn mamdani(&self, k: usize, ws: &mut Workspace, ev: &mut Evaluation) -> f64 {
        let d = self;
        let o = &d.outputs[k];
        let OutputKind::Mamdani {
            terms,
            by_rule,
            strategy,
            hedges,
            ..
        } = &o.kind
        else {
            unreachable!("Mamdani system with Sugeno output")
        };
        ws.out.contrib.clear();
        if d.methods.agg == AggregationMethod::Max {
            // max_j imp(w_j, mu) = imp(max_j w_j, mu): one level per term (exact, since both
            // implications are monotone in w and rounding is monotone).
            let levels = &mut ws.out.levels[..terms.len()];
            levels.fill(0.0);
            let mut any = false;
            if hedges.is_empty() {
                for &r in &ws.fired {
                    let p = by_rule[r];
                    if p > 0 && ws.firing[r] > levels[p - 1] {
                        levels[p - 1] = ws.firing[r];
                        any = true;
                    }
                }
            } else {
                for &r in &ws.fired {
                    let p = by_rule[r];
                    let w = hedges.apply(r, ws.firing[r]);
                    if p > 0 && w > levels[p - 1] {
                        levels[p - 1] = w;
                        any = true;
                    }
                }
            }
            if let Strategy::Chain { traps, order } = strategy {
                // The chain centroid reads the levels directly; no contribution list needed.
                if !any {
                    ev.no_rule_fired.insert(k);
                    return o.default;
                }
                return match chain_centroid(traps, order, levels) {
                    Some(y) => y.clamp(o.lo, o.hi) * o.unscale,
                    None => {
                        ev.empty_output_set.insert(k);
                        o.default
                    }
                };
            }
            for (p, &w) in levels.iter().enumerate() {
                if w > 0.0 {
                    ws.out.contrib.push((w, p));
                }
            }
        } else {
            for &r in &ws.fired {
                let p = by_rule[r];
                let w = hedges.apply(r, ws.firing[r]);
                if p > 0 && w > 0.0 {
                    ws.out.contrib.push((w, p - 1));
                }
            }
        }
        if ws.out.contrib.is_empty() {
            ev.no_rule_fired.insert(k);
            return o.default;
        }
        let ctx = defuzz::OutputContext {
            terms,
            lo: o.lo,
            hi: o.hi,
            imp: d.methods.imp,
            agg: d.methods.agg,
            defuzz: o.defuzz,
            maxima: d.options.maxima,
            gl: &d.gl,
        };
        match strategy.defuzzify(&ctx, &mut ws.out) {
            // Back from the rescaled axis: exact, and inside the range as y was in [lo, hi].
            Some(y) => y * o.unscale,
            None => {
                ev.empty_output_set.insert(k);
                o.default
            }
        }
    }

    /// The aggregated output set of output `k` at `y`, for the firing strengths of the last
    /// [`crate::Engine::evaluate`] call on `ws` (used for plots and tests). Allocation-free.
    pub fn aggregate_at(&self, k: usize, y: f64, ws: &Workspace) -> f64 {
        let d = self;
        let o = &d.outputs[k];
        let OutputKind::Mamdani {
            terms,
            cons,
            hedges,
            ..
        } = &o.kind
        else {
            return 0.0;
        };
        let y = (y * o.scale).clamp(f64::MIN, f64::MAX);
        let mut acc = 0.0;
        for &(r, p) in cons {
            let w = if ws.firing[r] > 0.0 {
                hedges.apply(r, ws.firing[r])
            } else {
                0.0
            };
            if w <= 0.0 {
                continue;
            }
            let v = defuzz::implication(d.methods.imp, w, terms[p].eval(y));
            acc = defuzz::aggregate(d.methods.agg, acc, v);
        }
        acc
    }
}
