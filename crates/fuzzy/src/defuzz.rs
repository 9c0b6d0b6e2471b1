//! Defuzzification of Mamdani outputs: sampled (MATLAB's and fuzzylite's grids), exact
//! piecewise-linear, and adaptive quadrature. Everything here runs on workspace buffers.

use crate::engine::{MAX_TABLE_ENTRIES, Pseudo, Workspace};
use crate::options::Resolution;
use crate::quad::GaussLegendre;
use crate::system::{AggregationMethod, Defuzzifier, ImplicationMethod};

/// Gauss–Legendre points per panel: exact for polynomials up to degree 19, so a probor
/// aggregate of up to 18 piecewise-linear sets integrates exactly on each panel.
pub(crate) const GL_POINTS: usize = 10;
/// Bound on accepted quadrature panels per output and evaluation (keeps the worst case bounded).
const QUAD_MAX_PANELS: usize = 4096;
/// Bound on panel halvings.
const QUAD_MAX_DEPTH: u32 = 48;
/// Halvings always made, so that a lucky agreement of two coarse estimates is not trusted.
const QUAD_MIN_DEPTH: u32 = 2;
/// Samples used to locate the maximum of a non-piecewise-linear aggregate (mom/som/lom).
const MAXSET_SAMPLES: usize = 2048;
const MAX_PEAKS: usize = 64;

#[inline]
pub(crate) fn implication(imp: ImplicationMethod, w: f64, m: f64) -> f64 {
    match imp {
        ImplicationMethod::Min => w.min(m),
        ImplicationMethod::Prod => w * m,
    }
}

#[inline]
pub(crate) fn aggregate(agg: AggregationMethod, acc: f64, v: f64) -> f64 {
    match agg {
        AggregationMethod::Max => acc.max(v),
        AggregationMethod::Sum => acc + v,
        AggregationMethod::ProbOr => acc + v - acc * v,
    }
}

/// One rule's (or one term's) contribution on a knot interval, in the interval's local
/// coordinate t in [0, 1]: `min(u + (v - u) t, cap)`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Line {
    u: f64,
    v: f64,
    cap: f64,
}

impl Line {
    /// Values at `ta` and `tb`, for a sub-interval that lies on one side of the clip point.
    /// The side is decided at the midpoint, not from the (rounded) clip parameter, so that a
    /// clip point that rounds onto an interval end cannot turn a flat top into a slope.
    #[inline]
    fn on(&self, ta: f64, tb: f64) -> (f64, f64) {
        let lin = |t: f64| self.u + (self.v - self.u) * t;
        if self.cap.is_finite() && lin(0.5 * (ta + tb)) >= self.cap {
            (self.cap, self.cap)
        } else {
            (lin(ta).min(self.cap), lin(tb).min(self.cap))
        }
    }
}

pub(crate) struct Ctx<'a> {
    pub pseudo: &'a [Pseudo],
    pub lo: f64,
    pub hi: f64,
    pub imp: ImplicationMethod,
    pub agg: AggregationMethod,
    pub defuzz: Defuzzifier,
    pub gl: &'a GaussLegendre,
}

