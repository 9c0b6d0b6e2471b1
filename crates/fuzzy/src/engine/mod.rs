//! The engine: a validated, compiled `FuzzySystem`, evaluated without allocation.
//!
//! [`Engine::new`] runs in stages, each in its own module: validate the system and the options
//! (`validate`), compile the inputs (`inputs`, on axes rescaled by `axis` where a range is
//! extreme), compile the rules and index them (`rules`), compile the outputs with their
//! defuzzification strategies (`outputs`). The result is plain data (`compiled`), read by
//! `evaluate` with the buffers of a [`Workspace`].

mod activation;
mod axis;
mod chained;
mod compiled;
mod evaluate;
mod inputs;
mod outputs;
mod rules;
mod state;
mod validate;
mod weighted;
mod workspace;

use std::sync::Arc;

use crate::FuzzyError;
use crate::defuzz::{GL_POINTS, Strategy};
use crate::options::{EngineOptions, Evaluation};
use crate::quad::GaussLegendre;
use crate::system::{Activation, AggregationMethod, AndMethod, FuzzySystem, SystemType};

use compiled::{Compiled, CompiledOutput, OutputKind, RuleIndex};
pub use state::State;
pub use workspace::Workspace;

/// Most inputs, and most outputs, a system may have (the [`crate::VarSet`] reports are 64-bit
/// masks).
pub const MAX_VARIABLES: usize = 64;

/// A fuzzy inference system compiled for evaluation: immutable, cheap to clone (shared),
/// `Send + Sync`. Build once with [`Engine::new`], then call [`Engine::evaluate`] with a
/// [`Workspace`] per thread.
#[derive(Debug, Clone)]
pub struct Engine {
    data: Arc<Compiled>,
}

impl Engine {
    /// Validate `system` and compile it. Checks variable counts, names, ranges, membership
    /// function types, parameter counts and constraints, rule arity, term indices, weights,
    /// method names and their fit with the system type, and the options. Errors about a
    /// system read from a .fis text name the line of the offending entry.
    pub fn new(system: &FuzzySystem, options: EngineOptions) -> Result<Engine, FuzzyError> {
        let methods = validate::system(system, &options)?;
        let (inputs, input_mfs) = inputs::compile(system)?;
        let rules::Compiled {
            rules,
            antecedents,
            hedges,
            premise_ops,
        } = rules::compile(system, &inputs)?;
        let index = RuleIndex::new(system, &inputs);
        let (outputs, mut shape) = outputs::compile(system, &options, &methods, input_mfs.len())?;
        let chain = compiled::Chain::new(system, input_mfs.len(), methods.agg);
        if let Some(c) = &chain {
            shape.mu += c.slots; // the outputs' term degrees, after the inputs'
        }
        // Only sum and probor aggregation and Sugeno sums depend on the order rules are taken in.
        // Weighted outputs sum in rule order too, and activation methods other than General
        // take the fired rules in rule order.
        let general = system.activation == Activation::General;
        if chain.is_some() && !general {
            // Chained premises read the degrees as the rules fire, before the activation
            // method picks among them; fuzzylite activates rule by rule. Not reproduced.
            return Err(FuzzyError::Unsupported {
                format: "the engine",
                what: "an activation method other than General in a chained system (an \
                       output in a premise)"
                    .into(),
            });
        }
        let ordered = system.system_type == SystemType::Sugeno
            || methods.agg != AggregationMethod::Max
            || !general
            || outputs
                .iter()
                .any(|o| matches!(o.kind, OutputKind::Weighted { .. }));
        let reads_outputs = outputs.iter().any(|o| match &o.kind {
            OutputKind::Weighted { terms, .. } => terms
                .iter()
                .any(|t| matches!(t, compiled::WeightedTerm::Function(f) if f.reads_outputs())),
            _ => false,
        });
        if reads_outputs {
            shape.seen = outputs.len();
        }
        let per_output = reads_outputs || outputs.iter().any(|o| o.lock_previous || o.lock_range);
        let grid2 = chain.is_none()
            && system.system_type == SystemType::Mamdani
            && system.inputs.len() == 2
            && methods.and == AndMethod::Min
            && index.pairs.len() == system.rules.len()
            && hedges.is_empty()
            && general
            && outputs.iter().all(is_chain);
        let least_firing = if system.activation == Activation::Proportional {
            0.0
        } else {
            options.firing_threshold
        };
        let input_support = input_mfs
            .iter()
            .map(|m| {
                m.zero_outside()
                    .unwrap_or((f64::NEG_INFINITY, f64::INFINITY))
            })
            .collect();
        Ok(Engine {
            data: Arc::new(Compiled {
                system: system.clone(),
                options,
                system_type: system.system_type,
                methods,
                inputs,
                input_support,
                input_mfs,
                rules,
                antecedents,
                premise_ops,
                hedges,
                index,
                ordered,
                grid2,
                general,
                least_firing,
                outputs,
                per_output,
                reads_outputs,
                chain,
                gl: GaussLegendre::new(GL_POINTS),
                shape,
            }),
        })
    }

