//! Defuzzification, one module per strategy (as fuzzylite keeps `fl/defuzzifier/`):
//!
//! * `chain`: the closed-form centroid of a chain of clipped trapezoids;
//! * `sampled`: MATLAB's and fuzzylite's grids;
//! * `linear`: exact integration of piecewise-linear aggregates;
//! * `quadrature`: adaptive Gauss–Legendre for everything else;
//! * `maxima`: the set where an aggregate is maximal (mom, som, lom), shared by the last two;
//! * `weighted`: the Sugeno weighted sum.
//!
//! `terms` holds what they share (output terms, implication, aggregation, the context);
//! [`Strategy`] chooses one per output when the engine is built and dispatches to it. Every
//! strategy runs on the buffers of [`Buffers`], sized once per engine.

mod chain;
mod linear;
mod maxima;
mod quadrature;
mod sampled;
mod terms;
pub(crate) mod weighted;

pub(crate) use chain::chain_centroid;
use chain::{Trapezoid, chain};
pub(crate) use terms::{OutputContext, OutputTerm, aggregate, implication};

use crate::options::{MAX_TABLE_ENTRIES, Resolution};
use crate::system::{AggregationMethod, Defuzzifier, ImplicationMethod};
use linear::{Grid, Line};
use quadrature::{KINK_SAMPLES, QuadBuffers};

/// Gauss–Legendre points per panel: exact for polynomials up to degree 19, so a probor
/// aggregate of up to 18 piecewise-linear sets integrates exactly on each panel.
pub(crate) const GL_POINTS: usize = 10;

#[derive(Debug)]
pub(crate) enum Strategy {
    /// The aggregate on a fixed grid; `table[p * n + i]` is output term p at `xs[i]` (`None`
    /// when that table would exceed [`MAX_TABLE_ENTRIES`]: then the terms are evaluated at
    /// `xs` each time, giving the same numbers).
    Sampled {
        lo: f64,
        step: f64,
        offset: f64,
        xs: Vec<f64>,
        table: Option<Vec<f64>>,
    },
    /// Closed-form integration of a piecewise-linear aggregate; `seg[p * (K - 1) + i]` holds
    /// output term p's values at the ends of knot interval i. With a `grid`, the centroid
    /// of the aggregate sampled on that grid, summed piece by piece in closed form (a
    /// continuous aggregate only): the same number as `Sampled` up to rounding, in
    /// O(pieces) instead of O(samples × terms).
    Linear {
        knots: Vec<f64>,
        seg: Vec<(f64, f64)>,
        support: Vec<(usize, usize)>,
        grid: Option<Grid>,
    },
    /// Exact centroid of max-aggregated, min-clipped trapezoids that form a chain: sorted, each
    /// overlapping only its neighbours and only on their flanks (the usual evenly spaced
    /// triangles). Then ∫max = Σ∫C_t − Σ∫min(C_t, C_t+1), every term in closed form, O(terms)
    /// with no sorting or splitting. `order` lists terms-terms by position.
    Chain {
        traps: Vec<Trapezoid>,
        order: Vec<usize>,
    },
    /// Adaptive Gauss–Legendre between knots (and, for piecewise-linear terms, clip points).
    Quadrature {
        knots: Vec<f64>,
        seg: Option<Vec<(f64, f64)>>,
    },
}

/// Most split points adaptive quadrature keeps per evaluation (its sample buffer for
/// mom/som/lom is about nine times as long).
pub(crate) const MAX_SPLITS: usize = 1 << 20;

/// A table the engine will not build: what it is for and how many entries it needs (`None`:
/// more than `usize` counts).
pub(crate) struct TooLarge {
    pub what: String,
    pub needed: Option<usize>,
}

fn knots(terms: &[OutputTerm], lo: f64, hi: f64) -> Vec<f64> {
    let mut k = vec![lo, hi];
    let mut buf = Vec::new();
    for p in terms {
        buf.clear();
        p.mf.knots(&mut buf);
        k.extend(buf.iter().copied().filter(|&x| x > lo && x < hi));
    }
    k.sort_by(f64::total_cmp);
    k.dedup();
    k
}

/// Every terms-term's linear piece on every knot interval, if all are piecewise linear.
fn seg_table(terms: &[OutputTerm], knots: &[f64]) -> Result<Option<Vec<(f64, f64)>>, TooLarge> {
    if !terms.iter().all(|p| p.mf.is_piecewise_linear()) {
        return Ok(None);
    }
    let nseg = knots.len() - 1;
    let needed = terms.len().checked_mul(nseg);
    if needed.is_none_or(|n| n > MAX_TABLE_ENTRIES) {
        return Err(TooLarge {
            what: format!(
                "exact integration of {} terms over {nseg} knot intervals",
                terms.len()
            ),
            needed,
        });
    }
    let mut seg = Vec::with_capacity(terms.len() * nseg);
    for p in terms {
        for w in knots.windows(2) {
            let Some((u, v)) = p.mf.linear_piece(w[0], w[1]) else {
                return Ok(None);
            };
            seg.push(if p.negate { (1.0 - u, 1.0 - v) } else { (u, v) });
        }
    }
    Ok(Some(seg))
}

