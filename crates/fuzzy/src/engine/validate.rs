//! Stage 1 of `Engine::new`: names, ranges, counts, methods and options.

use crate::FuzzyError;
use crate::options::{EngineOptions, MAX_SAMPLES, Resolution};
use crate::system::{Activation, Defuzzifier, FuzzySystem, Place, Side, SystemLines, SystemType};

use super::MAX_VARIABLES;
use super::compiled::Methods;

/// Everything about `system` and `options` that does not need compiling: variable counts,
/// names and ranges, the method names and their fit with the system type, the options.
/// Returns the methods, parsed.
pub(super) fn system(system: &FuzzySystem, options: &EngineOptions) -> Result<Methods, FuzzyError> {
    check_variables(system)?;
    let methods = Methods::of(system)?;
    check_options(options, system.outputs.len())?;
    check_activation(system.activation)?;
    check_exact_norms(system, &methods, options)?;
    Ok(methods)
}

/// fuzzylite's non-smooth norms in implication or aggregation make the output set jump or
/// kink where no term does; exact integration does not look for those points, so they are
/// sampled only (as fuzzylite samples them).
fn check_exact_norms(
    system: &FuzzySystem,
    m: &Methods,
    options: &EngineOptions,
) -> Result<(), FuzzyError> {
    if system.system_type != SystemType::Mamdani || options.resolution != Resolution::Exact {
        return Ok(());
    }
    let (what, name, key): (_, _, fn(&SystemLines) -> Option<usize>) = if m.imp.is_non_smooth() {
        ("implication", m.imp.as_str(), |k| k.implication_method)
    } else if m.agg.is_non_smooth() {
        ("aggregation", m.agg.as_str(), |k| k.aggregation_method)
    } else {
        return Ok(());
    };
    Err(FuzzyError::Unsupported {
        format: "exact integration",
        what: format!(
            "{what} '{name}', whose output sets jump or kink between the terms' knots \
             (use --resolution midpoint:N, fuzzylite's sampling, or matlab:N)"
        ),
    }
    .at(system.line_of(Place::Key(key))))
}

fn check_activation(a: Activation) -> Result<(), FuzzyError> {
    let value = match a {
        Activation::First { threshold, .. } | Activation::Last { threshold, .. } => threshold,
        Activation::Threshold { value, .. } => value,
        _ => return Ok(()),
    };
    if value.is_finite() {
        Ok(())
    } else {
        Err(FuzzyError::InvalidOption {
            message: format!("activation {a:?}: the threshold must be a finite number"),
        })
    }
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

impl Methods {
    fn of(system: &FuzzySystem) -> Result<Self, FuzzyError> {
        let key = |f: fn(&SystemLines) -> Option<usize>| system.line_of(Place::Key(f));
        let m = Methods {
            and: system
                .and_method
                .parse()
                .map_err(|e: FuzzyError| e.at(key(|k| k.and_method)))?,
            or: system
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
    check_resolution(options.resolution)?;
    for o in &options.output_options {
        if let Some(r) = o.resolution {
            check_resolution(r)?;
        }
    }
    if options.output_options.len() > n_out {
        return Err(FuzzyError::InvalidOption {
            message: format!(
                "{} output options given for {n_out} outputs",
                options.output_options.len()
            ),
        });
    }
    let t = options.firing_threshold;
    if !(0.0..=1.0).contains(&t) {
        return Err(FuzzyError::InvalidOption {
            message: format!("firing threshold {t}, expected a number in [0, 1]"),
        });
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

fn check_resolution(resolution: Resolution) -> Result<(), FuzzyError> {
    match resolution {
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
    Ok(())
}
