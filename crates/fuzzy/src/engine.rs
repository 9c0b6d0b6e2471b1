//! The engine: a validated, compiled `FuzzySystem`, evaluated without allocation.

use std::sync::Arc;

use crate::FuzzyError;
use crate::defuzz::{self, Line, Strategy};
use crate::mf::{MembershipFunction, SugenoOutput};
use crate::options::{EngineOptions, Evaluation, OutOfRange, Resolution, VarSet};
use crate::quad::GaussLegendre;
use crate::system::{
    AggregationMethod, AndMethod, Connection, Defuzzifier, FuzzySystem, ImplicationMethod,
    OrMethod, SystemType,
};

/// Most inputs, and most outputs, a system may have (the [`VarSet`] reports are 64-bit masks).
pub const MAX_VARIABLES: usize = 64;

#[derive(Debug)]
struct InputC {
    lo: f64,
    hi: f64,
    first: usize,
    count: usize,
}

#[derive(Debug)]
struct RuleC {
    start: usize,
    end: usize,
    weight: f64,
    or: bool,
}

#[derive(Debug, Clone, Copy)]
struct Ante {
    mu: usize,
    negate: bool,
}

/// An output term as it enters implication: a membership function, possibly complemented
/// (a negated consequent uses `1 - mu` over the whole range, as MATLAB does).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Pseudo {
    pub mf: MembershipFunction,
    pub negate: bool,
}

impl Pseudo {
    #[inline]
    pub fn eval(&self, y: f64) -> f64 {
        let v = self.mf.eval(y);
        if self.negate { 1.0 - v } else { v }
    }
}

#[derive(Debug)]
enum OutKind {
    Mamdani {
        pseudo: Vec<Pseudo>,
        /// (rule, pseudo-term) for every rule with a non-zero consequent here, in rule order.
        cons: Vec<(usize, usize)>,
        /// Per rule: pseudo-term + 1, or 0 when the rule has no consequent here.
        by_rule: Vec<usize>,
        strategy: Strategy,
    },
    Sugeno {
        terms: Vec<SugenoOutput>,
        /// Per rule: 0 = no consequent (rule output taken as 0, as MATLAB does), else term + 1.
        cons: Vec<usize>,
    },
}

#[derive(Debug)]
struct OutputC {
    lo: f64,
    hi: f64,
    default: f64,
    kind: OutKind,
}

/// Buffer sizes a workspace must have for a given engine.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub(crate) struct Shape {
    pub inputs: usize,
    pub mu: usize,
    pub rules: usize,
    pub pseudo: usize,
    pub contrib: usize,
    pub samples: usize,
    pub splits: usize,
    pub quad: bool,
}

#[derive(Debug)]
struct Data {
    system: FuzzySystem,
    options: EngineOptions,
    system_type: SystemType,
    and_m: AndMethod,
    or_m: OrMethod,
    imp: ImplicationMethod,
    agg: AggregationMethod,
    defuzz: Defuzzifier,
    inputs: Vec<InputC>,
    input_mfs: Vec<MembershipFunction>,
    /// Per input term: where it can be non-zero (an infinite interval when it can be anywhere).
    input_support: Vec<(f64, f64)>,
    rules: Vec<RuleC>,
    antes: Vec<Ante>,
    /// Rules that can only fire when input 0's term t is active: AND rules whose first
    /// antecedent is term t of input 0 (not negated); `pivot[pivot_start[t]..pivot_start[t + 1]]`.
    pivot: Vec<usize>,
    pivot_start: Vec<usize>,
    /// AND rules whose first two antecedents are terms t of input 0 and u of input 1 (neither
    /// negated): `pairs[pairs_start[t·n1 + u]..pairs_start[t·n1 + u + 1]]`.
    pairs: Vec<usize>,
    pairs_start: Vec<usize>,
    /// The other rules, evaluated every time.
    always: Vec<usize>,
    /// Whether fired rules must be taken in rule order (sum and probor aggregation, Sugeno).
    ordered: bool,
    /// The common two-input grid: a Mamdani system with min AND whose every rule ANDs a term of
    /// input 0 with a term of input 1 (neither negated), every output a chain (see
    /// `Strategy::Chain`). Firing then needs no antecedent loop and no candidate list.
    grid2: bool,
    outputs: Vec<OutputC>,
    gl: GaussLegendre,
    shape: Shape,
}

