//! Stage 5 of `Engine::new`: the outputs, each with its terms and defuzzification strategy,
//! and the buffer sizes their evaluation needs.

use crate::FuzzyError;
use crate::defuzz::{self, OutputTerm, Strategy};
use crate::mf::{MembershipFunction, SugenoOutput};
use crate::options::{EngineOptions, MAX_TABLE_ENTRIES, Resolution};
use crate::system::{AggregationMethod, Defuzzifier, FuzzySystem, Place, Side, SystemType};

use super::axis::{exact_frame, frame, on_axis};
use super::compiled::{CompiledOutput, ConsequentHedges, Methods, OutputKind, WeightedTerm};
use super::workspace::Shape;

/// Every output, and the workspace shape (`n_mu` input terms) the engine needs.
pub(super) fn compile(
    system: &FuzzySystem,
    options: &EngineOptions,
    m: &Methods,
    n_mu: usize,
) -> Result<(Vec<CompiledOutput>, Shape), FuzzyError> {
    let mut shape = Shape {
        inputs: system.inputs.len(),
        mu: n_mu,
        rules: system.rules.len(),
        ..Shape::default()
    };
    let mut outputs = Vec::with_capacity(system.outputs.len());
    for (k, v) in system.outputs.iter().enumerate() {
        let given = options.output_defaults.get(k).copied().flatten();
        let default = given.unwrap_or(v.range[0].midpoint(v.range[1]));
        let own = options.output_options.get(k).copied().unwrap_or_default();
        let defuzz = own.defuzzifier.unwrap_or(m.defuzz);
        let weighted = matches!(
            defuzz,
            Defuzzifier::WeightedAverage | Defuzzifier::WeightedSum
        );
        let (scale, kind) = match system.system_type {
            SystemType::Sugeno if !weighted => {
                return Err(FuzzyError::UnknownMethod {
                    kind: Defuzzifier::KIND,
                    name: defuzz.as_str().into(),
                    expected: "wtaver, wtsum (for a Sugeno system)",
                }
                .at(system.line_of(Place::Section(Side::Output, k))));
            }
            // Its own defuzzifier: fuzzylite's average over the rules concluding on it (as
            // for fuzzylite's Function terms, which MATLAB has not).
            SystemType::Sugeno
                if own.defuzzifier.is_some() || v.terms.iter().any(|t| t.mf_type == "function") =>
            {
                (1.0, weighted_output(system, k)?)
            }
            SystemType::Sugeno => (1.0, sugeno_output(system, k)?),
            SystemType::Mamdani if weighted => (1.0, weighted_output(system, k)?),
            SystemType::Mamdani => {
                let m = Methods { defuzz, ..*m };
                mamdani_output(system, k, options, &m, &mut shape)?
            }
        };
        outputs.push(CompiledOutput {
            lo: v.range[0] * scale,
            hi: v.range[1] * scale,
            default,
            default_given: given.is_some(),
            defuzz,
            lock_previous: own.lock_previous,
            lock_range: own.lock_range,
            scale,
            unscale: 1.0 / scale,
            kind,
        });
    }
    Ok((outputs, shape))
}

