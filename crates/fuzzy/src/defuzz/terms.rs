//! An output term, implication, aggregation and the context every strategy reads.

use crate::mf::MembershipFunction;
use crate::options::Maxima;
use crate::quad::GaussLegendre;
use crate::system::{AggregationMethod, Defuzzifier, ImplicationMethod};

/// A rule's firing strength `w` applied to a term's degree `m`.
#[inline]
pub(crate) fn implication(imp: ImplicationMethod, w: f64, m: f64) -> f64 {
    match imp {
        ImplicationMethod::Min => w.min(m),
        ImplicationMethod::Prod => w * m,
        imp => imp.t_norm().apply(w, m),
    }
}

/// `v` combined into the aggregate so far, `acc`.
#[inline]
pub(crate) fn aggregate(agg: AggregationMethod, acc: f64, v: f64) -> f64 {
    match agg {
        AggregationMethod::Max => acc.max(v),
        AggregationMethod::Sum => acc + v,
        AggregationMethod::ProbOr => acc + v - acc * v,
        agg => agg.s_norm().map_or(acc + v, |s| s.apply(acc, v)),
    }
}

/// What a strategy needs to know about the output it defuzzifies.
pub(crate) struct OutputContext<'a> {
    pub terms: &'a [OutputTerm],
    pub lo: f64,
    pub hi: f64,
    pub imp: ImplicationMethod,
    pub agg: AggregationMethod,
    pub defuzz: Defuzzifier,
    /// Whose mom, som and lom `defuzz` means.
    pub maxima: Maxima,
    pub gl: &'a GaussLegendre,
}

/// An output term as it enters implication: a membership function, possibly complemented
/// (a negated consequent uses `1 - mu` over the whole range, as MATLAB does).
#[derive(Debug, Clone)]
pub(crate) struct OutputTerm {
    pub mf: MembershipFunction,
    pub negate: bool,
}

impl OutputTerm {
    #[inline]
    pub fn eval(&self, y: f64) -> f64 {
        let v = self.mf.eval(y);
        if self.negate { 1.0 - v } else { v }
    }
}