/// A fuzzy inference system compiled for evaluation: immutable, cheap to clone (shared),
/// `Send + Sync`. Build once with [`Engine::new`], then call [`Engine::evaluate`] with a
/// [`Workspace`] per thread.
#[derive(Debug, Clone)]
pub struct Engine {
    data: Arc<Data>,
}

/// Scratch buffers for [`Engine::evaluate`], allocated once by [`Engine::workspace`].
#[derive(Debug, Clone)]
pub struct Workspace {
    shape: Shape,
    pub(crate) x: Vec<f64>,
    pub(crate) mu: Vec<f64>,
    pub(crate) firing: Vec<f64>,
    /// Rules with a positive firing strength, in rule order.
    pub(crate) fired: Vec<usize>,
    /// Rules that may fire this time, in rule order.
    candidates: Vec<usize>,
    pub(crate) levels: Vec<f64>,
    pub(crate) contrib: Vec<(f64, usize)>,
    pub(crate) agg: Vec<f64>,
    pub(crate) splits: Vec<f64>,
    pub(crate) lines: Vec<Line>,
    pub(crate) quad: defuzz::QuadBuffers,
}

fn check_name(what: &'static str, name: &str) -> Result<(), FuzzyError> {
    let bad = name.is_empty()
        || name.contains('\n')
        || name.contains('\r')
        || (name.contains('\'') && name.contains('"'));
    if bad {
        return Err(FuzzyError::InvalidName {
            what,
            name: name.to_string(),
        });
    }
    Ok(())
}

fn check_range(name: &str, range: [f64; 2]) -> Result<(), FuzzyError> {
    let [min, max] = range;
    if !(min.is_finite() && max.is_finite() && min < max) {
        return Err(FuzzyError::InvalidRange {
            variable: name.to_string(),
            min,
            max,
        });
    }
    Ok(())
}

fn method<T: std::str::FromStr<Err = FuzzyError>>(s: &str) -> Result<T, FuzzyError> {
    s.parse::<T>()
}

