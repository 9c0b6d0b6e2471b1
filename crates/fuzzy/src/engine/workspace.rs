//! The scratch buffers of one evaluation, sized once per engine.

use crate::defuzz::Buffers;

/// Buffer sizes a workspace must have for a given engine.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub(crate) struct Shape {
    pub inputs: usize,
    pub mu: usize,
    pub rules: usize,
    pub terms: usize,
    pub contrib: usize,
    pub samples: usize,
    /// Samples of one term, for sampled outputs too large to tabulate.
    pub row: usize,
    pub splits: usize,
    pub quad: bool,
    /// Outputs whose values Function terms read (0 when none does).
    pub seen: usize,
}

/// Scratch buffers for [`crate::Engine::evaluate`], allocated once by
/// [`crate::Engine::workspace`].
#[derive(Debug, Clone)]
pub struct Workspace {
    pub(crate) shape: Shape,
    /// The inputs after the out-of-range policy.
    pub(crate) x: Vec<f64>,
    /// Every input term's membership degree, input by input.
    pub(crate) mu: Vec<f64>,
    /// Each rule's firing strength (0 for rules that did not fire).
    pub(crate) firing: Vec<f64>,
    /// Rules with a positive firing strength, in rule order.
    pub(crate) fired: Vec<usize>,
    /// Rules that may fire this time, in rule order.
    pub(crate) candidates: Vec<usize>,
    /// The defuzzification buffers.
    pub(crate) out: Buffers,
    /// The outputs so far as fuzzylite sees them, for Function terms that read them.
    pub(crate) seen: Vec<f64>,
}

impl Workspace {
    /// Each rule's firing strength (weight × premise degree, after the activation method) in
    /// the last evaluation on this workspace, 0 for the rules that did not fire.
    pub fn firing_strengths(&self) -> &[f64] {
        &self.firing
    }

    pub(crate) fn new(s: Shape) -> Self {
        Workspace {
            shape: s,
            x: vec![0.0; s.inputs],
            mu: vec![0.0; s.mu],
            firing: vec![0.0; s.rules],
            fired: Vec::with_capacity(s.rules),
            candidates: Vec::with_capacity(s.rules),
            out: Buffers::new(s.terms, s.contrib, s.samples, s.row, s.splits, s.quad),
            seen: vec![f64::NAN; s.seen],
        }
    }
}
