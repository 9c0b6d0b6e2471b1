//! The set where an aggregate attains its maximum, for mom, som and lom: accumulated from
//! exact pieces ([`MaxSet`], by the piecewise-linear strategy) or searched numerically on a
//! general aggregate ([`max_set`], by adaptive quadrature).

use crate::options::Maxima;
use crate::system::Defuzzifier;

use super::terms::OutputContext;

/// Samples used to locate the maximum of a non-piecewise-linear aggregate (mom/som/lom).
pub(super) const MAXSET_SAMPLES: usize = 2048;
/// Most local maxima refined by golden-section search.
pub(super) const MAX_PEAKS: usize = 64;
/// Relative distance to the maximum within which a value counts as maximal.
pub(super) const MAX_TOLERANCE: f64 = 1e-12;

/// Accumulates the set where the aggregate attains its maximum (intervals and points) and
/// answers mom, som and lom on it: MATLAB's (som/lom by magnitude, ties to the smaller x)
/// or fuzzylite 6's (the first plateau's middle, the leftmost and the rightmost x).
#[derive(Debug, Clone, Copy)]
pub(super) struct MaxSet {
    len: f64,
    wsum: f64,
    npts: f64,
    psum: f64,
    last_pt: f64,
    som: Option<f64>,
    lom: Option<f64>,
    /// The leftmost connected piece seen so far (pieces that touch it join it).
    first: Option<(f64, f64)>,
    rightmost: f64,
}

impl MaxSet {
    pub(super) fn new() -> Self {
        Self {
            len: 0.0,
            wsum: 0.0,
            npts: 0.0,
            psum: 0.0,
            last_pt: f64::NAN,
            som: None,
            lom: None,
            first: None,
            rightmost: f64::NEG_INFINITY,
        }
    }

    /// Keep the leftmost connected piece: `[l, r]` replaces it when it lies wholly left of it,
    /// joins it when they touch, and is ignored when it lies right of it.
    fn piece(&mut self, l: f64, r: f64) {
        self.rightmost = self.rightmost.max(r);
        self.first = Some(match self.first {
            None => (l, r),
            Some((a, _)) if r < a => (l, r),
            Some((a, b)) if l <= b => (a.min(l), b.max(r)),
            Some(f) => f,
        });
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

    pub(super) fn interval(&mut self, l: f64, r: f64) {
        if r <= l {
            return self.point(l);
        }
        self.piece(l, r);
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

    pub(super) fn point(&mut self, x: f64) {
        self.piece(x, x);
        if x != self.last_pt {
            self.npts += 1.0;
            self.psum += x;
            self.last_pt = x;
        }
        self.candidate(x, x, x);
    }

    pub(super) fn result(&self, defuzz: Defuzzifier, maxima: Maxima) -> Option<f64> {
        if maxima == Maxima::Fuzzylite {
            let (l, r) = self.first?;
            return Some(match defuzz {
                Defuzzifier::MeanOfMaximum => 0.5 * (l + r),
                Defuzzifier::SmallestOfMaximum => l,
                _ => self.rightmost,
            });
        }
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
/// `samples` and `peaks` are buffers (capacities [`MAXSET_SAMPLES`] + 9 per split and
/// [`MAX_PEAKS`]).
pub(super) fn max_set(
    ctx: &OutputContext<'_>,
    f: &impl Fn(f64) -> f64,
    splits: &[f64],
    samples: &mut Vec<(f64, f64)>,
    peaks: &mut Vec<(usize, f64, f64)>,
) -> Option<f64> {
    let range = ctx.hi - ctx.lo;
    let s = samples;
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
    peaks.clear();
    for i in 1..s.len().saturating_sub(1) {
        let (l, c, r) = (s[i - 1].1, s[i].1, s[i + 1].1);
        if c > 0.0 && c >= l && c >= r && !(c == l && c == r) && peaks.len() < MAX_PEAKS {
            let (x, fx) = golden_max(f, s[i - 1].0, s[i + 1].0);
            let (x, fx) = if fx >= c { (x, fx) } else { (s[i].0, c) };
            top = top.max(fx);
            peaks.push((i, x, fx));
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
    for &(i, x, fx) in peaks.iter() {
        // A peak between samples that all fall below the level is a point of the set.
        if fx >= level && s[i].1 < level {
            set.point(x);
        }
    }
    set.result(ctx.defuzz, ctx.maxima)
}