/// Knot intervals where each terms-term is non-zero (first, last + 1).
fn supports(seg: &[(f64, f64)], n_terms: usize, nseg: usize) -> Vec<(usize, usize)> {
    (0..n_terms)
        .map(|p| {
            let row = &seg[p * nseg..(p + 1) * nseg];
            let nz = |s: &(f64, f64)| s.0 > 0.0 || s.1 > 0.0;
            match (row.iter().position(nz), row.iter().rposition(nz)) {
                (Some(f), Some(l)) => (f, l + 1),
                _ => (0, 0),
            }
        })
        .collect()
}

/// Whether the closed form of `linear` knows the methods: min and prod implication, max and
/// sum aggregation.
fn linear_methods(imp: ImplicationMethod, agg: AggregationMethod) -> bool {
    matches!(imp, ImplicationMethod::Min | ImplicationMethod::Prod)
        && matches!(agg, AggregationMethod::Max | AggregationMethod::Sum)
}

/// Below this many grid points per output term, min implication with max aggregation is
/// faster sampled (a vectorised loop over the tabulated terms) than walked piece by piece:
/// counted with callgrind, the paper's system at `midpoint:100` (7 terms, 14 per term)
/// takes 6 900 instructions sampled and 7 600 walked, fuzzylite's SimpleDimmer at
/// `midpoint:200` (3 terms, 67 per term) 2 900 and 1 800. Other methods sample one point
/// at a time and always lose.
const GRID_PER_TERM: usize = 32;

/// The sampled centroid on `grid` summed in closed form (see `Strategy::Linear`), for the
/// centroid with methods the closed form knows, when every term is piecewise linear and
/// continuous on [lo, hi] (at a jump a grid point's value would depend on which side it is
/// taken from) and the walk is the faster (see [`GRID_PER_TERM`]). `None` (sample as usual)
/// otherwise, and when the knot table would be too large.
fn grid_linear(
    terms: &[OutputTerm],
    (lo, hi): (f64, f64),
    grid: Grid,
    (imp, agg, defuzz): (ImplicationMethod, AggregationMethod, Defuzzifier),
) -> Option<Strategy> {
    let vectorised = (imp, agg) == (ImplicationMethod::Min, AggregationMethod::Max);
    if !linear_methods(imp, agg)
        || defuzz != Defuzzifier::Centroid
        || (vectorised && grid.n < GRID_PER_TERM * terms.len())
    {
        return None;
    }
    let knots = knots(terms, lo, hi);
    let seg = seg_table(terms, &knots).ok()??;
    let nseg = knots.len().checked_sub(1).filter(|&n| n > 0)?;
    let continuous = seg
        .chunks(nseg)
        .all(|row| row.windows(2).all(|w| (w[0].1 - w[1].0).abs() <= 1e-12));
    if !continuous {
        return None;
    }
    let support = supports(&seg, terms.len(), nseg);
    Some(Strategy::Linear {
        knots,
        seg,
        support,
        grid: Some(grid),
    })
}

impl Strategy {
    pub fn build(
        terms: &[OutputTerm],
        lo: f64,
        hi: f64,
        resolution: Resolution,
        (imp, agg, defuzz): (ImplicationMethod, AggregationMethod, Defuzzifier),
    ) -> Result<Self, TooLarge> {
        let sampled = |n: usize, step: f64, offset: f64| {
            let xs: Vec<f64> = (0..n).map(|i| lo + step * (i as f64 + offset)).collect();
            let table = n
                .checked_mul(terms.len())
                .filter(|&entries| entries <= MAX_TABLE_ENTRIES)
                .map(|entries| {
                    let mut table = Vec::with_capacity(entries);
                    for p in terms {
                        table.extend(xs.iter().map(|&x| p.eval(x)));
                    }
                    table
                });
            Strategy::Sampled {
                lo,
                step,
                offset,
                xs,
                table,
            }
        };
        Ok(match resolution {
            // x_i = lo + i (hi - lo) / (N - 1), as evalfis computes it.
            Resolution::Matlab(n) => sampled(n, (hi - lo) / (n as f64 - 1.0), 0.0),
            Resolution::Midpoint(n) => {
                let grid = Grid {
                    lo,
                    step: (hi - lo) / n as f64,
                    offset: 0.5,
                    n,
                };
                grid_linear(terms, (lo, hi), grid, (imp, agg, defuzz))
                    .unwrap_or_else(|| sampled(n, grid.step, grid.offset))
            }
            Resolution::Exact => {
                if (imp, agg, defuzz)
                    == (
                        ImplicationMethod::Min,
                        AggregationMethod::Max,
                        Defuzzifier::Centroid,
                    )
                    && let Some((traps, order)) = chain(terms, lo, hi)
                {
                    return Ok(Strategy::Chain { traps, order });
                }
                let knots = knots(terms, lo, hi);
                match seg_table(terms, &knots)? {
                    Some(seg) if linear_methods(imp, agg) => {
                        let support = supports(&seg, terms.len(), knots.len() - 1);
                        Strategy::Linear {
                            knots,
                            seg,
                            support,
                            grid: None,
                        }
                    }
                    seg => Strategy::Quadrature { knots, seg },
                }
            }
        })
    }

