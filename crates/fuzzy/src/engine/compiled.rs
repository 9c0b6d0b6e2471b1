//! The compiled form of a system: what `Engine::new` builds, stage by stage, and `evaluate`
//! reads. Plain data; every index in it was checked when it was built.

use crate::defuzz::{OutputTerm, Strategy};
use crate::mf::{MembershipFunction, SugenoOutput};
use crate::options::EngineOptions;
use crate::quad::GaussLegendre;
use crate::system::{
    AggregationMethod, AndMethod, Defuzzifier, FuzzySystem, Hedge, ImplicationMethod, OrMethod,
    SystemType,
};

use super::workspace::Shape;

/// An input: its range, where its terms are in the membership buffer, its axis scale.
#[derive(Debug)]
pub(crate) struct CompiledInput {
    pub(crate) lo: f64,
    pub(crate) hi: f64,
    pub(crate) first: usize,
    pub(crate) count: usize,
    /// The axis the membership functions are evaluated on is x · scale (a power of two).
    pub(crate) scale: f64,
}

/// A rule: its antecedents `antecedents[start..end]`, weight and connection.
#[derive(Debug)]
pub(crate) struct CompiledRule {
    pub(crate) start: usize,
    pub(crate) end: usize,
    pub(crate) weight: f64,
    pub(crate) or: bool,
    /// A general premise: `premise_ops[program.0..program.1]` of the compiled rules, over
    /// its antecedents in order; empty for the flat AND or OR.
    pub(crate) program: (u32, u32),
}

/// A step of a general premise in postfix order (see [`crate::PremiseStep`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum PremiseOp {
    /// Push the degree of the rule's next antecedent.
    Push,
    And,
    Or,
}

/// Most degrees a general premise keeps at once while it is evaluated (a fixed stack, so
/// evaluation does not allocate; deeper premises are refused when the engine is built). A
/// rule read from text keeps at most two pending degrees per level of parentheses (an `or`'s
/// left side and an `and`'s) and the innermost one: 2 × 64 + 3 for the readers' 64 levels.
pub(crate) const PREMISE_STACK: usize = 132;

/// One antecedent: which membership degree (index into the workspace's `mu`), negated or not.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Antecedent {
    pub(crate) mu: usize,
    pub(crate) negate: bool,
    /// The hedges applied after `negate`, `hedges[h.0..h.1]` of the compiled rules.
    pub(crate) hedges: (u32, u32),
}

/// fuzzylite's hedges on the rules' firing strengths for one output (`then y is very A`).
#[derive(Debug, Default)]
pub(crate) struct ConsequentHedges {
    pool: Vec<Hedge>,
    /// Per rule: its hedges `pool[a..b]`, in the order they apply; empty when no rule has
    /// any for this output.
    by_rule: Vec<(u32, u32)>,
}

impl ConsequentHedges {
    /// The hedges of output `k` in `system`'s rules.
    pub(crate) fn new(system: &FuzzySystem, k: usize) -> Self {
        let lists = || system.rules.iter().map(|r| r.consequent_hedges.get(k));
        if lists().all(|h| h.is_none_or(Vec::is_empty)) {
            return Self::default();
        }
        let mut pool = Vec::new();
        let mut by_rule = Vec::with_capacity(system.rules.len());
        for h in lists() {
            let a = pool.len() as u32;
            pool.extend(h.into_iter().flatten());
            by_rule.push((a, pool.len() as u32));
        }
        Self { pool, by_rule }
    }

    pub(crate) fn is_empty(&self) -> bool {
        self.by_rule.is_empty()
    }

    /// Rule `r`'s firing strength `w` as it enters this output.
    #[inline]
    pub(crate) fn apply(&self, r: usize, w: f64) -> f64 {
        match self.by_rule.get(r) {
            None => w,
            Some(&(a, b)) => self.pool[a as usize..b as usize]
                .iter()
                .fold(w, |m, h| h.apply(m)),
        }
    }
}