    /// The system this engine was built from.
    pub fn system(&self) -> &FuzzySystem {
        &self.data.system
    }

    /// The options this engine was built with.
    pub fn options(&self) -> &EngineOptions {
        &self.data.options
    }

    pub fn num_inputs(&self) -> usize {
        self.data.inputs.len()
    }

    pub fn num_outputs(&self) -> usize {
        self.data.outputs.len()
    }

    /// Range of input `i`.
    pub fn input_range(&self, i: usize) -> [f64; 2] {
        self.data.system.inputs[i].range
    }

    /// Range of output `k`.
    pub fn output_range(&self, k: usize) -> [f64; 2] {
        self.data.system.outputs[k].range
    }

    /// Value output `k` takes when it falls back (no rule fired, or empty output set).
    pub fn output_default(&self, k: usize) -> f64 {
        self.data.outputs[k].default
    }

    /// Scratch buffers sized for this engine (and for its clones).
    pub fn workspace(&self) -> Workspace {
        Workspace::new(self.data.shape)
    }

    /// Evaluate the system at `inputs` (one value per input, in order) into `outputs` (one per
    /// output). Never allocates; never returns NaN: out-of-range inputs follow the
    /// [`crate::OutOfRange`] policy, outputs with nothing to defuzzify take their default, and
    /// both are reported in the returned [`Evaluation`]. Keeps nothing from one call to the
    /// next: a `lock-previous` output falls back as on a first evaluation (see
    /// [`Engine::evaluate_with`]).
    #[inline]
    pub fn evaluate(
        &self,
        inputs: &[f64],
        outputs: &mut [f64],
        ws: &mut Workspace,
    ) -> Result<Evaluation, FuzzyError> {
        self.data.evaluate(inputs, outputs, ws, None)
    }

    /// [`Engine::evaluate`] as one step of a sequence whose memory is `state` (made by
    /// [`Engine::state`]): a `lock-previous` output with nothing to defuzzify keeps the value
    /// it had (reported in [`Evaluation::kept_previous`]), and the values to keep are written
    /// back to `state`. The engine itself never changes.
    #[inline]
    pub fn evaluate_with(
        &self,
        inputs: &[f64],
        outputs: &mut [f64],
        ws: &mut Workspace,
        state: &mut State,
    ) -> Result<Evaluation, FuzzyError> {
        self.data.evaluate(inputs, outputs, ws, Some(state))
    }

    /// A fresh memory for [`Engine::evaluate_with`] (no value kept yet).
    pub fn state(&self) -> State {
        State::new(self.data.outputs.len())
    }

    /// Convenience for one-off use: allocates a workspace and the output vector.
    pub fn evaluate_once(&self, inputs: &[f64]) -> Result<(Vec<f64>, Evaluation), FuzzyError> {
        let mut ws = self.workspace();
        let mut out = vec![0.0; self.num_outputs()];
        let ev = self.evaluate(inputs, &mut out, &mut ws)?;
        Ok((out, ev))
    }

    /// The aggregated output set of output `k` at `y`, for the firing strengths of the last
    /// [`Engine::evaluate`] call on `ws` (used for plots and tests). Allocation-free.
    pub fn aggregate_at(&self, k: usize, y: f64, ws: &Workspace) -> f64 {
        self.data.aggregate_at(k, y, ws)
    }
}

/// Whether an output is integrated by the closed-form chain (see `Strategy::Chain`).
fn is_chain(o: &CompiledOutput) -> bool {
    matches!(
        &o.kind,
        OutputKind::Mamdani {
            strategy: Strategy::Chain { .. },
            ..
        }
    )
}

// Both are needed for use across the control loop's threads.
const _: () = {
    const fn assert_send_sync<T: Send + Sync + Clone>() {}
    assert_send_sync::<Engine>();
};
