//! Takagi-Sugeno outputs with fuzzylite `Function` terms: evaluated with the inputs, the
//! outputs defuzzified before them in this evaluation and each rule's firing strength (`x`),
//! as fuzzylite evaluates them.

use crate::system::Defuzzifier;

use super::MAX_VARIABLES;
use super::compiled::{Compiled, OutputKind};
use super::workspace::Workspace;

impl Compiled {
    /// Output `k` (a Sugeno output with a Function term), given the outputs before it,
    /// `earlier`, and the sum of the firing strengths, `total_w` (> 0). The same sums as
    /// `weighted::sum`, in the same order.
    pub(super) fn sugeno_functions(
        &self,
        k: usize,
        earlier: &[f64],
        ws: &Workspace,
        total_w: f64,
    ) -> f64 {
        let OutputKind::Sugeno { terms, cons, .. } = &self.outputs[k].kind else {
            unreachable!("Sugeno system with Mamdani output")
        };
        let (n_in, n_out) = (self.inputs.len(), self.outputs.len());
        // Inputs, outputs (those from k on unread: the compiler refused them), x.
        let mut vars = [f64::NAN; 2 * MAX_VARIABLES + 1];
        vars[..n_in].copy_from_slice(&ws.x[..n_in]);
        vars[n_in..n_in + k].copy_from_slice(earlier);
        let vars = &mut vars[..n_in + n_out + 1];
        let mut num = 0.0;
        for &r in &ws.fired {
            let c = cons[r];
            if c != 0 {
                let w = ws.firing[r];
                vars[n_in + n_out] = w;
                num += w * terms[c - 1].eval(vars);
            }
        }
        match self.methods.defuzz {
            Defuzzifier::WeightedSum => num,
            _ => num / total_w,
        }
    }
}