/// What an output is made of, by system type.
#[derive(Debug)]
pub(crate) enum OutputKind {
    Mamdani {
        /// On the output's rescaled axis (see [`CompiledOutput::scale`]).
        terms: Vec<OutputTerm>,
        /// (rule, output term) for every rule with a non-zero consequent here, in rule order.
        cons: Vec<(usize, usize)>,
        /// Per rule: output term + 1, or 0 when the rule has no consequent here.
        by_rule: Vec<usize>,
        strategy: Strategy,
        hedges: ConsequentHedges,
    },
    Sugeno {
        terms: Vec<SugenoOutput>,
        /// Per rule: 0 = no consequent (rule output taken as 0, as MATLAB does), else term + 1.
        cons: Vec<usize>,
        hedges: ConsequentHedges,
    },
    /// A weighted-average (or weighted-sum) output of a Mamdani system, fuzzylite's way: a
    /// Takagi-Sugeno output of a hybrid engine or a Tsukamoto output. Averages over the rules
    /// that conclude on it only.
    Weighted {
        terms: Vec<WeightedTerm>,
        /// Per rule: 0 = no consequent here, else term + 1.
        cons: Vec<usize>,
    },
}

/// A term of a [`OutputKind::Weighted`] output.
#[derive(Debug)]
pub(crate) enum WeightedTerm {
    /// Takagi-Sugeno: the function's value at the inputs.
    Crisp(SugenoOutput),
    /// Tsukamoto: the x at which the (monotonic) term reaches the firing strength.
    Monotonic(MembershipFunction),
    /// fuzzylite's Function: its formula at the firing strength, the inputs and the outputs
    /// before this one (as fuzzylite sees them: NaN for a fallback to a `nan` default).
    Function(crate::function::Formula),
}

/// An output: its range on the rescaled axis, its default, and its kind.
#[derive(Debug)]
pub(crate) struct CompiledOutput {
    /// The range on the rescaled axis y · scale, where the strategy works.
    pub(crate) lo: f64,
    pub(crate) hi: f64,
    pub(crate) default: f64,
    /// Whether the default was given (else it is MATLAB's middle of the range, standing for
    /// fuzzylite's `nan`: such a fallback is no value to keep for `lock-previous`).
    pub(crate) default_given: bool,
    /// This output's defuzzifier (the system's unless the options give it its own).
    pub(crate) defuzz: Defuzzifier,
    /// fuzzylite's `lock-previous` and `lock-range` (see [`crate::OutputOptions`]).
    pub(crate) lock_previous: bool,
    pub(crate) lock_range: bool,
    /// Powers of two, scale · unscale = 1 (both 1 for all practical ranges).
    pub(crate) scale: f64,
    pub(crate) unscale: f64,
    pub(crate) kind: OutputKind,
}

impl CompiledOutput {
    /// The hedges its conclusions put on the rules' strengths, when it has any.
    pub(crate) fn consequent_hedges(&self) -> Option<&ConsequentHedges> {
        match &self.kind {
            OutputKind::Mamdani { hedges, .. } | OutputKind::Sugeno { hedges, .. }
                if !hedges.is_empty() =>
            {
                Some(hedges)
            }
            _ => None,
        }
    }
}

/// The validated method names.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Methods {
    pub(crate) and: AndMethod,
    pub(crate) or: OrMethod,
    pub(crate) imp: ImplicationMethod,
    pub(crate) agg: AggregationMethod,
    pub(crate) defuzz: Defuzzifier,
}