/// Output `k` of a Mamdani system with a weighted defuzzifier: every term `constant` or
/// `linear` (a Takagi-Sugeno output of a hybrid engine), or every term monotonic (Tsukamoto).
fn weighted_output(system: &FuzzySystem, k: usize) -> Result<OutputKind, FuzzyError> {
    let v = &system.outputs[k];
    let n_in = system.inputs.len();
    let is_crisp = |t: &str| matches!(t, "constant" | "linear" | "function");
    let crisp = v.terms.first().is_some_and(|t| is_crisp(&t.mf_type));
    let expected = if crisp {
        "constant, linear, function (a Takagi-Sugeno output: its first term is one)"
    } else {
        "linsmf, linzmf, sigmf, smf, zmf, concave (a Tsukamoto output: monotonic terms)"
    };
    let mut terms = Vec::with_capacity(v.terms.len());
    for (t, term) in v.terms.iter().enumerate() {
        let at = |e: FuzzyError| e.at(system.line_of(Place::Term(Side::Output, k, t)));
        let wrong = || FuzzyError::UnknownMembershipFunction {
            variable: v.name.clone(),
            term: term.name.clone(),
            mf_type: term.mf_type.clone(),
            expected,
        };
        let w = if crisp {
            if !is_crisp(&term.mf_type) {
                return Err(at(wrong()));
            }
            if term.mf_type == "function" {
                terms.push(WeightedTerm::Function(
                    crate::function::compile(system, k, term).map_err(at)?,
                ));
                continue;
            }
            WeightedTerm::Crisp(
                SugenoOutput::from_matlab(&term.mf_type, &term.params, n_in, &v.name, &term.name)
                    .map_err(at)?,
            )
        } else {
            let mf =
                MembershipFunction::from_matlab(&term.mf_type, &term.params, &v.name, &term.name)
                    .map_err(at)?;
            if !crate::tsukamoto::is_monotonic(&mf) {
                return Err(at(wrong()));
            }
            WeightedTerm::Monotonic(mf)
        };
        terms.push(w);
    }
    let mut cons = Vec::with_capacity(system.rules.len());
    for (r, rule) in system.rules.iter().enumerate() {
        let c = rule.consequents[k];
        let at = |e: FuzzyError| e.at(system.line_of(Place::Rule(r)));
        if rule.consequent_hedges.get(k).is_some_and(|h| !h.is_empty()) {
            return Err(at(FuzzyError::Unsupported {
                format: "the engine",
                what: format!(
                    "rule {}: a hedged conclusion on output '{}', which is averaged as a \
                     Takagi-Sugeno or Tsukamoto output (hedges in conclusions are taken on \
                     Mamdani and Sugeno outputs)",
                    r + 1,
                    crate::error::snip(&v.name)
                ),
            }));
        }
        if c < 0 {
            return Err(at(FuzzyError::NegatedSugenoConsequent {
                rule: r + 1,
                output: v.name.clone(),
            }));
        }
        cons.push(consequent_index(system, k, r, c).map_err(at)?);
    }
    Ok(OutputKind::Weighted { terms, cons })
}

/// Output `k` of a Sugeno system: its functions and each rule's consequent.
fn sugeno_output(system: &FuzzySystem, k: usize) -> Result<OutputKind, FuzzyError> {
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
    Ok(OutputKind::Sugeno {
        terms,
        cons,
        hedges: ConsequentHedges::new(system, k),
    })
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

/// Output `k` of a Mamdani system: the power of two its axis is multiplied by (see
/// [`output_scale`]), its terms on that axis, one output term per (term, negated?) pair some
/// rule uses, and the defuzzification strategy.
fn mamdani_output(
    system: &FuzzySystem,
    k: usize,
    options: &EngineOptions,
    m: &Methods,
    shape: &mut Shape,
) -> Result<(f64, OutputKind), FuzzyError> {
    let v = &system.outputs[k];
    let at_term = |t: usize| system.line_of(Place::Term(Side::Output, k, t));
    let raw = v
        .terms
        .iter()
        .enumerate()
        .map(|(t, term)| {
            MembershipFunction::of_term(term, &v.name, v.range).map_err(|e| e.at(at_term(t)))
        })
        .collect::<Result<Vec<_>, _>>()?;
    let (used, cons, by_rule) = consequents(system, k)?;
    let resolution = options
        .output_options
        .get(k)
        .and_then(|o| o.resolution)
        .unwrap_or(options.resolution);
    let scale = output_scale(v.range, &raw, &used, resolution).map_err(|t| {
        FuzzyError::OutOfScale {
            variable: v.name.clone(),
            term: v.terms[t].name.clone(),
            params: v.terms[t].params.clone(),
            min: v.range[0],
            max: v.range[1],
            reason: "too narrow beside the output's range and other terms for the exact \
                     integrals, which would underflow or overflow f64 on any rescaled axis; \
                     narrow the range or use --resolution midpoint:N",
        }
        .at(at_term(t))
    })?;
    let mfs = raw
        .into_iter()
        .zip(&v.terms)
        .enumerate()
        .map(|(t, (mf, term))| {
            on_axis(mf, scale, &v.name, &term.name, v.range).map_err(|e| e.at(at_term(t)))
        })
        .collect::<Result<Vec<_>, _>>()?;
    let terms: Vec<OutputTerm> = used
        .iter()
        .map(|&(idx, negate)| OutputTerm {
            mf: mfs[idx].clone(),
            negate,
        })
        .collect();
    let (lo, hi) = (v.range[0] * scale, v.range[1] * scale);
    let methods = (m.imp, m.agg, m.defuzz);
    let strategy = Strategy::build(&terms, lo, hi, resolution, methods).map_err(|what| {
        too_large(what, &v.name).at(system.line_of(Place::Section(Side::Output, k)))
    })?;
    let contrib = if m.agg == AggregationMethod::Max {
        terms.len()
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
    shape.terms = shape.terms.max(terms.len());
    shape.contrib = shape.contrib.max(contrib);
    shape.samples = shape.samples.max(strategy.samples());
    shape.row = shape.row.max(strategy.row());
    shape.splits = shape.splits.max(splits);
    shape.quad |= strategy.is_quadrature();
    let kind = OutputKind::Mamdani {
        terms,
        cons,
        by_rule,
        strategy,
        hedges: ConsequentHedges::new(system, k),
    };
    Ok((scale, kind))
}

/// The conclusions of the rules on Mamdani output `k`: the (term index, negated) pair of each
/// output term, in order of first use; (rule, output term) of each conclusion; and per rule
/// its output term + 1 (0: none).
type Consequents = (Vec<(usize, bool)>, Vec<(usize, usize)>, Vec<usize>);

fn consequents(system: &FuzzySystem, k: usize) -> Result<Consequents, FuzzyError> {
    let mut slot: Vec<Option<usize>> = vec![None; 2 * system.outputs[k].terms.len()];
    let mut used = Vec::new();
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
            used.push((idx, c < 0));
            used.len() - 1
        });
        cons.push((r, p));
        by_rule[r] = p + 1;
    }
    Ok((used, cons, by_rule))
}

