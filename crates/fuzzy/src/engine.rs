//! The engine: a validated, compiled `FuzzySystem`, evaluated without allocation.

use std::sync::Arc;

use crate::FuzzyError;
use crate::defuzz::{self, Line, Strategy};
use crate::mf::{MembershipFunction, SugenoOutput};
use crate::options::{EngineOptions, Evaluation, MAX_SAMPLES, OutOfRange, Resolution, VarSet};
use crate::quad::GaussLegendre;
use crate::system::{
    AggregationMethod, AndMethod, Connection, Defuzzifier, FuzzySystem, ImplicationMethod,
    OrMethod, Place, Side, SystemLines, SystemType,
};

/// Most inputs, and most outputs, a system may have (the [`VarSet`] reports are 64-bit masks).
pub const MAX_VARIABLES: usize = 64;

/// Most entries of a table the engine precomputes for one output: exact integration of
/// piecewise-linear terms tabulates every used term on every knot interval (terms × knots),
/// adaptive quadrature keeps up to that many split points. A bigger system is an error
/// ([`FuzzyError::TooLarge`]) that suggests a sampled resolution. The sampled resolutions
/// tabulate their terms up to this size too, and beyond it evaluate the terms at the sample
/// points on each evaluation instead (the same numbers, more slowly).
pub const MAX_TABLE_ENTRIES: usize = 1 << 22;

/// Variables whose range reaches beyond 2^`FRAME_EXP` in magnitude (outputs: or stays below
/// 2^−`FRAME_EXP`) are computed on an axis rescaled by a power of two, so that the squares in
/// the centroid integrals and the differences in the membership functions neither overflow
/// nor underflow. Power-of-two scaling is exact, so it changes no result bit; ranges within
/// these bounds (all practical ones) are not rescaled at all.
const FRAME_EXP: i32 = 400;

#[derive(Debug)]
struct InputC {
    lo: f64,
    hi: f64,
    first: usize,
    count: usize,
    /// The axis the membership functions are evaluated on is x · scale (a power of two).
    scale: f64,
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
        /// On the output's rescaled axis (see [`OutputC::scale`]).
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
    /// The range on the rescaled axis y · scale, where the strategy works.
    lo: f64,
    hi: f64,
    default: f64,
    /// Powers of two, scale · unscale = 1 (both 1 for all practical ranges).
    scale: f64,
    unscale: f64,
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
    /// Samples of one term, for sampled outputs too large to tabulate.
    pub row: usize,
    pub splits: usize,
    pub quad: bool,
}

/// The validated method names.
#[derive(Debug, Clone, Copy)]
struct Methods {
    and_m: AndMethod,
    or_m: OrMethod,
    imp: ImplicationMethod,
    agg: AggregationMethod,
    defuzz: Defuzzifier,
}

/// AND rules indexed by the terms of their first antecedents, so that rules with a zero
/// premise (most of a grid rule base) are skipped without being looked at.
#[derive(Debug)]
struct RuleIndex {
    /// Rules that can only fire when input 0's term t is active: AND rules whose first
    /// antecedent is term t of input 0 (not negated); `pivot[pivot_start[t]..pivot_start[t + 1]]`.
    pivot: Vec<usize>,
    pivot_start: Vec<usize>,
    /// AND rules whose first two antecedents are terms t of input 0 and u of input 1 (neither
    /// negated): `pairs[pairs_start[t·pair_n1 + u]..pairs_start[t·pair_n1 + u + 1]]`.
    pairs: Vec<usize>,
    pairs_start: Vec<usize>,
    /// Terms of input 1 in the pair table; 0 when there is no pair table (one input, or too
    /// many term pairs for a dense table: then those rules are in `pivot`).
    pair_n1: usize,
    /// The other rules, evaluated every time.
    always: Vec<usize>,
}

