//! Exact defuzzification of a piecewise-linear aggregate: the output range cut at every term
//! knot, each contribution linear on each interval (split once more where min implication
//! clips it), the aggregate walked piece by piece into area, moment, the bisector or the set
//! of maxima.

use crate::system::{AggregationMethod, Defuzzifier, ImplicationMethod};

use super::maxima::{MAX_TOLERANCE, MaxSet};
use super::terms::OutputContext;

/// One rule's (or one term's) contribution on a knot interval, in the interval's local
/// coordinate t in [0, 1]: `min(u + (v - u) t, cap)`.
#[derive(Debug, Clone, Copy)]
pub(super) struct Line {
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

trait PieceSink {
    /// A linear piece from (x0, f0) to (x1, f1). Return false to stop.
    fn piece(&mut self, x0: f64, x1: f64, f0: f64, f1: f64) -> bool;
}

struct AreaMoment {
    area: f64,
    moment: f64,
}

impl PieceSink for AreaMoment {
    #[inline]
    fn piece(&mut self, x0: f64, x1: f64, f0: f64, f1: f64) -> bool {
        let h = x1 - x0;
        self.area += 0.5 * h * (f0 + f1);
        self.moment += h / 6.0 * (x0 * (2.0 * f0 + f1) + x1 * (f0 + 2.0 * f1));
        true
    }
}

/// A grid of `n` sample points on an output range, `x_i = lo + step (i + offset)`: fuzzylite's
/// cell midpoints (`offset` = ½).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Grid {
    pub lo: f64,
    pub step: f64,
    pub offset: f64,
    pub n: usize,
}

/// The sums Σ μ(x_i) and Σ x_i μ(x_i) over the grid points of a continuous piecewise-linear
/// aggregate, piece by piece in closed form: on a piece the k points it holds are
/// symmetric about their mean c, so Σ μ = k μ(c) and Σ x μ = k c μ(c) + μ′ Σ (x_i − c)², with
/// Σ (x_i − c)² = step² k (k² − 1) / 12. O(pieces) instead of O(n): the sampled centroid
/// without the samples. A grid point on a piece boundary belongs to the piece on its right
/// (half-open pieces, their ends computed the same way on both sides), and where a point
/// sits on the boundary both pieces give it the same value, the aggregate being continuous.
struct GridSums {
    grid: Grid,
    total: f64,
    moment: f64,
    /// The end of the last piece and its index.
    last: (f64, usize),
}

impl GridSums {
    /// The first grid index at or after x, in [0, n].
    #[inline]
    fn index(&self, x: f64) -> usize {
        let g = self.grid;
        let v = ((x - g.lo) / g.step - g.offset).clamp(0.0, g.n as f64);
        // ⌈v⌉ without a call to libm's ceil (not inlined without SSE4.1), through i64, one
        // instruction each way (usize is not); v is in [0, n] (NaN: the cast gives 0).
        let t = v as i64;
        (if (t as f64) < v { t + 1 } else { t }) as usize
    }
}

impl PieceSink for GridSums {
    #[inline]
    fn piece(&mut self, x0: f64, x1: f64, f0: f64, f1: f64) -> bool {
        // Pieces come in increasing x, mostly end to end: reuse the last end's index.
        let a = if x0 == self.last.0 {
            self.last.1
        } else {
            self.index(x0)
        };
        let b = self.index(x1);
        self.last = (x1, b);
        if b <= a {
            return true;
        }
        let g = self.grid;
        let k = (b - a) as f64;
        let c = g.lo + g.step * ((a + b - 1) as f64 * 0.5 + g.offset);
        let slope = (f1 - f0) / (x1 - x0);
        // Clamped so that rounding cannot take μ(c) outside [f0, f1] (below zero).
        let t = ((c - x0) / (x1 - x0)).clamp(0.0, 1.0);
        let fc = f0 + (f1 - f0) * t;
        self.total += k * fc;
        self.moment += k * c * fc + slope * g.step * g.step * k * (k * k - 1.0) / 12.0;
        true
    }
}

struct Bisector {
    target: f64,
    cum: f64,
    found: Option<f64>,
    last: f64,
}