    pub fn samples(&self) -> usize {
        match self {
            Self::Sampled { xs, .. } => xs.len(),
            _ => 0,
        }
    }

    /// Length of the buffer for one term's samples (sampled outputs without a table).
    pub fn row(&self) -> usize {
        match self {
            Self::Sampled {
                xs, table: None, ..
            } => xs.len(),
            _ => 0,
        }
    }

    /// Split points needed at most per evaluation, given the contribution count (`None`: more
    /// than `usize` counts).
    pub fn splits(&self, contrib: usize) -> Option<usize> {
        match self {
            Self::Sampled { .. } | Self::Chain { .. } => Some(0),
            Self::Linear { .. } => Some(contrib),
            Self::Quadrature { knots, seg } => {
                let k = knots.len();
                let per_knot = if seg.is_some() {
                    Some(contrib)
                } else {
                    contrib.checked_add(1)?.checked_mul(KINK_SAMPLES)
                };
                per_knot?.checked_mul(k)?.checked_add(k)
            }
        }
    }

    pub fn is_quadrature(&self) -> bool {
        matches!(self, Self::Quadrature { .. })
    }

    /// Defuzzify the contributions in `b.contrib`. `None`: the output set is empty.
    pub fn defuzzify(&self, ctx: &OutputContext<'_>, b: &mut Buffers) -> Option<f64> {
        let contrib = &b.contrib;
        let y = match self {
            Self::Sampled {
                lo,
                step,
                offset,
                xs,
                table,
            } => {
                let grid = (*lo, *step, *offset);
                sampled::defuzzify(
                    ctx,
                    contrib,
                    &mut b.agg,
                    &mut b.row,
                    grid,
                    xs,
                    table.as_deref(),
                )
            }
            Self::Linear {
                knots,
                seg,
                support,
                grid,
            } => {
                let buffers = (&mut b.lines, &mut b.splits);
                linear::defuzzify((ctx, contrib), buffers, (knots, seg, support), *grid)
            }
            Self::Chain { traps, order } => chain_centroid(traps, order, &b.levels),
            Self::Quadrature { knots, seg } => {
                let (splits, quad) = (&mut b.splits, &mut b.quad);
                quadrature::defuzzify(ctx, contrib, splits, quad, knots, seg.as_deref())
            }
        }?;
        // Rounding can only push a centroid a few ulps past the range; keep it inside.
        Some(y.clamp(ctx.lo, ctx.hi))
    }
}

/// The buffers of defuzzification, part of the engine's workspace.
#[derive(Debug, Clone)]
pub(crate) struct Buffers {
    /// Per output term: the largest firing strength of its rules (max aggregation).
    pub levels: Vec<f64>,
    /// (firing strength, output term) of every contribution to the output set.
    pub contrib: Vec<(f64, usize)>,
    /// The aggregate at the sample points (sampled strategies).
    agg: Vec<f64>,
    /// One term's samples, for sampled outputs too large to tabulate.
    row: Vec<f64>,
    /// Split points of the exact and quadrature strategies.
    splits: Vec<f64>,
    /// The contributions on one knot interval (exact strategy).
    lines: Vec<Line>,
    quad: QuadBuffers,
}

impl Buffers {
    /// Buffers for `terms` output terms, `contrib` contributions, `samples` sample points,
    /// a term row of `row` samples and `splits` split points; `quad` if any output uses
    /// adaptive quadrature.
    pub fn new(
        terms: usize,
        contrib: usize,
        samples: usize,
        row: usize,
        splits: usize,
        quad: bool,
    ) -> Self {
        Buffers {
            levels: vec![0.0; terms],
            contrib: Vec::with_capacity(contrib),
            agg: vec![0.0; samples],
            row: vec![0.0; row],
            splits: Vec::with_capacity(splits),
            lines: Vec::with_capacity(contrib),
            quad: QuadBuffers::new(quad, splits),
        }
    }
}
