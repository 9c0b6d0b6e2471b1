//! Stage 5 of `Engine::new`: the outputs, each with its terms and defuzzification strategy,
//! and the buffer sizes their evaluation needs.

use crate::FuzzyError;
use crate::defuzz::{self, OutputTerm, Strategy};
use crate::mf::{MembershipFunction, SugenoOutput};
use crate::options::{EngineOptions, MAX_TABLE_ENTRIES};
use crate::system::{AggregationMethod, FuzzySystem, Place, Side, SystemType};

use super::axis::{frame, on_axis};
use super::compiled::{CompiledOutput, ConsequentHedges, Methods, OutputKind};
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
                    mamdani_output(system, k, scale, options, m, &mut shape)?,
                )
            }
        };
        outputs.push(CompiledOutput {
            lo: v.range[0] * scale,
            hi: v.range[1] * scale,
            default,
            scale,
            unscale: 1.0 / scale,
            kind,
        });
    }
    Ok((outputs, shape))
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

/// Output `k` of a Mamdani system: its terms on the axis multiplied by `scale`, one
/// output term per (term, negated?) pair some rule uses, and the defuzzification strategy.
fn mamdani_output(
    system: &FuzzySystem,
    k: usize,
    scale: f64,
    options: &EngineOptions,
    m: &Methods,
    shape: &mut Shape,
) -> Result<OutputKind, FuzzyError> {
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
    let mut terms = Vec::new();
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
            terms.push(OutputTerm {
                mf: mfs[idx].clone(),
                negate: c < 0,
            });
            terms.len() - 1
        });
        cons.push((r, p));
        by_rule[r] = p + 1;
    }
    let (lo, hi) = (v.range[0] * scale, v.range[1] * scale);
    let methods = (m.imp, m.agg, m.defuzz);
    let strategy =
        Strategy::build(&terms, lo, hi, options.resolution, methods).map_err(|what| {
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
    Ok(OutputKind::Mamdani {
        terms,
        cons,
        by_rule,
        strategy,
        hedges: ConsequentHedges::new(system, k),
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