#[derive(Debug)]
struct Data {
    system: FuzzySystem,
    options: EngineOptions,
    system_type: SystemType,
    m: Methods,
    inputs: Vec<InputC>,
    /// On each input's rescaled axis (see [`InputC::scale`]).
    input_mfs: Vec<MembershipFunction>,
    /// Per input term: where it can be non-zero (an infinite interval when it can be anywhere).
    input_support: Vec<(f64, f64)>,
    rules: Vec<RuleC>,
    antes: Vec<Ante>,
    index: RuleIndex,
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
    pub(crate) row: Vec<f64>,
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

/// 2^k for k in [-1022, 1023].
fn pow2(k: i32) -> f64 {
    debug_assert!((-1022..=1023).contains(&k));
    f64::from_bits(((k + 1023) as u64) << 52)
}

/// Exponent e with 2^e ≤ m < 2^(e+1), for finite m > 0 (subnormals included).
fn exponent(m: f64) -> i32 {
    let biased = ((m.to_bits() >> 52) & 0x7ff) as i32;
    if biased == 0 {
        // Subnormal: m = mantissa · 2^-1074.
        63 - (m.to_bits().leading_zeros() as i32) - 1074
    } else {
        biased - 1023
    }
}

/// The power of two by which a variable's axis is multiplied before computing with it: 1
/// unless the range reaches beyond 2^FRAME_EXP in magnitude (or, with `up`, stays below
/// 2^−FRAME_EXP); then the range's magnitude is brought to that bound.
fn frame(range: [f64; 2], up: bool) -> f64 {
    let m = range[0].abs().max(range[1].abs());
    if m == 0.0 {
        return 1.0;
    }
    let e = exponent(m);
    if e >= FRAME_EXP {
        pow2(FRAME_EXP - e)
    } else if up && e < -FRAME_EXP {
        pow2(-FRAME_EXP - e)
    } else {
        1.0
    }
}

/// `mf` on the axis multiplied by `scale`, checked to be computable there: its parameters
/// finite and their differences too. `scale` = 1 changes nothing but the check.
fn on_axis(
    mf: MembershipFunction,
    scale: f64,
    variable: &str,
    term: &str,
    range: [f64; 2],
) -> Result<MembershipFunction, FuzzyError> {
    let out_of_scale = |reason| FuzzyError::OutOfScale {
        variable: variable.to_string(),
        term: term.to_string(),
        params: mf.params(),
        min: range[0],
        max: range[1],
        reason,
    };
    let scaled = if scale == 1.0 {
        mf
    } else {
        MembershipFunction::from_matlab(mf.matlab_name(), &mf.scaled_params(scale), variable, term)
            .map_err(|_| {
                out_of_scale("rescaled with its range by a power of two, a parameter would overflow or a width vanish")
            })?
    };
    if !scaled.widths_finite() {
        return Err(out_of_scale(
            "two of its parameters are so far apart that their difference overflows",
        ));
    }
    Ok(scaled)
}

impl Methods {
    fn of(system: &FuzzySystem) -> Result<Self, FuzzyError> {
        let key = |f: fn(&SystemLines) -> Option<usize>| system.line_of(Place::Key(f));
        let m = Methods {
            and_m: system
                .and_method
                .parse()
                .map_err(|e: FuzzyError| e.at(key(|k| k.and_method)))?,
            or_m: system
                .or_method
                .parse()
                .map_err(|e: FuzzyError| e.at(key(|k| k.or_method)))?,
            imp: system
                .implication_method
                .parse()
                .map_err(|e: FuzzyError| e.at(key(|k| k.implication_method)))?,
            agg: system
                .aggregation_method
                .parse()
                .map_err(|e: FuzzyError| e.at(key(|k| k.aggregation_method)))?,
            defuzz: system
                .defuzz_method
                .parse()
                .map_err(|e: FuzzyError| e.at(key(|k| k.defuzz_method)))?,
        };
        let sugeno_defuzz = matches!(
            m.defuzz,
            Defuzzifier::WeightedAverage | Defuzzifier::WeightedSum
        );
        let expected = match (system.system_type, sugeno_defuzz) {
            (SystemType::Mamdani, true) => {
                "centroid, bisector, mom, som, lom (for a Mamdani system)"
            }
            (SystemType::Sugeno, false) => "wtaver, wtsum (for a Sugeno system)",
            _ => return Ok(m),
        };
        Err(FuzzyError::UnknownMethod {
            kind: Defuzzifier::KIND,
            name: system.defuzz_method.clone(),
            expected,
        }
        .at(key(|k| k.defuzz_method)))
    }
}

/// Counts, names and ranges of the variables, and the system's name.
fn check_variables(system: &FuzzySystem) -> Result<(), FuzzyError> {
    let counts = [
        ("inputs", system.inputs.len(), Side::Input),
        ("outputs", system.outputs.len(), Side::Output),
    ];
    for (what, count, side) in counts {
        if count == 0 || count > MAX_VARIABLES {
            let key = match side {
                Side::Input => Place::Key(|k| k.num_inputs),
                Side::Output => Place::Key(|k| k.num_outputs),
            };
            return Err(FuzzyError::VariableCount {
                what,
                count,
                max: MAX_VARIABLES,
            }
            .at(system.line_of(key)));
        }
    }
    let inputs = system.inputs.iter().map(|v| (&v.name, v.range, &v.terms));
    let outputs = system.outputs.iter().map(|v| (&v.name, v.range, &v.terms));
    let sides: [(Side, &'static str, Vec<_>); 2] = [
        (Side::Input, "input", inputs.collect()),
        (Side::Output, "output", outputs.collect()),
    ];
    for (side, what, vars) in &sides {
        for (i, &(name, range, terms)) in vars.iter().enumerate() {
            let at = |place| system.line_of(place);
            check_name(what, name).map_err(|e| e.at(at(Place::VariableName(*side, i))))?;
            check_range(name, range).map_err(|e| e.at(at(Place::Range(*side, i))))?;
            if vars[..i].iter().any(|w| w.0 == name) {
                return Err(FuzzyError::DuplicateName {
                    what,
                    name: name.clone(),
                }
                .at(at(Place::VariableName(*side, i))));
            }
            for (t, term) in terms.iter().enumerate() {
                check_name("term", &term.name).map_err(|e| e.at(at(Place::Term(*side, i, t))))?;
            }
        }
    }
    check_name("system", &system.name).map_err(|e| e.at(system.line_of(Place::Key(|k| k.name))))
}

fn check_options(options: &EngineOptions, n_out: usize) -> Result<(), FuzzyError> {
    match options.resolution {
        Resolution::Matlab(n) if !(2..=MAX_SAMPLES).contains(&n) => {
            return Err(FuzzyError::InvalidOption {
                message: format!("matlab:{n} needs 2 <= N <= {MAX_SAMPLES}"),
            });
        }
        Resolution::Midpoint(n) if !(1..=MAX_SAMPLES).contains(&n) => {
            return Err(FuzzyError::InvalidOption {
                message: format!("midpoint:{n} needs 1 <= N <= {MAX_SAMPLES}"),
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
            message: format!(
                "default of output {} is {v}, expected a finite number",
                k + 1
            ),
        });
    }
    Ok(())
}

/// The inputs and all their membership functions (on each input's rescaled axis), in order.
fn compile_inputs(
    system: &FuzzySystem,
) -> Result<(Vec<InputC>, Vec<MembershipFunction>), FuzzyError> {
    let mut inputs = Vec::with_capacity(system.inputs.len());
    let mut input_mfs = Vec::new();
    for (i, v) in system.inputs.iter().enumerate() {
        let first = input_mfs.len();
        // Inputs are only ever scaled down: an input's membership functions divide
        // differences, which do not underflow on a small range.
        let scale = frame(v.range, false);
        for (t, term) in v.terms.iter().enumerate() {
            let line = system.line_of(Place::Term(Side::Input, i, t));
            let mf =
                MembershipFunction::from_matlab(&term.mf_type, &term.params, &v.name, &term.name)
                    .and_then(|mf| on_axis(mf, scale, &v.name, &term.name, v.range))
                    .map_err(|e| e.at(line))?;
            input_mfs.push(mf);
        }
        inputs.push(InputC {
            lo: v.range[0],
            hi: v.range[1],
            first,
            count: v.terms.len(),
            scale,
        });
    }
    Ok((inputs, input_mfs))
}

/// Each rule's arity, weight and antecedents.
fn compile_rules(
    system: &FuzzySystem,
    inputs: &[InputC],
) -> Result<(Vec<RuleC>, Vec<Ante>), FuzzyError> {
    let (n_in, n_out) = (system.inputs.len(), system.outputs.len());
    let mut rules = Vec::with_capacity(system.rules.len());
    let mut antes = Vec::new();
    for (r, rule) in system.rules.iter().enumerate() {
        let rule_no = r + 1;
        let at = |e: FuzzyError| e.at(system.line_of(Place::Rule(r)));
        for (what, expected, found) in [
            ("input", n_in, rule.antecedents.len()),
            ("output", n_out, rule.consequents.len()),
        ] {
            if found != expected {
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
        let start = antes.len();
        for (i, &a) in rule.antecedents.iter().enumerate() {
            if a == 0 {
                // Don't care: the identity of AND (1) and of OR (0), so it can be left out.
                continue;
            }
            let inp = &inputs[i];
            let idx = a.unsigned_abs() as usize;
            if idx > inp.count {
                return Err(at(FuzzyError::RuleTermIndex {
                    rule: rule_no,
                    what: "input",
                    variable: system.inputs[i].name.clone(),
                    index: a,
                    num_terms: inp.count,
                }));
            }
            antes.push(Ante {
                mu: inp.first + idx - 1,
                negate: a < 0,
            });
        }
        if antes.len() == start {
            return Err(at(FuzzyError::RuleWithoutPremise { rule: rule_no }));
        }
        rules.push(RuleC {
            start,
            end: antes.len(),
            weight: rule.weight,
            or: rule.connection == Connection::Or,
        });
    }
    Ok((rules, antes))
}

impl RuleIndex {
    /// Index AND rules by the pair of input-0 and input-1 terms when both are set and not
    /// negated (and the dense pair table stays small), else by the input-0 term.
    fn new(system: &FuzzySystem, inputs: &[InputC]) -> Self {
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
            let a = rule.antecedents[0];
            let b = rule.antecedents.get(1).copied().unwrap_or(0);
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

/// Output `k` of a Sugeno system: its functions and each rule's consequent.
fn sugeno_output(system: &FuzzySystem, k: usize) -> Result<OutKind, FuzzyError> {
    let v = &system.outputs[k];
    let n_in = system.inputs.len();
    let terms = v
        .terms
        .iter()
        .enumerate()
        .map(|(t, term)| {
            SugenoOutput::from_matlab(&term.mf_type, &term.params, n_in, &v.name, &term.name)
                .map_err(|e| e.at(system.line_of(Place::Term(Side::Output, k, t))))
        })
        .collect::<Result<Vec<_>, _>>()?;
    let mut cons = Vec::with_capacity(system.rules.len());
    for (r, rule) in system.rules.iter().enumerate() {
        let c = rule.consequents[k];
        let at = |e: FuzzyError| e.at(system.line_of(Place::Rule(r)));
        if c < 0 {
            return Err(at(FuzzyError::NegatedSugenoConsequent {
                rule: r + 1,
                output: v.name.clone(),
            }));
        }
        cons.push(consequent_index(system, k, r, c).map_err(at)?);
    }
    Ok(OutKind::Sugeno { terms, cons })
}

/// |c|, checked against the number of terms of output `k` (for rule `r`'s message).
fn consequent_index(system: &FuzzySystem, k: usize, r: usize, c: i32) -> Result<usize, FuzzyError> {
    let v = &system.outputs[k];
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
}

/// Output `k` of a Mamdani system: its terms on the axis multiplied by `scale`, one
/// pseudo-term per (term, negated?) pair some rule uses, and the defuzzification strategy.
fn mamdani_output(
    system: &FuzzySystem,
    k: usize,
    scale: f64,
    options: &EngineOptions,
    m: &Methods,
    shape: &mut Shape,
) -> Result<OutKind, FuzzyError> {
    let v = &system.outputs[k];
    let mfs = v
        .terms
        .iter()
        .enumerate()
        .map(|(t, term)| {
            MembershipFunction::from_matlab(&term.mf_type, &term.params, &v.name, &term.name)
                .and_then(|mf| on_axis(mf, scale, &v.name, &term.name, v.range))
                .map_err(|e| e.at(system.line_of(Place::Term(Side::Output, k, t))))
        })
        .collect::<Result<Vec<_>, _>>()?;
    let mut slot: Vec<Option<usize>> = vec![None; 2 * mfs.len()];
    let mut pseudo = Vec::new();
    let mut cons = Vec::new();
    let mut by_rule = vec![0; system.rules.len()];
    for (r, rule) in system.rules.iter().enumerate() {
        let c = rule.consequents[k];
        if c == 0 {
            continue;
        }
        let idx = consequent_index(system, k, r, c)
            .map_err(|e| e.at(system.line_of(Place::Rule(r))))?
            - 1;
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
    let (lo, hi) = (v.range[0] * scale, v.range[1] * scale);
    let methods = (m.imp, m.agg, m.defuzz);
    let strategy =
        Strategy::build(&pseudo, lo, hi, options.resolution, methods).map_err(|what| {
            too_large(what, &v.name).at(system.line_of(Place::Section(Side::Output, k)))
        })?;
    let contrib = if m.agg == AggregationMethod::Max {
        pseudo.len()
    } else {
        cons.len()
    };
    let splits = strategy
        .splits(contrib)
        .filter(|&s| s <= defuzz::MAX_SPLITS);
    let Some(splits) = splits else {
        let what = format!(
            "output '{}': adaptive quadrature of {contrib} contributions",
            v.name
        );
        return Err(FuzzyError::TooLarge {
            what,
            needed: strategy.splits(contrib),
            limit: defuzz::MAX_SPLITS,
            hint: "; use --resolution matlab:N or midpoint:N",
        }
        .at(system.line_of(Place::Section(Side::Output, k))));
    };
    shape.pseudo = shape.pseudo.max(pseudo.len());
    shape.contrib = shape.contrib.max(contrib);
    shape.samples = shape.samples.max(strategy.samples());
    shape.row = shape.row.max(strategy.row());
    shape.splits = shape.splits.max(splits);
    shape.quad |= strategy.is_quadrature();
    Ok(OutKind::Mamdani {
        pseudo,
        cons,
        by_rule,
        strategy,
    })
}

fn too_large(what: defuzz::TooLarge, output: &str) -> FuzzyError {
    FuzzyError::TooLarge {
        what: format!("output '{}': {}", crate::error::snip(output), what.what),
        needed: what.needed,
        limit: MAX_TABLE_ENTRIES,
        hint: "; use --resolution matlab:N or midpoint:N",
    }
}

impl Engine {
    /// Validate `system` and compile it. Checks variable counts, names, ranges, membership
    /// function types, parameter counts and constraints, rule arity, term indices, weights,
    /// method names and their fit with the system type, and the options. Errors about a
    /// system read from a .fis text name the line of the offending entry.
    pub fn new(system: &FuzzySystem, options: EngineOptions) -> Result<Engine, FuzzyError> {
        check_variables(system)?;
        let m = Methods::of(system)?;
        check_options(&options, system.outputs.len())?;
        let (inputs, input_mfs) = compile_inputs(system)?;
        let (rules, antes) = compile_rules(system, &inputs)?;
        let index = RuleIndex::new(system, &inputs);
        // Only sum and probor aggregation and Sugeno sums depend on the order rules are taken in.
        let ordered = system.system_type == SystemType::Sugeno || m.agg != AggregationMethod::Max;

        let mut shape = Shape {
            inputs: system.inputs.len(),
            mu: input_mfs.len(),
            rules: system.rules.len(),
            ..Shape::default()
        };
        let mut outputs = Vec::with_capacity(system.outputs.len());
        for (k, v) in system.outputs.iter().enumerate() {
            let default = options
                .output_defaults
                .get(k)
                .copied()
                .flatten()
                .unwrap_or(v.range[0].midpoint(v.range[1]));
            let (scale, kind) = match system.system_type {
                SystemType::Sugeno => (1.0, sugeno_output(system, k)?),
                SystemType::Mamdani => {
                    let scale = frame(v.range, true);
                    (
                        scale,
                        mamdani_output(system, k, scale, &options, &m, &mut shape)?,
                    )
                }
            };
            outputs.push(OutputC {
                lo: v.range[0] * scale,
                hi: v.range[1] * scale,
                default,
                scale,
                unscale: 1.0 / scale,
                kind,
            });
        }

        let grid2 = system.system_type == SystemType::Mamdani
            && system.inputs.len() == 2
            && m.and_m == AndMethod::Min
            && index.pairs.len() == system.rules.len()
            && outputs.iter().all(|o: &OutputC| {
                matches!(
                    &o.kind,
                    OutKind::Mamdani {
                        strategy: Strategy::Chain { .. },
                        ..
                    }
                )
            });
        let input_support = input_mfs
            .iter()
            .map(|m| {
                m.zero_outside()
                    .unwrap_or((f64::NEG_INFINITY, f64::INFINITY))
            })
            .collect();
        Ok(Engine {
            data: Arc::new(Data {
                system: system.clone(),
                options,
                system_type: system.system_type,
                m,
                inputs,
                input_support,
                input_mfs,
                rules,
                antes,
                index,
                ordered,
                grid2,
                outputs,
                gl: GaussLegendre::new(defuzz::GL_POINTS),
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
            row: vec![0.0; s.row],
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
        self.fuzzify(inputs, ws, &mut ev)?;

        // Firing strengths, combining the inputs in order as evalfis does (rounding included).
        ws.fired.clear();
        ws.firing.fill(0.0);
        if d.grid2 {
            self.fire_grid2(ws);
        } else {
            self.fire_candidates(ws);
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

    /// Apply the out-of-range policy to each input (into `ws.x`) and evaluate its terms
    /// (into `ws.mu`).
    fn fuzzify(
        &self,
        inputs: &[f64],
        ws: &mut Workspace,
        ev: &mut Evaluation,
    ) -> Result<(), FuzzyError> {
        let d = &*self.data;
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

    /// Firing strengths on the two-input grid (see `Data::grid2`): every rule is in the pair
    /// table, and only the pairs of active terms are visited.
    fn fire_grid2(&self, ws: &mut Workspace) {
        let d = &*self.data;
        let ix = &d.index;
        let (i0, i1) = (&d.inputs[0], &d.inputs[1]);
        let (mu0, mu1) = ws.mu.split_at(i1.first);
        let (mu0, mu1) = (&mu0[i0.first..i0.first + i0.count], &mu1[..i1.count]);
        for (t, &m0) in mu0.iter().enumerate().filter(|(_, m)| **m > 0.0) {
            for (u, &m1) in mu1.iter().enumerate().filter(|(_, m)| **m > 0.0) {
                let k = t * i1.count + u;
                let both = m0.min(m1);
                for &r in &ix.pairs[ix.pairs_start[k]..ix.pairs_start[k + 1]] {
                    let w = d.rules[r].weight * both;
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
        let d = &*self.data;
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
                    match d.m.or_m {
                        OrMethod::Max => acc.max(v),
                        OrMethod::ProbOr => acc + v - acc * v,
                    }
                } else {
                    match d.m.and_m {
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
            outputs[k] = match d.m.defuzz {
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
        if d.m.agg == AggregationMethod::Max {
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
                    Some(y) => y.clamp(o.lo, o.hi) * o.unscale,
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
            imp: d.m.imp,
            agg: d.m.agg,
            defuzz: d.m.defuzz,
            gl: &d.gl,
        };
        match strategy.defuzzify(&ctx, ws) {
            // Back from the rescaled axis: exact, and inside the range as y was in [lo, hi].
            Some(y) => y * o.unscale,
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
        let o = &d.outputs[k];
        let OutKind::Mamdani { pseudo, cons, .. } = &o.kind else {
            return 0.0;
        };
        let y = (y * o.scale).clamp(f64::MIN, f64::MAX);
        let mut acc = 0.0;
        for &(r, p) in cons {
            let w = ws.firing[r];
            if w <= 0.0 {
                continue;
            }
            let v = defuzz::implication(d.m.imp, w, pseudo[p].eval(y));
            acc = defuzz::aggregate(d.m.agg, acc, v);
        }
        acc
    }
}

// Both are needed for use across the control loop's threads.
const _: () = {
    const fn assert_send_sync<T: Send + Sync + Clone>() {}
    assert_send_sync::<Engine>();
};
