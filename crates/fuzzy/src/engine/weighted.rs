//! Weighted outputs of a Mamdani system (see `OutputKind::Weighted`): fuzzylite 6's
//! weighted average (or sum) over the rules that conclude on the output, each rule taken
//! with its firing strength w and the value its term gives at w — a Takagi-Sugeno term's
//! function of the inputs, a Tsukamoto term's x where it reaches w (`crate::tsukamoto`).
//! Rules that conclude on the same term count once each (fuzzylite 6 does not group them,
//! whatever the output's aggregation).

use crate::options::Evaluation;
use crate::system::Defuzzifier;

use super::compiled::{Compiled, OutputKind, WeightedTerm};
use super::workspace::Workspace;

impl Compiled {
    /// Output `k`, a weighted output, from the firing strengths in `ws`.
    pub(super) fn weighted(&self, k: usize, ws: &Workspace, ev: &mut Evaluation) -> f64 {
        let o = &self.outputs[k];
        let OutputKind::Weighted { terms, cons } = &o.kind else {
            unreachable!("weighted() of another kind of output")
        };
        let (mut num, mut den) = (0.0, 0.0);
        for &r in &ws.fired {
            let c = cons[r];
            if c == 0 {
                continue;
            }
            let w = ws.firing[r];
            let z = match &terms[c - 1] {
                WeightedTerm::Crisp(f) => f.eval(&ws.x),
                WeightedTerm::Monotonic(mf) => crate::tsukamoto::value(mf, w, o.lo, o.hi),
                WeightedTerm::Function(f) => f.eval(w, &ws.x, &ws.seen),
            };
            num += w * z;
            den += w;
        }
        if den == 0.0 {
            ev.no_rule_fired.insert(k);
            return o.default;
        }
        let y = match o.defuzz {
            Defuzzifier::WeightedSum => num,
            _ => num / den,
        };
        if !y.is_finite() {
            // A formula's NaN (fuzzylite's answer) or overflow: reported, the default held.
            ev.undefined.insert(k);
            return o.default;
        }
        y
    }
}