impl PieceSink for Bisector {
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

struct Height(f64);

impl PieceSink for Height {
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

impl PieceSink for Argmax {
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
fn linear_pieces<S: PieceSink>(
    walk: &Walk<'_>,
    lines: &mut Vec<Line>,
    splits: &mut Vec<f64>,
    sink: &mut S,
) {
    let Walk {
        ctx,
        contrib,
        knots,
        seg,
        support,
    } = *walk;
    let nseg = knots.len() - 1;
    let first = contrib.iter().map(|c| support[c.1].0).min().unwrap_or(0);
    let last = contrib.iter().map(|c| support[c.1].1).max().unwrap_or(0);
    for i in first..last {
        lines.clear();
        splits.clear();
        for &(w, p) in contrib {
            let (f, e) = support[p];
            if i < f || i >= e {
                continue;
            }
            let (u, v) = seg[p * nseg + i];
            if u <= 0.0 && v <= 0.0 {
                continue;
            }
            match ctx.imp {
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
                // `Strategy::build` takes this path for min and prod implication only.
                _ => {
                    debug_assert_eq!(ctx.imp, ImplicationMethod::Prod);
                    lines.push(Line {
                        u: w * u,
                        v: w * v,
                        cap: f64::INFINITY,
                    });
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
fn interval_pieces<S: PieceSink>(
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
fn sum_sweep<S: PieceSink>(lines: &mut [Line], l: f64, r: f64, sink: &mut S) -> bool {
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
fn envelope2<S: PieceSink>(
    p: Line,
    q: Line,
    ta: f64,
    tb: f64,
    xa: f64,
    xb: f64,
    sink: &mut S,
) -> bool {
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
fn envelope<S: PieceSink>(
    lines: &[Line],
    ta: f64,
    tb: f64,
    xa: f64,
    xb: f64,
    sink: &mut S,
) -> bool {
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

/// What a walk over the aggregate reads: the contributions and the terms' linear pieces
/// `seg[p * (knots - 1) + i]` on knot interval i, non-zero on the intervals `support[p]`.
#[derive(Clone, Copy)]
struct Walk<'a> {
    ctx: &'a OutputContext<'a>,
    contrib: &'a [(f64, usize)],
    knots: &'a [f64],
    seg: &'a [(f64, f64)],
    support: &'a [(usize, usize)],
}

/// The centroid sampled on `grid` (Σ x_i μ(x_i) / Σ μ(x_i), as a sampled centroid is
/// defined), from the aggregate's linear pieces; `None` when no grid point has a positive
/// degree. The aggregate must be continuous (see `Strategy::build`).
fn grid_centroid(
    walk: &Walk<'_>,
    lines: &mut Vec<Line>,
    splits: &mut Vec<f64>,
    grid: Grid,
) -> Option<f64> {
    let mut s = GridSums {
        grid,
        total: 0.0,
        moment: 0.0,
        last: (f64::NAN, 0),
    };
    linear_pieces(walk, lines, splits, &mut s);
    (s.total > 0.0).then(|| s.moment / s.total)
}

/// The terms' linear pieces: knots, pieces and supports (see [`Walk`]).
pub(super) type Pieces<'a> = (&'a [f64], &'a [(f64, f64)], &'a [(usize, usize)]);

/// The defuzzified value of the contributions `contrib` over the terms' linear pieces
/// `(knots, seg, support)` (see [`Walk`]), exact, or sampled on `grid` when given (a
/// centroid); `None` when the set is empty. `lines` and `splits` are buffers (capacity: one
/// per contribution).
pub(super) fn defuzzify(
    (ctx, contrib): (&OutputContext<'_>, &[(f64, usize)]),
    (lines, splits): (&mut Vec<Line>, &mut Vec<f64>),
    (knots, seg, support): Pieces<'_>,
    grid: Option<Grid>,
) -> Option<f64> {
    let walk = Walk {
        ctx,
        contrib,
        knots,
        seg,
        support,
    };
    if let Some(grid) = grid {
        return grid_centroid(&walk, lines, splits, grid);
    }
    match ctx.defuzz {
        Defuzzifier::Centroid => {
            let mut s = AreaMoment {
                area: 0.0,
                moment: 0.0,
            };
            linear_pieces(&walk, lines, splits, &mut s);
            (s.area > 0.0).then(|| s.moment / s.area)
        }
        Defuzzifier::Bisector => {
            let mut s = AreaMoment {
                area: 0.0,
                moment: 0.0,
            };
            linear_pieces(&walk, lines, splits, &mut s);
            if s.area <= 0.0 {
                return None;
            }
            let mut b = Bisector {
                target: 0.5 * s.area,
                cum: 0.0,
                found: None,
                last: ctx.hi,
            };
            linear_pieces(&walk, lines, splits, &mut b);
            Some(b.found.unwrap_or(b.last))
        }
        _ => {
            let mut t = Height(0.0);
            linear_pieces(&walk, lines, splits, &mut t);
            if t.0 <= 0.0 {
                return None;
            }
            let mut a = Argmax {
                level: t.0 - MAX_TOLERANCE * t.0,
                set: MaxSet::new(),
            };
            linear_pieces(&walk, lines, splits, &mut a);
            a.set.result(ctx.defuzz, ctx.maxima)
        }
    }
}