/// AND rules indexed by the terms of their first antecedents, so that rules with a zero
/// premise (most of a grid rule base) are skipped without being looked at.
#[derive(Debug)]
pub(crate) struct RuleIndex {
    /// Rules that can only fire when input 0's term t is active: AND rules whose first
    /// antecedent is term t of input 0 (not negated); `pivot[pivot_start[t]..pivot_start[t + 1]]`.
    pub(crate) pivot: Vec<usize>,
    pub(crate) pivot_start: Vec<usize>,
    /// AND rules whose first two antecedents are terms t of input 0 and u of input 1 (neither
    /// negated): `pairs[pairs_start[t·pair_n1 + u]..pairs_start[t·pair_n1 + u + 1]]`.
    pub(crate) pairs: Vec<usize>,
    pub(crate) pairs_start: Vec<usize>,
    /// Terms of input 1 in the pair table; 0 when there is no pair table (one input, or too
    /// many term pairs for a dense table: then those rules are in `pivot`).
    pub(crate) pair_n1: usize,
    /// The other rules, evaluated every time.
    pub(crate) always: Vec<usize>,
}

/// The consequents of every rule as slots of the membership buffer, for systems with an
/// output in some premise.
#[derive(Debug)]
pub(crate) struct Chain {
    /// The first output-term slot (the number of input terms).
    pub(crate) base: usize,
    /// All output-term slots (`base..base + slots`).
    pub(crate) slots: usize,
    /// Rule r adds its firing strength (through the hedges of its conclusion on output k) to
    /// the slots of `targets[start[r]..start[r + 1]]`, each (slot, k).
    pub(crate) targets: Vec<(usize, usize)>,
    pub(crate) start: Vec<usize>,
    /// How degrees of one term combine: the output's aggregation (Mamdani), a sum (Sugeno,
    /// whose outputs have none in fuzzylite).
    pub(crate) agg: AggregationMethod,
}

/// Everything an engine holds (shared by its clones behind an `Arc`).
#[derive(Debug)]
pub(crate) struct Compiled {
    pub(crate) system: FuzzySystem,
    pub(crate) options: EngineOptions,
    pub(crate) system_type: SystemType,
    pub(crate) methods: Methods,
    pub(crate) inputs: Vec<CompiledInput>,
    /// On each input's rescaled axis (see [`CompiledInput::scale`]).
    pub(crate) input_mfs: Vec<MembershipFunction>,
    /// Per input term: where it can be non-zero (an infinite interval when it can be anywhere).
    pub(crate) input_support: Vec<(f64, f64)>,
    pub(crate) rules: Vec<CompiledRule>,
    pub(crate) antecedents: Vec<Antecedent>,
    /// The steps of the rules' general premises (see [`CompiledRule::program`]).
    pub(crate) premise_ops: Vec<PremiseOp>,
    /// fuzzylite's hedges of the antecedents, in the order they apply.
    pub(crate) hedges: Vec<crate::system::Hedge>,
    pub(crate) index: RuleIndex,
    /// Whether fired rules must be taken in rule order (sum and probor aggregation, Sugeno).
    pub(crate) ordered: bool,
    /// The common two-input grid: a Mamdani system with min AND whose every rule ANDs a term of
    /// input 0 with a term of input 1 (neither negated), every output a chain (see
    /// `Strategy::Chain`). Firing then needs no antecedent loop and no candidate list.
    pub(crate) grid2: bool,
    /// Whether the activation method is `General` (nothing to do after firing).
    pub(crate) general: bool,
    /// The least strength at which a rule fires while firing: the firing threshold, or 0
    /// under Proportional activation (which applies it to its quotients).
    pub(crate) least_firing: f64,
    pub(crate) outputs: Vec<CompiledOutput>,
    /// Whether outputs are finished one by one as they are computed (`lock-previous`,
    /// `lock-range`, or Function terms reading earlier outputs); else evaluation skips it.
    pub(crate) per_output: bool,
    /// Whether some Function term reads outputs (then the workspace keeps their values).
    pub(crate) reads_outputs: bool,
    /// Rules reading outputs in their premises (fuzzylite's chained systems), else `None`.
    pub(crate) chain: Option<Chain>,
    pub(crate) gl: GaussLegendre,
    pub(crate) shape: Shape,
}
