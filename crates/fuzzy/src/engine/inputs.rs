//! Stage 2 of `Engine::new`: the inputs and their membership functions.

use crate::FuzzyError;
use crate::mf::MembershipFunction;
use crate::system::{FuzzySystem, Place, Side};

use super::axis::{frame, on_axis};
use super::compiled::CompiledInput;

/// The inputs and all their membership functions (on each input's rescaled axis), in order.
pub(super) fn compile(
    system: &FuzzySystem,
) -> Result<(Vec<CompiledInput>, Vec<MembershipFunction>), FuzzyError> {
    let mut inputs = Vec::with_capacity(system.inputs.len());
    let mut input_mfs = Vec::new();
    for (i, v) in system.inputs.iter().enumerate() {
        let first = input_mfs.len();
        // Inputs are only ever scaled down: an input's membership functions divide
        // differences, which do not underflow on a small range.
        let scale = frame(v.range, false);
        for (t, term) in v.terms.iter().enumerate() {
            let line = system.line_of(Place::Term(Side::Input, i, t));
            let mf = MembershipFunction::of_term(term, &v.name, v.range)
                .and_then(|mf| on_axis(mf, scale, &v.name, &term.name, v.range))
                .map_err(|e| e.at(line))?;
            input_mfs.push(mf);
        }
        inputs.push(CompiledInput {
            lo: v.range[0],
            hi: v.range[1],
            first,
            count: v.terms.len(),
            scale,
        });
    }
    Ok((inputs, input_mfs))
}
