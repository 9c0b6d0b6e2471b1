//! Adaptive Gauss–Legendre quadrature of a general aggregate, panels split at the terms' knots
//! and at the kinks of the aggregate; bisector by Newton steps on the panels, mom/som/lom by
//! [`super::maxima::max_set`].

use crate::quad::GaussLegendre;
use crate::system::{AggregationMethod, Defuzzifier, ImplicationMethod};

use super::maxima::{MAX_PEAKS, MAXSET_SAMPLES, max_set};
use super::terms::{OutputContext, aggregate, implication};

/// Bound on accepted quadrature panels per output and evaluation (keeps the worst case bounded).
const QUAD_MAX_PANELS: usize = 4096;
/// Bound on panel halvings.
const QUAD_MAX_DEPTH: u32 = 48;
/// Halvings always made, so that a lucky agreement of two coarse estimates is not trusted.
const QUAD_MIN_DEPTH: u32 = 2;

/// Buffers of the quadrature path (empty when no output of the engine uses it).
#[derive(Debug, Clone)]
pub(super) struct QuadBuffers {
    panels: Vec<(f64, f64, f64)>,
    stack: Vec<(f64, f64, f64, f64, u32)>,
    samples: Vec<(f64, f64)>,
    peaks: Vec<(usize, f64, f64)>,
}

impl QuadBuffers {
    pub(super) fn new(used: bool, splits: usize) -> Self {
        if !used {
            return Self {
                panels: Vec::new(),
                stack: Vec::new(),
                samples: Vec::new(),
                peaks: Vec::new(),
            };
        }
        Self {
            // Once the budget is spent every panel still pending is accepted as it is: those
            // on the stack (at most one per halving level, plus one) and one per window left
            // (at most QUAD_MAX_PANELS / 2 windows after thinning), two recorded halves each.
            panels: Vec::with_capacity(
                QUAD_MAX_PANELS + 2 * (QUAD_MAX_DEPTH as usize + 2) + QUAD_MAX_PANELS + 4,
            ),
            stack: Vec::with_capacity(2 * QUAD_MAX_DEPTH as usize + 8),
            samples: Vec::with_capacity(MAXSET_SAMPLES + 9 * splits + 2),
            peaks: Vec::with_capacity(MAX_PEAKS),
        }
    }
}

/// The defuzzified value of the contributions `contrib` (`seg`: the terms' linear pieces on
/// the knot intervals, when every term is piecewise linear); `None` when the set is empty.
pub(super) fn defuzzify(
    ctx: &OutputContext<'_>,
    contrib: &[(f64, usize)],
    splits: &mut Vec<f64>,
    qb: &mut QuadBuffers,
    knots: &[f64],
    seg: Option<&[(f64, f64)]>,
) -> Option<f64> {
    // Panel boundaries: the knots, plus the clip points of piecewise-linear terms, so that
    // every panel holds a polynomial (exact for Gauss–Legendre) when all terms are linear.
    splits.clear();
    splits.extend_from_slice(knots);
    if seg.is_none() {
        add_kinks(ctx, contrib, knots, splits);
        splits.sort_unstable_by(f64::total_cmp);
        splits.dedup();
    } else if let (Some(seg), ImplicationMethod::Min) = (seg, ctx.imp) {
        let nseg = knots.len() - 1;
        for &(w, p) in contrib {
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
    let f = |y: f64| {
        let mut acc = 0.0;
        for &(w, p) in contrib {
            acc = aggregate(ctx.agg, acc, implication(ctx.imp, w, ctx.terms[p].eval(y)));
        }
        acc
    };
    let scale = match ctx.agg {
        AggregationMethod::Sum => contrib.iter().map(|c| c.0).sum::<f64>(),
        _ => contrib.iter().map(|c| c.0).fold(0.0, f64::max),
    };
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
        _ => max_set(ctx, &f, splits, &mut qb.samples, &mut qb.peaks),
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
pub(super) const KINK_SAMPLES: usize = 16;

/// Locate the kinks a smooth aggregate has besides the terms' knots: where a contribution is
/// clipped by min implication (mu = w) and, under max aggregation, where the largest
/// contribution changes. Found by sampling each knot interval and bisecting every change to
/// machine precision; panels then end at kinks, which the quadrature error estimate cannot
/// be trusted to find on its own.
fn add_kinks(
    ctx: &OutputContext<'_>,
    contrib: &[(f64, usize)],
    knots: &[f64],
    splits: &mut Vec<f64>,
) {
    let value =
        |j: usize, y: f64| implication(ctx.imp, contrib[j].0, ctx.terms[contrib[j].1].eval(y));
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
                    let clipped = |y: f64| ctx.terms[p].eval(y) > wj;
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
    ctx: &OutputContext<'_>,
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