/// The power of two a Mamdani output's axis is multiplied by: for the exact strategies chosen
/// from where the used terms are ([`exact_frame`]), for the sampled ones from the range, whose
/// grid they sample. `Err(t)`: no such power carries term `t`.
fn output_scale(
    range: [f64; 2],
    mfs: &[MembershipFunction],
    used: &[(usize, bool)],
    resolution: Resolution,
) -> Result<f64, usize> {
    if resolution != Resolution::Exact {
        return Ok(frame(range, true));
    }
    let [lo, hi] = range;
    let within = |(a, b): (f64, f64)| {
        let (l, u) = (a.max(lo), b.min(hi));
        if l < u { (l, u) } else { (0.0, 0.0) }
    };
    let mut knots = Vec::new();
    let supports: Vec<(f64, f64)> = used
        .iter()
        .map(|&(idx, negate)| {
            let mf = &mfs[idx];
            match mf.zero_outside() {
                // A complement is 1 where the term is 0.
                Some(support) if !negate => within(support),
                _ if !negate && localized(mf, range) => {
                    knots.clear();
                    mf.knots(&mut knots);
                    let (a, b) = knots
                        .iter()
                        .fold((hi, lo), |(a, b), &k| (a.min(k), b.max(k)));
                    within((a, b))
                }
                _ => (lo, hi),
            }
        })
        .collect();
    exact_frame(range, &supports).map_err(|i| used[i].0)
}

/// Whether a term without a bounded support still holds its mass near its knots: negligible
/// (below 2^-60) at both ends of the range, as a Gaussian or a bell in a range far wider than
/// it. Its knots (centre and widths) then stand for its support in [`exact_frame`]: a
/// Gaussian of width 0.1 in a range of ±1e300 was rescaled with the range, and its moments
/// underflowed to a centroid of 0, as a triangle's did.
fn localized(mf: &MembershipFunction, [lo, hi]: [f64; 2]) -> bool {
    let negligible = |x: f64| mf.eval(x) <= f64::EPSILON / 256.0;
    negligible(lo) && negligible(hi)
}

fn too_large(what: defuzz::TooLarge, output: &str) -> FuzzyError {
    FuzzyError::TooLarge {
        what: format!("output '{}': {}", crate::error::snip(output), what.what),
        needed: what.needed,
        limit: MAX_TABLE_ENTRIES,
        hint: "; use --resolution matlab:N or midpoint:N",
    }
}