impl Engine {
    /// Validate `system` and compile it. Checks variable counts, names, ranges, membership
    /// function types, parameter counts and constraints, rule arity, term indices, weights,
    /// method names and their fit with the system type, and the options.
    pub fn new(system: &FuzzySystem, options: EngineOptions) -> Result<Engine, FuzzyError> {
        let n_in = system.inputs.len();
        let n_out = system.outputs.len();
        for (what, count) in [("inputs", n_in), ("outputs", n_out)] {
            if count == 0 || count > MAX_VARIABLES {
                return Err(FuzzyError::VariableCount {
                    what,
                    count,
                    max: MAX_VARIABLES,
                });
            }
        }
        for (i, v) in system.inputs.iter().enumerate() {
            check_name("input", &v.name)?;
            check_range(&v.name, v.range)?;
            if system.inputs[..i].iter().any(|w| w.name == v.name) {
                return Err(FuzzyError::DuplicateName {
                    what: "input",
                    name: v.name.clone(),
                });
            }
            for t in &v.terms {
                check_name("term", &t.name)?;
            }
        }
        for (i, v) in system.outputs.iter().enumerate() {
            check_name("output", &v.name)?;
            check_range(&v.name, v.range)?;
            if system.outputs[..i].iter().any(|w| w.name == v.name) {
                return Err(FuzzyError::DuplicateName {
                    what: "output",
                    name: v.name.clone(),
                });
            }
            for t in &v.terms {
                check_name("term", &t.name)?;
            }
        }
        check_name("system", &system.name)?;

        let and_m: AndMethod = method(&system.and_method)?;
        let or_m: OrMethod = method(&system.or_method)?;
        let imp: ImplicationMethod = method(&system.implication_method)?;
        let agg: AggregationMethod = method(&system.aggregation_method)?;
        let defuzz: Defuzzifier = method(&system.defuzz_method)?;
        let sugeno_defuzz = matches!(
            defuzz,
            Defuzzifier::WeightedAverage | Defuzzifier::WeightedSum
        );
        match (system.system_type, sugeno_defuzz) {
            (SystemType::Mamdani, true) => {
                return Err(FuzzyError::UnknownMethod {
                    kind: Defuzzifier::KIND,
                    name: system.defuzz_method.clone(),
                    expected: "centroid, bisector, mom, som, lom (for a Mamdani system)",
                });
            }
            (SystemType::Sugeno, false) => {
                return Err(FuzzyError::UnknownMethod {
                    kind: Defuzzifier::KIND,
                    name: system.defuzz_method.clone(),
                    expected: "wtaver, wtsum (for a Sugeno system)",
                });
            }
            _ => {}
        }

        // Options.
        match options.resolution {
            Resolution::Matlab(n) if !(2..=crate::options::MAX_SAMPLES).contains(&n) => {
                return Err(FuzzyError::InvalidOption {
                    message: format!("matlab:{n} needs 2 <= N <= {}", crate::options::MAX_SAMPLES),
                });
            }
            Resolution::Midpoint(n) if !(1..=crate::options::MAX_SAMPLES).contains(&n) => {
                return Err(FuzzyError::InvalidOption {
                    message: format!(
                        "midpoint:{n} needs 1 <= N <= {}",
                        crate::options::MAX_SAMPLES
                    ),
                });
            }
            _ => {}
        }
        if options.output_defaults.len() > n_out {
            return Err(FuzzyError::InvalidOption {
                message: format!(
                    "{} output defaults given for {n_out} outputs",
                    options.output_defaults.len()
                ),
            });
        }
        if let Some((k, v)) = options
            .output_defaults
            .iter()
            .enumerate()
            .find_map(|(k, d)| d.filter(|v| !v.is_finite()).map(|v| (k, v)))
        {
            return Err(FuzzyError::InvalidOption {
                message: format!("default of output {k} is {v}, expected a finite number"),
            });
        }

        // Inputs.
        let mut inputs = Vec::with_capacity(n_in);
        let mut input_mfs = Vec::new();
        for v in &system.inputs {
            let first = input_mfs.len();
            for t in &v.terms {
                input_mfs.push(MembershipFunction::from_matlab(
                    &t.mf_type, &t.params, &v.name, &t.name,
                )?);
            }
            inputs.push(InputC {
                lo: v.range[0],
                hi: v.range[1],
                first,
                count: v.terms.len(),
            });
        }

        // Rules: antecedents.
        let mut rules = Vec::with_capacity(system.rules.len());
        let mut antes = Vec::new();
        for (r, rule) in system.rules.iter().enumerate() {
            let rule_no = r + 1;
            if rule.antecedents.len() != n_in {
                return Err(FuzzyError::RuleArity {
                    rule: rule_no,
                    what: "input",
                    expected: n_in,
                    found: rule.antecedents.len(),
                });
            }
            if rule.consequents.len() != n_out {
                return Err(FuzzyError::RuleArity {
                    rule: rule_no,
                    what: "output",
                    expected: n_out,
                    found: rule.consequents.len(),
                });
            }
            if !(rule.weight.is_finite() && (0.0..=1.0).contains(&rule.weight)) {
                return Err(FuzzyError::RuleWeight {
                    rule: rule_no,
                    weight: rule.weight,
                });
            }
            let start = antes.len();
            for (i, &a) in rule.antecedents.iter().enumerate() {
                if a == 0 {
                    // Don't care: the identity of AND (1) and of OR (0), so it can be left out.
                    continue;
                }
                let inp = &inputs[i];
                let idx = a.unsigned_abs() as usize;
                if idx > inp.count {
                    return Err(FuzzyError::RuleTermIndex {
                        rule: rule_no,
                        what: "input",
                        variable: system.inputs[i].name.clone(),
                        index: a,
                        num_terms: inp.count,
                    });
                }
                antes.push(Ante {
                    mu: inp.first + idx - 1,
                    negate: a < 0,
                });
            }
            if antes.len() == start {
                return Err(FuzzyError::RuleWithoutPremise { rule: rule_no });
            }
            rules.push(RuleC {
                start,
                end: antes.len(),
                weight: rule.weight,
                or: rule.connection == Connection::Or,
            });
        }

        // Index AND rules by the terms of their first antecedents, so that rules with a zero
        // premise (most of a grid rule base) are skipped without being looked at: by the pair of
        // input-0 and input-1 terms when both are set and not negated, else by the input-0 term.
        let n0 = inputs[0].count;
        let n1 = inputs.get(1).map_or(0, |i| i.count);
        let mut by_term: Vec<Vec<usize>> = vec![Vec::new(); n0];
        let mut by_pair: Vec<Vec<usize>> = vec![Vec::new(); n0 * n1];
        let mut always = Vec::new();
        for (r, rule) in system.rules.iter().enumerate() {
            let a = rule.antecedents[0];
            let b = rule.antecedents.get(1).copied().unwrap_or(0);
            match (rule.connection == Connection::And, a > 0, b > 0) {
                (true, true, true) => by_pair[(a as usize - 1) * n1 + b as usize - 1].push(r),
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
        // Only sum and probor aggregation and Sugeno sums depend on the order rules are taken in.
        let ordered = system.system_type == SystemType::Sugeno || agg != AggregationMethod::Max;

        // Outputs.
        let gl = GaussLegendre::new(defuzz::GL_POINTS);
        let mut shape = Shape {
            inputs: n_in,
            mu: input_mfs.len(),
            rules: system.rules.len(),
            ..Shape::default()
        };
        let mut outputs = Vec::with_capacity(n_out);
        for (k, v) in system.outputs.iter().enumerate() {
            let (lo, hi) = (v.range[0], v.range[1]);
            let default = options
                .output_defaults
                .get(k)
                .copied()
                .flatten()
                .unwrap_or((lo + hi) / 2.0);
            let check_index = |r: usize, c: i32| -> Result<usize, FuzzyError> {
                let idx = c.unsigned_abs() as usize;
                if idx > v.terms.len() {
                    return Err(FuzzyError::RuleTermIndex {
                        rule: r + 1,
                        what: "output",
                        variable: v.name.clone(),
                        index: c,
                        num_terms: v.terms.len(),
                    });
                }
                Ok(idx)
            };
            let kind = match system.system_type {
                SystemType::Sugeno => {
                    let terms = v
                        .terms
                        .iter()
                        .map(|t| {
                            SugenoOutput::from_matlab(&t.mf_type, &t.params, n_in, &v.name, &t.name)
                        })
                        .collect::<Result<Vec<_>, _>>()?;
                    let mut cons = Vec::with_capacity(system.rules.len());
                    for (r, rule) in system.rules.iter().enumerate() {
                        let c = rule.consequents[k];
                        if c < 0 {
                            return Err(FuzzyError::NegatedSugenoConsequent {
                                rule: r + 1,
                                output: v.name.clone(),
                            });
                        }
                        cons.push(check_index(r, c)?);
                    }
                    OutKind::Sugeno { terms, cons }
                }
                SystemType::Mamdani => {
                    let mfs = v
                        .terms
                        .iter()
                        .map(|t| {
                            MembershipFunction::from_matlab(&t.mf_type, &t.params, &v.name, &t.name)
                        })
                        .collect::<Result<Vec<_>, _>>()?;
                    // One pseudo-term per (term, negated?) pair that some rule uses.
                    let mut slot: Vec<Option<usize>> = vec![None; 2 * mfs.len()];
                    let mut pseudo = Vec::new();
                    let mut cons = Vec::new();
                    let mut by_rule = vec![0; system.rules.len()];
                    for (r, rule) in system.rules.iter().enumerate() {
                        let c = rule.consequents[k];
                        if c == 0 {
                            continue;
                        }
                        let idx = check_index(r, c)? - 1;
                        let key = 2 * idx + usize::from(c < 0);
                        let p = *slot[key].get_or_insert_with(|| {
                            pseudo.push(Pseudo {
                                mf: mfs[idx],
                                negate: c < 0,
                            });
                            pseudo.len() - 1
                        });
                        cons.push((r, p));
                        by_rule[r] = p + 1;
                    }
                    let strategy =
                        Strategy::build(&pseudo, lo, hi, options.resolution, (imp, agg, defuzz));
                    let contrib = if agg == AggregationMethod::Max {
                        pseudo.len()
                    } else {
                        cons.len()
                    };
                    shape.pseudo = shape.pseudo.max(pseudo.len());
                    shape.contrib = shape.contrib.max(contrib);
                    shape.samples = shape.samples.max(strategy.samples());
                    shape.splits = shape.splits.max(strategy.splits(contrib));
                    shape.quad |= strategy.is_quadrature();
                    OutKind::Mamdani {
                        pseudo,
                        cons,
                        by_rule,
                        strategy,
                    }
                }
            };
            outputs.push(OutputC {
                lo,
                hi,
                default,
                kind,
            });
        }

        let grid2 = system.system_type == SystemType::Mamdani
            && n_in == 2
            && and_m == AndMethod::Min
            && pairs.len() == system.rules.len()
            && outputs.iter().all(|o: &OutputC| {
                matches!(
                    &o.kind,
                    OutKind::Mamdani {
                        strategy: Strategy::Chain { .. },
                        ..
                    }
                )
            });
        Ok(Engine {
            data: Arc::new(Data {
                system: system.clone(),
                options,
                system_type: system.system_type,
                and_m,
                or_m,
                imp,
                agg,
                defuzz,
                inputs,
                input_support: input_mfs
                    .iter()
                    .map(|m| {
                        m.zero_outside()
                            .unwrap_or((f64::NEG_INFINITY, f64::INFINITY))
                    })
                    .collect(),
                input_mfs,
                rules,
                antes,
                pivot,
                pivot_start,
                pairs,
                pairs_start,
                always,
                ordered,
                grid2,
                outputs,
                gl,
                shape,
            }),
        })
    }

    /// The system this engine was built from.
    pub fn system(&self) -> &FuzzySystem {
        &self.data.system
    }

    /// The options this engine was built with.
    pub fn options(&self) -> &EngineOptions {
        &self.data.options
    }

    pub fn num_inputs(&self) -> usize {
        self.data.inputs.len()
    }

    pub fn num_outputs(&self) -> usize {
        self.data.outputs.len()
    }

    /// Range of input `i`.
    pub fn input_range(&self, i: usize) -> [f64; 2] {
        self.data.system.inputs[i].range
    }

    /// Range of output `k`.
    pub fn output_range(&self, k: usize) -> [f64; 2] {
        self.data.system.outputs[k].range
    }

    /// Value output `k` takes when it falls back (no rule fired, or empty output set).
    pub fn output_default(&self, k: usize) -> f64 {
        self.data.outputs[k].default
    }

    /// Scratch buffers sized for this engine (and for its clones).
    pub fn workspace(&self) -> Workspace {
        let s = self.data.shape;
        Workspace {
            shape: s,
            x: vec![0.0; s.inputs],
            mu: vec![0.0; s.mu],
            firing: vec![0.0; s.rules],
            fired: Vec::with_capacity(s.rules),
            candidates: Vec::with_capacity(s.rules),
            levels: vec![0.0; s.pseudo],
            contrib: Vec::with_capacity(s.contrib),
            agg: vec![0.0; s.samples],
            splits: Vec::with_capacity(s.splits),
            lines: Vec::with_capacity(s.contrib),
            quad: defuzz::QuadBuffers::new(s.quad, s.splits),
        }
    }

    /// Evaluate the system at `inputs` (one value per input, in order) into `outputs` (one per
    /// output). Never allocates; never returns NaN: out-of-range inputs follow the
    /// [`OutOfRange`] policy, outputs with nothing to defuzzify take their default, and both
    /// are reported in the returned [`Evaluation`].
    pub fn evaluate(
        &self,
        inputs: &[f64],
        outputs: &mut [f64],
        ws: &mut Workspace,
    ) -> Result<Evaluation, FuzzyError> {
        let d = &*self.data;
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
        let mut ev = Evaluation::default();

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
            let terms = inp.first..inp.first + inp.count;
            for ((mu, mf), &(lo, hi)) in ws.mu[terms.clone()]
                .iter_mut()
                .zip(&d.input_mfs[terms.clone()])
                .zip(&d.input_support[terms])
            {
                *mu = if x >= lo && x <= hi { mf.eval(x) } else { 0.0 };
            }
        }

        // Firing strengths, combining the inputs in order as evalfis does (rounding included).
        ws.fired.clear();
        ws.firing.fill(0.0);
        if d.grid2 {
            let (i0, i1) = (&d.inputs[0], &d.inputs[1]);
            let (mu0, mu1) = ws.mu.split_at(i1.first);
            let (mu0, mu1) = (&mu0[i0.first..i0.first + i0.count], &mu1[..i1.count]);
            for (t, &m0) in mu0.iter().enumerate().filter(|(_, m)| **m > 0.0) {
                for (u, &m1) in mu1.iter().enumerate().filter(|(_, m)| **m > 0.0) {
                    let k = t * i1.count + u;
                    let both = m0.min(m1);
                    for &r in &d.pairs[d.pairs_start[k]..d.pairs_start[k + 1]] {
                        let w = d.rules[r].weight * both;
                        ws.firing[r] = w;
                        if w > 0.0 {
                            ws.fired.push(r);
                        }
                    }
                }
            }
            for (k, y) in outputs.iter_mut().enumerate() {
                *y = self.mamdani(k, ws, &mut ev);
            }
            return Ok(ev);
        }
        ws.candidates.clear();
        ws.candidates.extend_from_slice(&d.always);
        let inp0 = &d.inputs[0];
        let n1 = d.inputs.get(1).map_or(0, |i| i.count);
        for t in 0..inp0.count {
            if ws.mu[inp0.first + t] > 0.0 {
                ws.candidates
                    .extend_from_slice(&d.pivot[d.pivot_start[t]..d.pivot_start[t + 1]]);
                if n1 > 0 {
                    let first1 = d.inputs[1].first;
                    for u in 0..n1 {
                        if ws.mu[first1 + u] > 0.0 {
                            let k = t * n1 + u;
                            ws.candidates.extend_from_slice(
                                &d.pairs[d.pairs_start[k]..d.pairs_start[k + 1]],
                            );
                        }
                    }
                }
            }
        }
        if d.ordered {
            // Keep rule order (it fixes the rounding of sums); usually nearly sorted.
            for a in 1..ws.candidates.len() {
                let mut b = a;
                while b > 0 && ws.candidates[b - 1] > ws.candidates[b] {
                    ws.candidates.swap(b - 1, b);
                    b -= 1;
                }
            }
        }
        for &r in &ws.candidates {
            let rule = &d.rules[r];
            let antes = &d.antes[rule.start..rule.end];
            let value = |a: &Ante| {
                let m = ws.mu[a.mu];
                if a.negate { 1.0 - m } else { m }
            };
            let mut acc = value(&antes[0]);
            for a in &antes[1..] {
                let v = value(a);
                acc = if rule.or {
                    match d.or_m {
                        OrMethod::Max => acc.max(v),
                        OrMethod::ProbOr => acc + v - acc * v,
                    }
                } else {
                    match d.and_m {
                        AndMethod::Min => acc.min(v),
                        AndMethod::Prod => acc * v,
                    }
                };
                if acc == 0.0 && !rule.or {
                    break; // min(0, v) = 0 * v = 0: the rest cannot change it
                }
            }
            let w = rule.weight * acc;
            ws.firing[r] = w;
            if w > 0.0 {
                ws.fired.push(r);
            }
        }

        match d.system_type {
            SystemType::Sugeno => self.sugeno(outputs, ws, &mut ev),
            SystemType::Mamdani => {
                for k in 0..d.outputs.len() {
                    outputs[k] = self.mamdani(k, ws, &mut ev);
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

    /// Convenience for one-off use: allocates a workspace and the output vector.
    pub fn evaluate_once(&self, inputs: &[f64]) -> Result<(Vec<f64>, Evaluation), FuzzyError> {
        let mut ws = self.workspace();
        let mut out = vec![0.0; self.num_outputs()];
        let ev = self.evaluate(inputs, &mut out, &mut ws)?;
        Ok((out, ev))
    }

    fn sugeno(&self, outputs: &mut [f64], ws: &mut Workspace, ev: &mut Evaluation) {
        let d = &*self.data;
        let total_w: f64 = ws.fired.iter().map(|&r| ws.firing[r]).sum();
        if total_w == 0.0 {
            ev.no_rule_fired = VarSet::first_n(d.outputs.len());
            for (y, o) in outputs.iter_mut().zip(&d.outputs) {
                *y = o.default;
            }
            return;
        }
        for (k, o) in d.outputs.iter().enumerate() {
            let OutKind::Sugeno { terms, cons } = &o.kind else {
                unreachable!("Sugeno system with Mamdani output")
            };
            let mut num = 0.0;
            for &r in &ws.fired {
                // Rules that did not fire, or have no consequent here, add exactly zero.
                let c = cons[r];
                if c != 0 {
                    num += ws.firing[r] * terms[c - 1].eval(&ws.x);
                }
            }
            outputs[k] = match d.defuzz {
                Defuzzifier::WeightedSum => num,
                _ => num / total_w,
            };
        }
    }

    fn mamdani(&self, k: usize, ws: &mut Workspace, ev: &mut Evaluation) -> f64 {
        let d = &*self.data;
        let o = &d.outputs[k];
        let OutKind::Mamdani {
            pseudo,
            by_rule,
            strategy,
            ..
        } = &o.kind
        else {
            unreachable!("Mamdani system with Sugeno output")
        };
        ws.contrib.clear();
        if d.agg == AggregationMethod::Max {
            // max_j imp(w_j, mu) = imp(max_j w_j, mu): one level per term (exact, since both
            // implications are monotone in w and rounding is monotone).
            let levels = &mut ws.levels[..pseudo.len()];
            levels.fill(0.0);
            let mut any = false;
            for &r in &ws.fired {
                let p = by_rule[r];
                if p > 0 && ws.firing[r] > levels[p - 1] {
                    levels[p - 1] = ws.firing[r];
                    any = true;
                }
            }
            if let Strategy::Chain { traps, order } = strategy {
                // The chain centroid reads the levels directly; no contribution list needed.
                if !any {
                    ev.no_rule_fired.insert(k);
                    return o.default;
                }
                return match defuzz::chain_centroid(traps, order, levels) {
                    Some(y) => y.clamp(o.lo, o.hi),
                    None => {
                        ev.empty_output_set.insert(k);
                        o.default
                    }
                };
            }
            for (p, &w) in levels.iter().enumerate() {
                if w > 0.0 {
                    ws.contrib.push((w, p));
                }
            }
        } else {
            for &r in &ws.fired {
                let p = by_rule[r];
                if p > 0 {
                    ws.contrib.push((ws.firing[r], p - 1));
                }
            }
        }
        if ws.contrib.is_empty() {
            ev.no_rule_fired.insert(k);
            return o.default;
        }
        let ctx = defuzz::Ctx {
            pseudo,
            lo: o.lo,
            hi: o.hi,
            imp: d.imp,
            agg: d.agg,
            defuzz: d.defuzz,
            gl: &d.gl,
        };
        match strategy.defuzzify(&ctx, ws) {
            Some(y) => y,
            None => {
                ev.empty_output_set.insert(k);
                o.default
            }
        }
    }

    /// The aggregated output set of output `k` at `y`, for the firing strengths of the last
    /// [`Engine::evaluate`] call on `ws` (used for plots and tests). Allocation-free.
    pub fn aggregate_at(&self, k: usize, y: f64, ws: &Workspace) -> f64 {
        let d = &*self.data;
        let OutKind::Mamdani { pseudo, cons, .. } = &d.outputs[k].kind else {
            return 0.0;
        };
        let mut acc = 0.0;
        for &(r, p) in cons {
            let w = ws.firing[r];
            if w <= 0.0 {
                continue;
            }
            let v = defuzz::implication(d.imp, w, pseudo[p].eval(y));
            acc = defuzz::aggregate(d.agg, acc, v);
        }
        acc
    }
}

// Both are needed for use across the control loop's threads.
const _: () = {
    const fn assert_send_sync<T: Send + Sync + Clone>() {}
    assert_send_sync::<Engine>();
};
