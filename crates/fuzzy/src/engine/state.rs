//! What an engine carries from one evaluation to the next, kept apart from the engine (which
//! never changes) and the workspace (scratch): the values fuzzylite's `lock-previous`
//! outputs keep when nothing can be defuzzified.
//!
//! fuzzylite 6 remembers an output's last value when it is a number (not `nan`): a
//! defuzzified value, a kept one, or a default given as a number, after `lock-range`. This
//! engine's fallback to the middle of the range stands for fuzzylite's `nan` default and is
//! not remembered.

use crate::FuzzyError;
use crate::options::Evaluation;

use super::compiled::Compiled;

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

    /// `lock-previous` (from `state`; without one, as on a first evaluation) and `lock-range`
    /// on the outputs, then the values to keep into `state`.
    pub(super) fn lock(&self, outputs: &mut [f64], ev: &mut Evaluation, state: Option<&mut State>) {
        let fell = ev.no_rule_fired.union(ev.empty_output_set);
        let mut state = state;
        for (k, (y, o)) in outputs.iter_mut().zip(&self.outputs).enumerate() {
            let mut number = !fell.contains(k) || o.default_given;
            if o.lock_previous
                && fell.contains(k)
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
                && let Some(s) = state.as_deref_mut()
            {
                s.previous[k] = *y;
            }
        }
    }
}