#[derive(Debug)]
pub(crate) enum Strategy {
    /// The aggregate on a fixed grid; `table[p * n + i]` is pseudo-term p at `xs[i]` (`None`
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
    /// pseudo-term p's values at the ends of knot interval i.
    Linear {
        knots: Vec<f64>,
        seg: Vec<(f64, f64)>,
        support: Vec<(usize, usize)>,
    },
    /// Exact centroid of max-aggregated, min-clipped trapezoids that form a chain: sorted, each
    /// overlapping only its neighbours and only on their flanks (the usual evenly spaced
    /// triangles). Then ∫max = Σ∫C_t − Σ∫min(C_t, C_t+1), every term in closed form, O(terms)
    /// with no sorting or splitting. `order` lists pseudo-terms by position.
    Chain { traps: Vec<Trap>, order: Vec<usize> },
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

fn knots(pseudo: &[Pseudo], lo: f64, hi: f64) -> Vec<f64> {
    let mut k = vec![lo, hi];
    let mut buf = Vec::new();
    for p in pseudo {
        buf.clear();
        p.mf.knots(&mut buf);
        k.extend(buf.iter().copied().filter(|&x| x > lo && x < hi));
    }
    k.sort_by(f64::total_cmp);
    k.dedup();
    k
}

/// Every pseudo-term's linear piece on every knot interval, if all are piecewise linear.
fn seg_table(pseudo: &[Pseudo], knots: &[f64]) -> Result<Option<Vec<(f64, f64)>>, TooLarge> {
    if !pseudo.iter().all(|p| p.mf.is_piecewise_linear()) {
        return Ok(None);
    }
    let nseg = knots.len() - 1;
    let needed = pseudo.len().checked_mul(nseg);
    if needed.is_none_or(|n| n > MAX_TABLE_ENTRIES) {
        return Err(TooLarge {
            what: format!(
                "exact integration of {} terms over {nseg} knot intervals",
                pseudo.len()
            ),
            needed,
        });
    }
    let mut seg = Vec::with_capacity(pseudo.len() * nseg);
    for p in pseudo {
        for w in knots.windows(2) {
            let Some((u, v)) = p.mf.linear_piece(w[0], w[1]) else {
                return Ok(None);
            };
            seg.push(if p.negate { (1.0 - u, 1.0 - v) } else { (u, v) });
        }
    }
    Ok(Some(seg))
}

/// Knot intervals where each pseudo-term is non-zero (first, last + 1).
fn supports(seg: &[(f64, f64)], n_pseudo: usize, nseg: usize) -> Vec<(usize, usize)> {
    (0..n_pseudo)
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

impl Strategy {
    pub fn build(
        pseudo: &[Pseudo],
        lo: f64,
        hi: f64,
        resolution: Resolution,
        (imp, agg, defuzz): (ImplicationMethod, AggregationMethod, Defuzzifier),
    ) -> Result<Self, TooLarge> {
        let sampled = |n: usize, step: f64, offset: f64| {
            let xs: Vec<f64> = (0..n).map(|i| lo + step * (i as f64 + offset)).collect();
            let table = n
                .checked_mul(pseudo.len())
                .filter(|&entries| entries <= MAX_TABLE_ENTRIES)
                .map(|entries| {
                    let mut table = Vec::with_capacity(entries);
                    for p in pseudo {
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
            Resolution::Midpoint(n) => sampled(n, (hi - lo) / n as f64, 0.5),
            Resolution::Exact => {
                if (imp, agg, defuzz)
                    == (
                        ImplicationMethod::Min,
                        AggregationMethod::Max,
                        Defuzzifier::Centroid,
                    )
                    && let Some((traps, order)) = chain(pseudo, lo, hi)
                {
                    return Ok(Strategy::Chain { traps, order });
                }
                let knots = knots(pseudo, lo, hi);
                match seg_table(pseudo, &knots)? {
                    Some(seg) if agg != AggregationMethod::ProbOr => {
                        let support = supports(&seg, pseudo.len(), knots.len() - 1);
                        Strategy::Linear {
                            knots,
                            seg,
                            support,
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

    /// Defuzzify the contributions in `ws.contrib`. `None`: the output set is empty.
    pub fn defuzzify(&self, ctx: &Ctx<'_>, ws: &mut Workspace) -> Option<f64> {
        let y = match self {
            Self::Sampled {
                lo,
                step,
                offset,
                xs,
                table,
            } => sampled(ctx, ws, (*lo, *step, *offset), xs, table.as_deref()),
            Self::Linear {
                knots,
                seg,
                support,
            } => linear(ctx, ws, knots, seg, support),
            Self::Chain { traps, order } => chain_centroid(traps, order, &ws.levels),
            Self::Quadrature { knots, seg } => quadrature(ctx, ws, knots, seg.as_deref()),
        }?;
        // Rounding can only push a centroid a few ulps past the range; keep it inside.
        Some(y.clamp(ctx.lo, ctx.hi))
    }
}

// ---------------------------------------------------------------- chains of trapezoids

/// A unit-height trapezoid a ≤ b ≤ c ≤ d with a < d (trimf is b = c).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Trap {
    a: f64,
    b: f64,
    c: f64,
    d: f64,
}

/// The trapezoids of `pseudo` in position order, if they form a chain inside [lo, hi].
fn chain(pseudo: &[Pseudo], lo: f64, hi: f64) -> Option<(Vec<Trap>, Vec<usize>)> {
    use crate::mf::MembershipFunction as M;
    let traps: Vec<Trap> = pseudo
        .iter()
        .map(|p| {
            let t = match (p.negate, p.mf) {
                (false, M::Triangular { a, b, c }) => Trap { a, b, c: b, d: c },
                (false, M::Trapezoidal { a, b, c, d }) if b <= c => Trap { a, b, c, d },
                _ => return None,
            };
            (t.a < t.d && t.a >= lo && t.d <= hi).then_some(t)
        })
        .collect::<Option<_>>()?;
    let mut order: Vec<usize> = (0..traps.len()).collect();
    order.sort_by(|&i, &j| {
        traps[i]
            .a
            .total_cmp(&traps[j].a)
            .then(traps[i].d.total_cmp(&traps[j].d))
    });
    for w in order.windows(2) {
        let (p, q) = (traps[w[0]], traps[w[1]]);
        // Neighbours are disjoint, or meet only where p falls and q rises.
        if !(p.d <= q.a || (p.c <= q.a && p.d <= q.b)) {
            return None;
        }
    }
    for w in order.windows(3) {
        if traps[w[0]].d > traps[w[2]].a {
            return None; // three terms overlap somewhere
        }
    }
    Some((traps, order))
}

/// Twice the area and six times the first moment of a trapezoid with base [x0, x3] at height 0
/// and top [x1, x2] at height h (x0 ≤ x1 ≤ x2 ≤ x3): the three segments of the polyline, with
/// ∫ over a segment (u, f) → (v, g) being (v − u)(f + g)/2 and of y, (v − u)(u(2f + g) + v(f + 2g))/6.
/// The factors 2 and 6 are divided out once, in [`chain_centroid`].
#[inline(always)]
fn trapezoid(x0: f64, x1: f64, x2: f64, x3: f64, h: f64) -> (f64, f64) {
    let (d1, d2, d3) = (x1 - x0, x2 - x1, x3 - x2);
    let area2 = h * (d1 + 2.0 * d2 + d3);
    let moment6 = h * (d1 * (x0 + 2.0 * x1) + 3.0 * d2 * (x1 + x2) + d3 * (2.0 * x2 + x3));
    (area2, moment6)
}

/// 2∫ and 6∫y of min(α, t(y)) over the trapezoid's support.
#[inline(always)]
fn clipped(t: Trap, alpha: f64) -> (f64, f64) {
    trapezoid(
        t.a,
        t.a + alpha * (t.b - t.a),
        t.d - alpha * (t.d - t.c),
        t.d,
        alpha,
    )
}

/// 2∫ and 6∫y of min(m, p's falling flank, q's rising flank) where they overlap.
#[inline(always)]
fn overlap(p: Trap, q: Trap, m: f64) -> (f64, f64) {
    let (l, r) = (q.a, p.d);
    if r <= l {
        return (0.0, 0.0);
    }
    // On [l, r] both flanks are straight with positive width (see `chain`): a tent with its
    // peak where they cross, cut flat at m when m is lower.
    let (wp, wq) = (p.d - p.c, q.b - q.a);
    let top = (r - l) / (wp + wq);
    if m >= top {
        let peak = l + top * wq;
        trapezoid(l, peak, peak, r, top)
    } else {
        trapezoid(l, l + m * wq, r - m * wp, r, m)
    }
}

/// Centroid of max_t min(α_t, t(y)) for a chain, α_t = `levels[t]`; `None` if the set is empty.
pub(crate) fn chain_centroid(traps: &[Trap], order: &[usize], levels: &[f64]) -> Option<f64> {
    let (mut area, mut moment) = (0.0, 0.0);
    // The previous term in position order and its level (0: inactive, so no overlap).
    let (mut prev, mut prev_alpha) = (traps[order[0]], 0.0f64);
    for &p in order {
        let (t, alpha) = (traps[p], levels[p]);
        if alpha > 0.0 {
            let (a, m) = clipped(t, alpha);
            area += a;
            moment += m;
            if prev_alpha > 0.0 {
                // max(u, v) = u + v − min(u, v) where neighbours overlap.
                let (a, m) = overlap(prev, t, prev_alpha.min(alpha));
                area -= a;
                moment -= m;
            }
        }
        (prev, prev_alpha) = (t, alpha);
    }
    // area = area2 / 2, moment = moment6 / 6.
    (area > 0.0).then(|| moment / (3.0 * area))
}

// ---------------------------------------------------------------- sampled (evalfis / fuzzylite)

/// The aggregate at the sample points `xs`, into `ws.agg`: each contribution's term from the
/// table, or evaluated into `ws.row` when there is none.
fn aggregate_samples(ctx: &Ctx<'_>, ws: &mut Workspace, xs: &[f64], table: Option<&[f64]>) {
    let n = xs.len();
    let a = &mut ws.agg[..n];
    a.fill(0.0);
    for &(w, p) in &ws.contrib {
        let row = match table {
            Some(table) => &table[p * n..(p + 1) * n],
            None => {
                let row = &mut ws.row[..n];
                for (r, &x) in row.iter_mut().zip(xs) {
                    *r = ctx.pseudo[p].eval(x);
                }
                row
            }
        };
        match (ctx.imp, ctx.agg) {
            (ImplicationMethod::Min, AggregationMethod::Max) => {
                // Written as comparisons (no NaN can occur) so that the loop vectorises.
                for (s, &m) in a.iter_mut().zip(row) {
                    let v = if m < w { m } else { w };
                    *s = if v > *s { v } else { *s };
                }
            }
            (imp, agg) => {
                for (s, &m) in a.iter_mut().zip(row) {
                    *s = aggregate(agg, *s, implication(imp, w, m));
                }
            }
        }
    }
}

fn sampled(
    ctx: &Ctx<'_>,
    ws: &mut Workspace,
    (lo, step, offset): (f64, f64, f64),
    xs: &[f64],
    table: Option<&[f64]>,
) -> Option<f64> {
    let n = xs.len();
    aggregate_samples(ctx, ws, xs, table);
    let a = &ws.agg[..n];
    match ctx.defuzz {
        Defuzzifier::Centroid => {
            let (mut total, mut sum) = (0.0, 0.0);
            for (&m, &x) in a.iter().zip(xs) {
                total += m;
                sum += m * x;
            }
            (total != 0.0).then(|| sum / total)
        }
        Defuzzifier::Bisector => {
            let area: f64 = a.iter().sum();
            if area == 0.0 {
                return None;
            }
            let mut sub = 0.0;
            for (&m, &x) in a.iter().zip(xs) {
                sub += m;
                if sub >= area / 2.0 {
                    return Some(x);
                }
            }
            Some(xs[n - 1])
        }
        Defuzzifier::MeanOfMaximum => {
            let top = a.iter().copied().fold(0.0, f64::max);
            if top <= 0.0 {
                return None;
            }
            let (mut sum, mut count) = (0.0, 0.0);
            for (i, &m) in a.iter().enumerate() {
                if m == top {
                    sum += i as f64;
                    count += 1.0;
                }
            }
            Some(lo + step * (sum / count + offset))
        }
        Defuzzifier::SmallestOfMaximum | Defuzzifier::LargestOfMaximum => {
            let top = a.iter().copied().fold(0.0, f64::max);
            if top <= 0.0 {
                return None;
            }
            let smallest = ctx.defuzz == Defuzzifier::SmallestOfMaximum;
            // By magnitude, first one wins ties: MATLAB's definition.
            let mut best: Option<f64> = None;
            for (&m, &x) in a.iter().zip(xs) {
                if m == top {
                    let better = match best {
                        None => true,
                        Some(b) if smallest => x.abs() < b.abs(),
                        Some(b) => x.abs() > b.abs(),
                    };
                    if better {
                        best = Some(x);
                    }
                }
            }
            best
        }
        Defuzzifier::WeightedAverage | Defuzzifier::WeightedSum => {
            unreachable!("Sugeno defuzzifier on a Mamdani output")
        }
    }
}

// ---------------------------------------------------------------- the set where the aggregate peaks

/// Accumulates the set where the aggregate attains its maximum (intervals and points) and
/// answers mom, som and lom on it. som/lom pick by magnitude, ties to the smaller x (MATLAB).
#[derive(Debug, Clone, Copy)]
pub(crate) struct MaxSet {
    len: f64,
    wsum: f64,
    npts: f64,
    psum: f64,
    last_pt: f64,
    som: Option<f64>,
    lom: Option<f64>,
}

impl MaxSet {
    fn new() -> Self {
        Self {
            len: 0.0,
            wsum: 0.0,
            npts: 0.0,
            psum: 0.0,
            last_pt: f64::NAN,
            som: None,
            lom: None,
        }
    }

    fn candidate(&mut self, near: f64, far_l: f64, far_r: f64) {
        if self
            .som
            .is_none_or(|s| near.abs() < s.abs() || (near.abs() == s.abs() && near < s))
        {
            self.som = Some(near);
        }
        for far in [far_l, far_r] {
            if self
                .lom
                .is_none_or(|s| far.abs() > s.abs() || (far.abs() == s.abs() && far < s))
            {
                self.lom = Some(far);
            }
        }
    }

    fn interval(&mut self, l: f64, r: f64) {
        if r <= l {
            return self.point(l);
        }
        self.len += r - l;
        self.wsum += (r - l) * 0.5 * (l + r);
        let near = if l <= 0.0 && 0.0 <= r {
            0.0
        } else if r < 0.0 {
            r
        } else {
            l
        };
        self.candidate(near, l, r);
    }

    fn point(&mut self, x: f64) {
        if x != self.last_pt {
            self.npts += 1.0;
            self.psum += x;
            self.last_pt = x;
        }
        self.candidate(x, x, x);
    }

    fn result(&self, defuzz: Defuzzifier) -> Option<f64> {
        match defuzz {
            Defuzzifier::MeanOfMaximum => {
                if self.len > 0.0 {
                    Some(self.wsum / self.len)
                } else if self.npts > 0.0 {
                    Some(self.psum / self.npts)
                } else {
                    None
                }
            }
            Defuzzifier::SmallestOfMaximum => self.som,
            _ => self.lom,
        }
    }
}

// ---------------------------------------------------------------- exact, piecewise linear

trait Sink {
    /// A linear piece from (x0, f0) to (x1, f1). Return false to stop.
    fn piece(&mut self, x0: f64, x1: f64, f0: f64, f1: f64) -> bool;
}

struct AreaMoment {
    area: f64,
    moment: f64,
}

impl Sink for AreaMoment {
    #[inline]
    fn piece(&mut self, x0: f64, x1: f64, f0: f64, f1: f64) -> bool {
        let h = x1 - x0;
        self.area += 0.5 * h * (f0 + f1);
        self.moment += h / 6.0 * (x0 * (2.0 * f0 + f1) + x1 * (f0 + 2.0 * f1));
        true
    }
}

struct Bisect {
    target: f64,
    cum: f64,
    found: Option<f64>,
    last: f64,
}

impl Sink for Bisect {
    fn piece(&mut self, x0: f64, x1: f64, f0: f64, f1: f64) -> bool {
        let h = x1 - x0;
        let a = 0.5 * h * (f0 + f1);
        self.last = x1;
        if self.cum + a >= self.target {
            // Solve f0 s + m s^2 / 2 = t for s in [0, h], in the cancellation-free form.
            let t = (self.target - self.cum).max(0.0);
            let m = (f1 - f0) / h;
            let disc = (f0 * f0 + 2.0 * m * t).max(0.0);
            let den = f0 + disc.sqrt();
            let s = if den > 0.0 { 2.0 * t / den } else { 0.0 };
            self.found = Some(x0 + s.clamp(0.0, h));
            return false;
        }
        self.cum += a;
        true
    }
}

struct Top(f64);

impl Sink for Top {
    #[inline]
    fn piece(&mut self, _: f64, _: f64, f0: f64, f1: f64) -> bool {
        self.0 = self.0.max(f0).max(f1);
        true
    }
}

/// Collects where a piecewise-linear aggregate is maximal. Values within `level` of the top
/// count as maximal, so that plateaus made by sums of sloped pieces are seen despite rounding.
struct Argmax {
    level: f64,
    set: MaxSet,
}

/// Relative distance to the maximum within which a value counts as maximal (exact paths).
const MAX_TOLERANCE: f64 = 1e-12;

impl Sink for Argmax {
    fn piece(&mut self, x0: f64, x1: f64, f0: f64, f1: f64) -> bool {
        match (f0 >= self.level, f1 >= self.level) {
            (true, true) => self.set.interval(x0, x1),
            (true, false) => self.set.point(x0),
            (false, true) => self.set.point(x1),
            _ => {}
        }
        true
    }
}

/// Walk the aggregate as linear pieces, knot interval by knot interval, splitting where a
/// contribution is clipped and, under max aggregation, where the upper envelope changes line.
fn linear_pieces<S: Sink>(
    ctx: &Ctx<'_>,
    ws: &mut Workspace,
    knots: &[f64],
    seg: &[(f64, f64)],
    support: &[(usize, usize)],
    sink: &mut S,
) {
    let nseg = knots.len() - 1;
    let (lines, splits) = (&mut ws.lines, &mut ws.splits);
    let first = ws.contrib.iter().map(|c| support[c.1].0).min().unwrap_or(0);
    let last = ws.contrib.iter().map(|c| support[c.1].1).max().unwrap_or(0);
    for i in first..last {
        lines.clear();
        splits.clear();
        for &(w, p) in &ws.contrib {
            let (f, e) = support[p];
            if i < f || i >= e {
                continue;
            }
            let (u, v) = seg[p * nseg + i];
            if u <= 0.0 && v <= 0.0 {
                continue;
            }
            match ctx.imp {
                ImplicationMethod::Prod => lines.push(Line {
                    u: w * u,
                    v: w * v,
                    cap: f64::INFINITY,
                }),
                ImplicationMethod::Min => {
                    if u <= w && v <= w {
                        lines.push(Line {
                            u,
                            v,
                            cap: f64::INFINITY,
                        });
                    } else if u >= w && v >= w {
                        lines.push(Line {
                            u: w,
                            v: w,
                            cap: f64::INFINITY,
                        });
                    } else {
                        splits.push((w - u) / (v - u));
                        lines.push(Line { u, v, cap: w });
                    }
                }
            }
        }
        if !lines.is_empty()
            && !interval_pieces(ctx.agg, lines, splits, knots[i], knots[i + 1], sink)
        {
            return;
        }
    }
}

/// Above this many contributions on one knot interval, sum aggregation takes the aggregate's
/// pieces from running sums (O(n log n)) instead of summing every contribution again at the
/// ends of every piece (O(n²), each end value a direct sum in contribution order). The two
/// round differently in the last bits; every system up to this size gets the direct sums.
const SWEEP_LINES: usize = 32;

/// The pieces of the aggregate on one knot interval [l, r], from its contributions `lines`
/// (in local coordinates t in [0, 1]) and their clip points `splits`. False: the sink stopped.
fn interval_pieces<S: Sink>(
    agg: AggregationMethod,
    lines: &mut [Line],
    splits: &mut [f64],
    l: f64,
    r: f64,
    sink: &mut S,
) -> bool {
    let h = r - l;
    if lines.len() == 1 && splits.len() <= 1 {
        // A lone contribution: one piece, or two around its clip point.
        let ln = lines[0];
        return match splits.first() {
            None => sink.piece(l, r, ln.u, ln.v),
            Some(&t) => {
                let xm = l + h * t;
                let (fa, fm) = ln.on(0.0, t);
                let (fm2, fb) = ln.on(t, 1.0);
                (xm <= l || sink.piece(l, xm, fa, fm)) && (xm >= r || sink.piece(xm, r, fm2, fb))
            }
        };
    }
    if agg == AggregationMethod::Sum && lines.len() > SWEEP_LINES {
        return sum_sweep(lines, l, r, sink);
    }
    // Clip points are strictly inside (0, 1) (never NaN or -0), and equal ones are the
    // same bits, so this is the one increasing order; in place, no allocation.
    splits.sort_unstable_by(f64::total_cmp);
    let mut ta = 0.0;
    for k in 0..=splits.len() {
        let tb = if k < splits.len() { splits[k] } else { 1.0 };
        if tb <= ta {
            continue;
        }
        let xa = l + h * ta;
        let xb = if k < splits.len() { l + h * tb } else { r };
        let go = match agg {
            AggregationMethod::Sum => {
                let (fa, fb) = lines.iter().fold((0.0, 0.0), |(a, b), ln| {
                    let (p, q) = ln.on(ta, tb);
                    (a + p, b + q)
                });
                sink.piece(xa, xb, fa, fb)
            }
            _ if lines.len() == 2 => envelope2(lines[0], lines[1], ta, tb, xa, xb, sink),
            _ => envelope(lines, ta, tb, xa, xb, sink),
        };
        if !go {
            return false;
        }
        ta = tb;
    }
    true
}

/// Neumaier's compensated sum: the error stays near one rounding however many terms are
/// added and taken away again.
#[derive(Clone, Copy, Default)]
struct Compensated {
    sum: f64,
    carry: f64,
}

impl Compensated {
    #[inline]
    fn add(&mut self, x: f64) {
        let t = self.sum + x;
        self.carry += if self.sum.abs() >= x.abs() {
            (self.sum - t) + x
        } else {
            (x - t) + self.sum
        };
        self.sum = t;
    }

    #[inline]
    fn value(&self) -> f64 {
        self.sum + self.carry
    }
}

/// The sum of `lines` on [l, r], piece by piece: lines sorted by clip point, and the sum
/// kept as a + b·t (unclipped lines) + c (clipped ones) while crossing clip points, each of
/// which moves one line from one part to the other.
fn sum_sweep<S: Sink>(lines: &mut [Line], l: f64, r: f64, sink: &mut S) -> bool {
    // Where a clipped line meets its cap, (w - u) / (v - u) as in `linear_pieces`; a line
    // without a cap never changes part.
    let clip = |ln: &Line| {
        if ln.cap.is_finite() {
            (ln.cap - ln.u) / (ln.v - ln.u)
        } else {
            f64::INFINITY
        }
    };
    lines.sort_unstable_by(|p, q| clip(p).total_cmp(&clip(q)));
    let (mut a, mut b, mut c) = (
        Compensated::default(),
        Compensated::default(),
        Compensated::default(),
    );
    // At t = 0 a rising clipped line is below its cap, a falling one above it.
    let below_at_start = |ln: &Line| !ln.cap.is_finite() || ln.v > ln.u;
    for ln in lines.iter() {
        if below_at_start(ln) {
            a.add(ln.u);
            b.add(ln.v - ln.u);
        } else {
            c.add(ln.cap);
        }
    }
    let h = r - l;
    let (mut ta, mut next) = (0.0, 0);
    while ta < 1.0 {
        let tb = lines.get(next).map_or(1.0, |ln| clip(ln).min(1.0));
        if tb > ta {
            let f = |t: f64| (a.value() + b.value() * t + c.value()).max(0.0);
            let xb = if tb < 1.0 { l + h * tb } else { r };
            if !sink.piece(l + h * ta, xb, f(ta), f(tb)) {
                return false;
            }
        }
        while let Some(ln) = lines.get(next).filter(|ln| clip(ln) <= tb) {
            // Crossing its clip point: a rising line reaches its cap, a falling one leaves it.
            let sign = if below_at_start(ln) { -1.0 } else { 1.0 };
            a.add(sign * ln.u);
            b.add(sign * (ln.v - ln.u));
            c.add(-sign * ln.cap);
            next += 1;
        }
        ta = tb;
    }
    true
}

/// Upper envelope of two lines on [xa, xb]: one piece, or two around their crossing.
#[inline]
fn envelope2<S: Sink>(p: Line, q: Line, ta: f64, tb: f64, xa: f64, xb: f64, sink: &mut S) -> bool {
    let ((pa, pb), (qa, qb)) = (p.on(ta, tb), q.on(ta, tb));
    let (d0, d1) = (pa - qa, pb - qb);
    if d0 >= 0.0 && d1 >= 0.0 {
        return sink.piece(xa, xb, pa, pb);
    }
    if d0 <= 0.0 && d1 <= 0.0 {
        return sink.piece(xa, xb, qa, qb);
    }
    let s = d0 / (d0 - d1);
    let xm = xa + (xb - xa) * s;
    let fm = pa + (pb - pa) * s;
    if d0 > 0.0 {
        sink.piece(xa, xm, pa, fm) && sink.piece(xm, xb, fm, qb)
    } else {
        sink.piece(xa, xm, qa, fm) && sink.piece(xm, xb, fm, pb)
    }
}

/// Upper envelope of lines on [xa, xb] (each linear there), emitted as pieces.
fn envelope<S: Sink>(lines: &[Line], ta: f64, tb: f64, xa: f64, xb: f64, sink: &mut S) -> bool {
    let val = |j: usize| lines[j].on(ta, tb);
    let (mut ca, mut cb) = val(0);
    for j in 1..lines.len() {
        let (a, b) = val(j);
        if a > ca || (a == ca && b > cb) {
            ca = a;
            cb = b;
        }
    }
    let mut s = 0.0;
    loop {
        let slope = cb - ca;
        let (mut best, mut next, mut next_slope) = (1.0, usize::MAX, f64::NEG_INFINITY);
        for j in 0..lines.len() {
            let (a, b) = val(j);
            let sj = b - a;
            if sj > slope {
                let t = (ca - a) / (sj - slope);
                if t > s && (t < best || (t == best && sj > next_slope)) {
                    best = t;
                    next = j;
                    next_slope = sj;
                }
            }
        }
        let x0 = xa + (xb - xa) * s;
        let x1 = if next == usize::MAX {
            xb
        } else {
            xa + (xb - xa) * best
        };
        let f1 = if next == usize::MAX {
            cb
        } else {
            ca + slope * best
        };
        if x1 > x0 && !sink.piece(x0, x1, ca + slope * s, f1) {
            return false;
        }
        if next == usize::MAX {
            return true;
        }
        s = best;
        (ca, cb) = val(next);
    }
}

fn linear(
    ctx: &Ctx<'_>,
    ws: &mut Workspace,
    knots: &[f64],
    seg: &[(f64, f64)],
    support: &[(usize, usize)],
) -> Option<f64> {
    match ctx.defuzz {
        Defuzzifier::Centroid => {
            let mut s = AreaMoment {
                area: 0.0,
                moment: 0.0,
            };
            linear_pieces(ctx, ws, knots, seg, support, &mut s);
            (s.area > 0.0).then(|| s.moment / s.area)
        }
        Defuzzifier::Bisector => {
            let mut s = AreaMoment {
                area: 0.0,
                moment: 0.0,
            };
            linear_pieces(ctx, ws, knots, seg, support, &mut s);
            if s.area <= 0.0 {
                return None;
            }
            let mut b = Bisect {
                target: 0.5 * s.area,
                cum: 0.0,
                found: None,
                last: ctx.hi,
            };
            linear_pieces(ctx, ws, knots, seg, support, &mut b);
            Some(b.found.unwrap_or(b.last))
        }
        _ => {
            let mut t = Top(0.0);
            linear_pieces(ctx, ws, knots, seg, support, &mut t);
            if t.0 <= 0.0 {
                return None;
            }
            let mut a = Argmax {
                level: t.0 - MAX_TOLERANCE * t.0,
                set: MaxSet::new(),
            };
            linear_pieces(ctx, ws, knots, seg, support, &mut a);
            a.set.result(ctx.defuzz)
        }
    }
}

// ---------------------------------------------------------------- adaptive quadrature

/// Buffers of the quadrature path (empty when no output of the engine uses it).
#[derive(Debug, Clone)]
pub(crate) struct QuadBuffers {
    panels: Vec<(f64, f64, f64)>,
    stack: Vec<(f64, f64, f64, f64, u32)>,
    samples: Vec<(f64, f64)>,
    peaks: Vec<(usize, f64, f64)>,
}

impl QuadBuffers {
    pub fn new(used: bool, splits: usize) -> Self {
        if !used {
            return Self {
                panels: Vec::new(),
                stack: Vec::new(),
                samples: Vec::new(),
                peaks: Vec::new(),
            };
        }
        Self {
            panels: Vec::with_capacity(QUAD_MAX_PANELS + 2),
            stack: Vec::with_capacity(2 * QUAD_MAX_DEPTH as usize + 8),
            samples: Vec::with_capacity(MAXSET_SAMPLES + 9 * splits + 2),
            peaks: Vec::with_capacity(MAX_PEAKS),
        }
    }
}

fn quadrature(
    ctx: &Ctx<'_>,
    ws: &mut Workspace,
    knots: &[f64],
    seg: Option<&[(f64, f64)]>,
) -> Option<f64> {
    // Panel boundaries: the knots, plus the clip points of piecewise-linear terms, so that
    // every panel holds a polynomial (exact for Gauss–Legendre) when all terms are linear.
    let splits = &mut ws.splits;
    splits.clear();
    splits.extend_from_slice(knots);
    if seg.is_none() {
        add_kinks(ctx, &ws.contrib, knots, splits);
        splits.sort_unstable_by(f64::total_cmp);
        splits.dedup();
    } else if let (Some(seg), ImplicationMethod::Min) = (seg, ctx.imp) {
        let nseg = knots.len() - 1;
        for &(w, p) in &ws.contrib {
            for i in 0..nseg {
                let (u, v) = seg[p * nseg + i];
                if (u < w && v > w) || (u > w && v < w) {
                    let t = (w - u) / (v - u);
                    splits.push(knots[i] + t * (knots[i + 1] - knots[i]));
                }
            }
        }
        splits.sort_unstable_by(f64::total_cmp);
        splits.dedup();
    }
    thin(splits, QUAD_MAX_PANELS / 2);
    let contrib = &ws.contrib;
    let f = |y: f64| {
        let mut acc = 0.0;
        for &(w, p) in contrib {
            acc = aggregate(ctx.agg, acc, implication(ctx.imp, w, ctx.pseudo[p].eval(y)));
        }
        acc
    };
    let scale = match ctx.agg {
        AggregationMethod::Sum => contrib.iter().map(|c| c.0).sum::<f64>(),
        _ => contrib.iter().map(|c| c.0).fold(0.0, f64::max),
    };
    let qb = &mut ws.quad;
    match ctx.defuzz {
        Defuzzifier::Centroid | Defuzzifier::Bisector => {
            let record = ctx.defuzz == Defuzzifier::Bisector;
            let (area, moment) = adaptive(ctx, &f, splits, scale, record, qb);
            if area <= 0.0 {
                return None;
            }
            if !record {
                return Some(moment / area);
            }
            let target = 0.5 * area;
            let mut cum = 0.0;
            for &(a, b, ar) in &qb.panels {
                if cum + ar >= target {
                    return Some(solve_partial_area(ctx.gl, &f, a, b, target - cum, ar, area));
                }
                cum += ar;
            }
            qb.panels.last().map(|p| p.1)
        }
        _ => max_set(ctx, &f, splits, qb),
    }
}

/// Keep at most `windows` + 1 of the sorted points `splits`: the first, the last and evenly
/// spaced ones between. Every window costs at least two panels, each an evaluation of every
/// contribution; with more windows than the panel budget (many rules clipped at different
/// levels), the cost would grow with the square of the rule count. Systems with fewer
/// windows (all but very large ones) keep every point.
fn thin(splits: &mut Vec<f64>, windows: usize) {
    let n = splits.len();
    if n <= windows + 1 {
        return;
    }
    for j in 0..=windows {
        // j ≤ i, so each point is read before it is overwritten.
        splits[j] = splits[j * (n - 1) / windows];
    }
    splits.truncate(windows + 1);
}

/// Samples per knot interval used to find kinks of a smooth aggregate.
const KINK_SAMPLES: usize = 16;

/// Locate the kinks a smooth aggregate has besides the terms' knots: where a contribution is
/// clipped by min implication (mu = w) and, under max aggregation, where the largest
/// contribution changes. Found by sampling each knot interval and bisecting every change to
/// machine precision; panels then end at kinks, which the quadrature error estimate cannot
/// be trusted to find on its own.
fn add_kinks(ctx: &Ctx<'_>, contrib: &[(f64, usize)], knots: &[f64], splits: &mut Vec<f64>) {
    let value =
        |j: usize, y: f64| implication(ctx.imp, contrib[j].0, ctx.pseudo[contrib[j].1].eval(y));
    let argmax = |y: f64| {
        let (mut best, mut bv) = (0, f64::NEG_INFINITY);
        for j in 0..contrib.len() {
            let v = value(j, y);
            if v > bv {
                best = j;
                bv = v;
            }
        }
        best
    };
    let root = |g: &dyn Fn(f64) -> bool, mut a: f64, mut b: f64| {
        // g(a) != g(b); shrink to the switch point.
        let ga = g(a);
        for _ in 0..200 {
            let m = 0.5 * (a + b);
            if m <= a || m >= b {
                break;
            }
            if g(m) == ga {
                a = m;
            } else {
                b = m;
            }
        }
        0.5 * (a + b)
    };
    for w in knots.windows(2) {
        let (a, b) = (w[0], w[1]);
        let at = |k: usize| {
            if k == KINK_SAMPLES {
                b
            } else {
                a + (b - a) * (k as f64 / KINK_SAMPLES as f64)
            }
        };
        for k in 0..KINK_SAMPLES {
            let (y0, y1) = (at(k), at(k + 1));
            if ctx.imp == ImplicationMethod::Min {
                for &(wj, p) in contrib {
                    let clipped = |y: f64| ctx.pseudo[p].eval(y) > wj;
                    if clipped(y0) != clipped(y1) && splits.len() < splits.capacity() {
                        splits.push(root(&clipped, y0, y1));
                    }
                }
            }
            if ctx.agg == AggregationMethod::Max && contrib.len() > 1 {
                let (i0, i1) = (argmax(y0), argmax(y1));
                if i0 != i1 && splits.len() < splits.capacity() {
                    let above = |y: f64| value(i0, y) >= value(i1, y);
                    splits.push(root(&above, y0, y1));
                }
            }
        }
    }
}

fn adaptive(
    ctx: &Ctx<'_>,
    f: &impl Fn(f64) -> f64,
    splits: &[f64],
    scale: f64,
    record: bool,
    qb: &mut QuadBuffers,
) -> (f64, f64) {
    let gl = ctx.gl;
    let tol = 1e-13 * scale.max(f64::MIN_POSITIVE);
    let xscale = ctx.lo.abs().max(ctx.hi.abs()).max(1e-300);
    let (mut area, mut moment) = (0.0, 0.0);
    let mut accepted = 0usize;
    qb.panels.clear();
    for w in splits.windows(2) {
        let (a, b) = (w[0], w[1]);
        if b <= a {
            continue;
        }
        let whole = gl.area_moment(a, b, f);
        qb.stack.clear();
        qb.stack.push((a, b, whole.0, whole.1, 0));
        while let Some((a, b, wa, wm, depth)) = qb.stack.pop() {
            let m = 0.5 * (a + b);
            let l = gl.area_moment(a, m, f);
            let r = gl.area_moment(m, b, f);
            let err = (wa - (l.0 + r.0)).abs() + (wm - (l.1 + r.1)).abs() / xscale;
            if (err <= tol * (b - a) && depth >= QUAD_MIN_DEPTH)
                || depth >= QUAD_MAX_DEPTH
                || accepted + 2 > QUAD_MAX_PANELS
                || m <= a
                || m >= b
            {
                area += l.0 + r.0;
                moment += l.1 + r.1;
                accepted += 2;
                if record {
                    qb.panels.push((a, m, l.0));
                    qb.panels.push((m, b, r.0));
                }
            } else {
                qb.stack.push((m, b, r.0, r.1, depth + 1));
                qb.stack.push((a, m, l.0, l.1, depth + 1));
            }
        }
    }
    (area, moment)
}

/// x in [a, b] with ∫_a^x f = t, by Newton steps on exact panel integrals, kept in a bracket.
fn solve_partial_area(
    gl: &GaussLegendre,
    f: &impl Fn(f64) -> f64,
    a: f64,
    b: f64,
    t: f64,
    panel: f64,
    total: f64,
) -> f64 {
    let (mut lo, mut hi) = (a, b);
    let mut x = if panel > 0.0 {
        a + (b - a) * (t / panel).clamp(0.0, 1.0)
    } else {
        a
    };
    for _ in 0..100 {
        let g = gl.area_moment(a, x, f).0 - t;
        if g.abs() <= 1e-16 * total {
            break;
        }
        if g > 0.0 {
            hi = x;
        } else {
            lo = x;
        }
        let fx = f(x);
        let newton = x - g / fx;
        x = if fx > 0.0 && newton > lo && newton < hi {
            newton
        } else {
            0.5 * (lo + hi)
        };
        if hi - lo <= 4.0 * f64::EPSILON * (lo.abs().max(hi.abs()).max(f64::MIN_POSITIVE)) {
            break;
        }
    }
    x
}

fn golden_max(f: &impl Fn(f64) -> f64, mut a: f64, mut b: f64) -> (f64, f64) {
    let inv = 0.5 * (5f64.sqrt() - 1.0);
    let mut c = b - inv * (b - a);
    let mut d = a + inv * (b - a);
    let (mut fc, mut fd) = (f(c), f(d));
    for _ in 0..200 {
        if b - a <= 4.0 * f64::EPSILON * a.abs().max(b.abs()).max(f64::MIN_POSITIVE) {
            break;
        }
        if fc >= fd {
            b = d;
            d = c;
            fd = fc;
            c = b - inv * (b - a);
            fc = f(c);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + inv * (b - a);
            fd = f(d);
        }
    }
    if fc >= fd { (c, fc) } else { (d, fd) }
}

/// Boundary of {f >= level} between `out` (below) and `inside` (at or above).
fn level_edge(f: &impl Fn(f64) -> f64, mut out: f64, mut inside: f64, level: f64) -> f64 {
    for _ in 0..200 {
        let m = 0.5 * (out + inside);
        if m == out || m == inside {
            break;
        }
        if f(m) >= level {
            inside = m;
        } else {
            out = m;
        }
    }
    inside
}

/// The set where a general aggregate is maximal: dense samples between the panel boundaries,
/// local maxima refined by golden-section search, plateau edges by bisection on
/// {f >= max (1 - 1e-12)}.
fn max_set(
    ctx: &Ctx<'_>,
    f: &impl Fn(f64) -> f64,
    splits: &[f64],
    qb: &mut QuadBuffers,
) -> Option<f64> {
    let range = ctx.hi - ctx.lo;
    let s = &mut qb.samples;
    s.clear();
    for w in splits.windows(2) {
        let (a, b) = (w[0], w[1]);
        if b <= a {
            continue;
        }
        let n = ((MAXSET_SAMPLES as f64 * (b - a) / range).ceil() as usize).max(8);
        for j in 0..n {
            let x = a + (b - a) * (j as f64 / n as f64);
            s.push((x, f(x)));
        }
    }
    s.push((ctx.hi, f(ctx.hi)));
    let mut top = s.iter().map(|p| p.1).fold(0.0, f64::max);
    qb.peaks.clear();
    for i in 1..s.len().saturating_sub(1) {
        let (l, c, r) = (s[i - 1].1, s[i].1, s[i + 1].1);
        if c > 0.0 && c >= l && c >= r && !(c == l && c == r) && qb.peaks.len() < MAX_PEAKS {
            let (x, fx) = golden_max(f, s[i - 1].0, s[i + 1].0);
            let (x, fx) = if fx >= c { (x, fx) } else { (s[i].0, c) };
            top = top.max(fx);
            qb.peaks.push((i, x, fx));
        }
    }
    if top <= 0.0 {
        return None;
    }
    let level = top - MAX_TOLERANCE * top;
    let mut set = MaxSet::new();
    let mut i = 0;
    while i < s.len() {
        if s[i].1 >= level {
            let start = i;
            while i + 1 < s.len() && s[i + 1].1 >= level {
                i += 1;
            }
            let l = if start > 0 {
                level_edge(f, s[start - 1].0, s[start].0, level)
            } else {
                s[start].0
            };
            let r = if i + 1 < s.len() {
                level_edge(f, s[i + 1].0, s[i].0, level)
            } else {
                s[i].0
            };
            set.interval(l, r);
        }
        i += 1;
    }
    for &(i, x, fx) in &qb.peaks {
        // A peak between samples that all fall below the level is a point of the set.
        if fx >= level && s[i].1 < level {
            set.point(x);
        }
    }
    set.result(ctx.defuzz)
}

#[cfg(test)]
mod chain_tests {
    use proptest::prelude::{Just, ProptestConfig, prop, prop_assert, prop_oneof, proptest};
    use proptest::strategy::Strategy as _;

    use super::*;
    use crate::mf::MembershipFunction;

    fn pseudo(mf: MembershipFunction) -> Pseudo {
        Pseudo { mf, negate: false }
    }

    /// Midpoint rule on 2·10⁵ cells of max_t min(α_t, μ_t(y)): independent of the closed forms.
    /// Returns the centroid and the area. Its error is O(h²) at each kink in the area and the
    /// moment, so on the centroid it grows as the area shrinks (a term barely fired).
    fn brute_centroid(pseudo: &[Pseudo], levels: &[f64], lo: f64, hi: f64) -> Option<(f64, f64)> {
        let n = 200_000;
        let h = (hi - lo) / n as f64;
        let (mut a, mut m) = (0.0, 0.0);
        for i in 0..n {
            let y = lo + h * (i as f64 + 0.5);
            let v = pseudo
                .iter()
                .zip(levels)
                .fold(0.0f64, |acc, (p, &w)| acc.max(p.eval(y).min(w)));
            a += v;
            m += v * y;
        }
        (a > 0.0).then(|| (m / a, a * h))
    }

    /// A chain of `n` terms starting at −3: each term rises, may hold a plateau, falls; the next
    /// one starts rising somewhere on that fall and finishes rising after it ends. Triangles are
    /// the zero-plateau case; the first term may be a shoulder (vertical rise).
    fn chain_terms() -> impl proptest::strategy::Strategy<Value = (Vec<Pseudo>, Vec<f64>)> {
        (2usize..9).prop_flat_map(|n| {
            (
                prop::collection::vec(
                    (
                        0.05..1.0f64,
                        prop_oneof![Just(0.0), 0.0..0.5f64],
                        0.05..1.0f64,
                        0.0..=1.0f64,
                        0.0..0.3f64,
                    ),
                    n,
                ),
                prop::bool::ANY,
                prop::collection::vec(prop_oneof![Just(0.0), 0.0..1.0f64, Just(1.0)], n),
            )
                .prop_map(move |(shape, shoulder, levels)| {
                    let mut terms = Vec::with_capacity(n);
                    let (mut a, mut rise) = (-3.0, if shoulder { 0.0 } else { shape[0].0 });
                    for (i, &(_, plateau, fall, u, extra)) in shape.iter().enumerate() {
                        let b = a + rise;
                        let (c, d) = (b + plateau, b + plateau + fall);
                        terms.push(pseudo(MembershipFunction::Trapezoidal { a, b, c, d }));
                        // Next term: starts on this fall, ends its rise at or after d.
                        a = c + u * fall;
                        rise = (d - a)
                            + extra
                            + if i + 1 < n {
                                0.05 * shape[i + 1].0
                            } else {
                                0.0
                            };
                    }
                    (terms, levels)
                })
        })
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(40))]

        #[test]
        fn chain_centroid_matches_dense_quadrature((terms, levels) in chain_terms()) {
            let lo = -3.0;
            let hi = terms.iter().map(|p| match p.mf {
                MembershipFunction::Triangular { c, .. } => c,
                MembershipFunction::Trapezoidal { d, .. } => d,
                _ => unreachable!(),
            }).fold(lo, f64::max) + 0.5;
            let (traps, order) = chain(&terms, lo, hi).expect("a chain");
            let exact = chain_centroid(&traps, &order, &levels);
            let brute = brute_centroid(&terms, &levels, lo, hi);
            match (exact, brute) {
                (Some(e), Some((b, area))) => {
                    let tol = 1e-8 + 1e-9 / area;
                    prop_assert!((e - b).abs() < tol, "{e} vs {b} (area {area})")
                }
                (None, None) => {}
                other => prop_assert!(false, "{other:?}"),
            }
        }
    }

    #[test]
    fn overlapping_three_terms_or_negations_are_not_chains() {
        let t = |a, b, c| pseudo(MembershipFunction::Triangular { a, b, c });
        assert!(
            chain(
                &[t(-1.0, 0.0, 1.0), t(-0.5, 0.5, 1.5), t(0.0, 1.0, 2.0)],
                -3.0,
                3.0
            )
            .is_none()
        );
        assert!(
            chain(&[t(-1.0, 0.0, 1.0), t(-0.5, 0.0, 0.5)], -3.0, 3.0).is_none(),
            "nested"
        );
        assert!(
            chain(&[t(-4.0, 0.0, 1.0)], -3.0, 3.0).is_none(),
            "outside the range"
        );
        let neg = Pseudo {
            mf: MembershipFunction::Triangular {
                a: -1.0,
                b: 0.0,
                c: 1.0,
            },
            negate: true,
        };
        assert!(chain(&[neg], -3.0, 3.0).is_none());
        assert!(
            chain(
                &[t(-3.0, -3.0, -2.0), t(-3.0, -2.0, -1.0), t(-2.0, -1.0, 0.0)],
                -3.0,
                3.0
            )
            .is_some()
        );
    }
}
