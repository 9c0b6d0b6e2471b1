//! What an engine carries from one evaluation to the next, kept apart from the engine (which
//! never changes) and the workspace (scratch): the values fuzzylite's `lock-previous`
//! outputs keep when nothing can be defuzzified.
//!
//! fuzzylite 6 keeps the previous value only for an output no rule concluded on (an empty
//! set of zero area is its defuzzifier's NaN, not kept), and remembers an output's value
//! when it is a number (not `nan`): a defuzzified value, a kept one, or a default given as a
//! number, after `lock-range`. This engine's fallback to the middle of the range stands for
//! fuzzylite's `nan` default, and its default for an empty set for fuzzylite's NaN: neither
//! is remembered.

use crate::FuzzyError;
use crate::options::Evaluation;

use super::compiled::Compiled;
use super::workspace::Workspace;

/// The memory of a sequence of evaluations (a control loop): one per sequence, owned by the
/// caller, made by [`crate::Engine::state`] and passed to [`crate::Engine::evaluate_with`].
/// Only `lock-previous` outputs use it. Cheap to clone; [`State::reset`] forgets.
#[derive(Debug, Clone, PartialEq)]
pub struct State {
    /// Per output, the value to keep (NaN: none yet).
    previous: Vec<f64>,
}

impl State {
    pub(crate) fn new(outputs: usize) -> Self {
        State {
            previous: vec![f64::NAN; outputs],
        }
    }

    /// Forget every kept value (as at the start of a new run).
    pub fn reset(&mut self) {
        self.previous.fill(f64::NAN);
    }

    /// The value output `k` would keep now, if it has one.
    pub fn previous(&self, k: usize) -> Option<f64> {
        self.previous.get(k).copied().filter(|y| !y.is_nan())
    }
}

impl Compiled {
    /// Check that `state` was made for this engine.
    pub(super) fn check_state(&self, state: &State) -> Result<(), FuzzyError> {
        if state.previous.len() != self.outputs.len() {
            return Err(FuzzyError::WrongLength {
                what: "state outputs",
                expected: self.outputs.len(),
                found: state.previous.len(),
            });
        }
        Ok(())
    }

    /// Output `k` just computed into `y`: `lock-previous` (from `state`; without one, as on a
    /// first evaluation) and `lock-range`, the value to keep into `state`, and the value
    /// later Function terms read (fuzzylite's: NaN where it would be NaN).
    pub(super) fn finish(
        &self,
        k: usize,
        y: &mut f64,
        ev: &mut Evaluation,
        state: Option<&mut State>,
        ws: &mut Workspace,
    ) {
        let o = &self.outputs[k];
        // fuzzylite keeps the previous value only when no rule concluded on the output; an
        // empty set (zero area or height) or a formula's NaN is its defuzzifier's NaN.
        let fell = ev.no_rule_fired.contains(k);
        let nan = ev.undefined.contains(k) || ev.empty_output_set.contains(k);
        // What fuzzylite's value is: a number unless it is NaN or fell back to a `nan` default.
        let mut number = !nan && (!fell || o.default_given);
        if o.lock_previous
            && fell
            && let Some(p) = state.as_ref().and_then(|s| s.previous(k))
        {
            *y = p;
            ev.kept_previous.insert(k);
            number = true;
        }
        if o.lock_range {
            let (lo, hi) = (o.lo * o.unscale, o.hi * o.unscale);
            *y = y.clamp(lo, hi);
        }
        if o.lock_previous
            && number
            && let Some(s) = state
        {
            s.previous[k] = *y;
        }
        if self.reads_outputs {
            ws.seen[k] = if number { *y } else { f64::NAN };
        }
    }
}
