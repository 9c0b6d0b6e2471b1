//! What fuzzylite's engines do that a MATLAB `.fis` file cannot carry: outputs used in
//! premises (chained systems), an output defuzzified otherwise than the system (hybrid and
//! Tsukamoto engines), `lock-previous` and `lock-range` outputs. Each is an `Inexpressible`
//! error naming the feature and where it is.

use crate::FuzzyError;
use crate::error::snip;

use super::{Document, Format};

fn inexpressible(what: String) -> FuzzyError {
    FuzzyError::Inexpressible {
        format: Format::Fis.label(),
        what,
    }
}

/// Refuse what of `doc` a `.fis` cannot carry.
pub(super) fn check(doc: &Document) -> Result<(), FuzzyError> {
    let sys = &doc.system;
    let n_in = sys.inputs.len();
    for (r, rule) in sys.rules.iter().enumerate() {
        if !rule.premise.is_empty() {
            return Err(inexpressible(format!(
                "rule {}: a premise that mixes 'and' and 'or', names a variable twice or puts 'any' in an 'or' (MATLAB's rules are a flat AND or OR over distinct inputs)",
                r + 1
            )));
        }
        if let Some(k) = rule.antecedents.iter().skip(n_in).position(|&a| a != 0) {
            let name = sys.outputs.get(k).map_or("?", |v| v.name.as_str());
            return Err(inexpressible(format!(
                "rule {}: output '{}' in a premise (a chained system; MATLAB's rules read inputs only)",
                r + 1,
                snip(name)
            )));
        }
    }
    for (k, v) in sys.outputs.iter().enumerate() {
        let own = doc.output_options.get(k).copied().unwrap_or_default();
        let name = snip(&v.name);
        if doc.defuzzifier_of(k) != sys.defuzz_method {
            let kind = if super::fll::crisp_output(v) {
                "a Takagi-Sugeno output in a Mamdani system: a hybrid engine"
            } else if matches!(doc.defuzzifier_of(k), "wtaver" | "wtsum") {
                "a Tsukamoto output"
            } else {
                "outputs defuzzified apart"
            };
            return Err(inexpressible(format!(
                "output '{name}' defuzzified by {} while the system is by {} ({kind}; MATLAB has one defuzzifier per system)",
                doc.defuzzifier_of(k),
                sys.defuzz_method
            )));
        }
        if sys.system_type == crate::system::SystemType::Sugeno && own.defuzzifier.is_some() {
            return Err(inexpressible(format!(
                "output '{name}' averaged over the rules that conclude on it (fuzzylite's Takagi-Sugeno; MATLAB averages over every rule)"
            )));
        }
        for (set, what) in [
            (own.lock_previous, "lock-previous (keeping the last value)"),
            (
                own.lock_range,
                "lock-range (clamping the value to the range)",
            ),
        ] {
            if set {
                return Err(inexpressible(format!(
                    "output '{name}': fuzzylite's {what}; MATLAB has no such setting"
                )));
            }
        }
    }
    Ok(())
}
