//! What fuzzylite's engines do that a MATLAB `.fis` file cannot carry: outputs used in
//! premises (chained systems). Each is an `Inexpressible` error naming the feature and
//! where it is.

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
        if let Some(k) = rule.antecedents.iter().skip(n_in).position(|&a| a != 0) {
            let name = sys.outputs.get(k).map_or("?", |v| v.name.as_str());
            return Err(inexpressible(format!(
                "rule {}: output '{}' in a premise (a chained system; MATLAB's rules read inputs only)",
                r + 1,
                snip(name)
            )));
        }
    }
    Ok(())
}
