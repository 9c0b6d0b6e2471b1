//! fuzzylite's activation methods (see [`crate::Activation`]): after the firing strengths
//! are known, which rules fire and with what strength. Works on the workspace's list of
//! fired rules (rule order) in place, without allocation.

use crate::system::Activation;

use super::compiled::Compiled;
use super::workspace::Workspace;

impl Compiled {
    /// Apply the system's activation method to `ws.fired` and `ws.firing`: a rule left out
    /// gets strength 0 and leaves `ws.fired`, which stays in rule order.
    pub(super) fn activate(&self, ws: &mut Workspace) {
        let Workspace {
            fired,
            firing,
            candidates,
            ..
        } = ws;
        match self.system.activation {
            Activation::General => return,
            Activation::First { rules, threshold } => {
                keep_first(fired.iter(), firing, rules, threshold);
            }
            Activation::Last { rules, threshold } => {
                keep_first(fired.iter().rev(), firing, rules, threshold);
            }
            Activation::Highest { rules } | Activation::Lowest { rules } => {
                let n = rules as usize;
                if fired.len() <= n {
                    return;
                }
                let highest = matches!(self.system.activation, Activation::Highest { .. });
                candidates.clear();
                candidates.extend_from_slice(fired);
                // By strength, the earlier rule first among equals (a total order, so the
                // unstable sort gives one answer).
                candidates.sort_unstable_by(|&a, &b| {
                    let by = if highest {
                        firing[b].total_cmp(&firing[a])
                    } else {
                        firing[a].total_cmp(&firing[b])
                    };
                    by.then(a.cmp(&b))
                });
                for &r in &candidates[n..] {
                    firing[r] = 0.0;
                }
            }
            Activation::Proportional => {
                // fuzzylite divides by the sum of every strength and applies its firing
                // threshold to the quotient (the rules were fired without it).
                let sum: f64 = fired.iter().map(|&r| firing[r]).sum();
                let least = self.options.firing_threshold;
                for &r in fired.iter() {
                    let w = firing[r] / sum;
                    firing[r] = if w >= least { w } else { 0.0 };
                }
            }
            Activation::Threshold { comparison, value } => {
                for &r in fired.iter() {
                    if !comparison.holds(firing[r], value) {
                        firing[r] = 0.0;
                    }
                }
            }
        }
        fired.retain(|&r| firing[r] > 0.0);
    }
}

/// Keep the first `n` rules of `order` whose strength is at least `threshold`.
fn keep_first<'a>(
    order: impl Iterator<Item = &'a usize>,
    firing: &mut [f64],
    n: u32,
    threshold: f64,
) {
    let mut kept = 0;
    for &r in order {
        if kept < n && firing[r] >= threshold {
            kept += 1;
        } else {
            firing[r] = 0.0;
        }
    }
}
