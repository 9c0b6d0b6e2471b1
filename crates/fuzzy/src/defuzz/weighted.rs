//! The Sugeno weighted sum Σ wᵢ zᵢ over the fired rules (wtaver divides it by Σ wᵢ).

use crate::mf::SugenoOutput;

/// Σ firing[r] · z_r over the `fired` rules in order, z_r the value at `x` of the rule's
/// consequent `cons[r]` (term + 1; 0: no consequent, contributing exactly zero, as evalfis).
#[inline]
pub(crate) fn sum(
    fired: &[usize],
    firing: &[f64],
    cons: &[usize],
    terms: &[SugenoOutput],
    x: &[f64],
) -> f64 {
    let mut num = 0.0;
    for &r in fired {
        // Rules that did not fire, or have no consequent here, add exactly zero.
        let c = cons[r];
        if c != 0 {
            num += firing[r] * terms[c - 1].eval(x);
        }
    }
    num
}
