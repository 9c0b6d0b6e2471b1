//! The aggregate on a fixed grid: MATLAB evalfis' (both ends included) or fuzzylite's (cell
//! midpoints), defuzzified with evalfis' discrete formulas.

use crate::options::Maxima;
use crate::system::AggregationMethod::{EinsteinSum, HamacherSum, Max, ProbOr, Sum};
use crate::system::Defuzzifier;
use crate::system::ImplicationMethod::{EinsteinProduct, HamacherProduct, Min, Prod};

use super::terms::{OutputContext, aggregate, implication};

/// The aggregate at the sample points `xs`, into `agg`: each contribution's term from the
/// table, or evaluated into `row` when there is none.
fn aggregate_samples(
    ctx: &OutputContext<'_>,
    contrib: &[(f64, usize)],
    agg: &mut [f64],
    row: &mut [f64],
    xs: &[f64],
    table: Option<&[f64]>,
) {
    let n = xs.len();
    let a = &mut agg[..n];
    a.fill(0.0);
    for &(w, p) in contrib {
        let row = match table {
            Some(table) => &table[p * n..(p + 1) * n],
            None => {
                let row = &mut row[..n];
                for (r, &x) in row.iter_mut().zip(xs) {
                    *r = ctx.terms[p].eval(x);
                }
                row
            }
        };
        match (ctx.imp, ctx.agg) {
            (Min, Max) => {
                // Written as comparisons (no NaN can occur) so that the loop vectorises.
                for (s, &m) in a.iter_mut().zip(row) {
                    let v = if m < w { m } else { w };
                    *s = if v > *s { v } else { *s };
                }
            }
            // The usual pairs with the methods fixed in the loop (the same functions, so the
            // same numbers), the rest with the methods looked up per sample.
            (Prod, Max) => fold(a, row, |s, m| aggregate(Max, s, implication(Prod, w, m))),
            (Min, ProbOr) => fold(a, row, |s, m| aggregate(ProbOr, s, implication(Min, w, m))),
            (Prod, ProbOr) => fold(a, row, |s, m| aggregate(ProbOr, s, implication(Prod, w, m))),
            (Min, Sum) => fold(a, row, |s, m| aggregate(Sum, s, implication(Min, w, m))),
            (Prod, Sum) => fold(a, row, |s, m| aggregate(Sum, s, implication(Prod, w, m))),
            (EinsteinProduct, EinsteinSum) => fold(a, row, |s, m| {
                aggregate(EinsteinSum, s, implication(EinsteinProduct, w, m))
            }),
            (HamacherProduct, HamacherSum) => fold(a, row, |s, m| {
                aggregate(HamacherSum, s, implication(HamacherProduct, w, m))
            }),
            (imp, agg) => fold(a, row, |s, m| aggregate(agg, s, implication(imp, w, m))),
        }
    }
}

/// `a[i] = f(a[i], row[i])` for every sample.
#[inline(always)]
fn fold(a: &mut [f64], row: &[f64], f: impl Fn(f64, f64) -> f64) {
    for (s, &m) in a.iter_mut().zip(row) {
        *s = f(*s, m);
    }
}

/// The defuzzified value of the contributions on the grid `lo + step (i + offset)` whose
/// points are `xs`; `None` when the sampled set is empty.
pub(super) fn defuzzify(
    ctx: &OutputContext<'_>,
    contrib: &[(f64, usize)],
    agg: &mut [f64],
    row: &mut [f64],
    (lo, step, offset): (f64, f64, f64),
    xs: &[f64],
    table: Option<&[f64]>,
) -> Option<f64> {
    let n = xs.len();
    aggregate_samples(ctx, contrib, agg, row, xs, table);
    let a = &agg[..n];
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
        Defuzzifier::MeanOfMaximum
        | Defuzzifier::SmallestOfMaximum
        | Defuzzifier::LargestOfMaximum
            if ctx.maxima == Maxima::Fuzzylite =>
        {
            fuzzylite_maxima(ctx.defuzz, a, xs)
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

/// fuzzylite 6's mom, som and lom on samples `a` at `xs`, its comparisons included (degrees
/// within its 10⁻⁶ are equal): mom the middle of the first plateau of the highest degree,
/// som its first sample, lom the last sample at least as high as the last one it took (within
/// the tolerance, so on a slowly falling set lom can drift below the top, as fuzzylite's does).
fn fuzzylite_maxima(defuzz: Defuzzifier, a: &[f64], xs: &[f64]) -> Option<f64> {
    const EPS: f64 = crate::options::FUZZYLITE_FIRING_THRESHOLD;
    let eq = |p: f64, q: f64| p == q || (p - q).abs() < EPS;
    if a.iter().all(|&m| m <= 0.0) {
        return None;
    }
    let mut top = -1.0;
    let (mut smallest, mut largest) = (xs[0], xs[xs.len() - 1]);
    let mut plateau = false;
    for (&m, &x) in a.iter().zip(xs) {
        let greater = m > top && !eq(m, top);
        match defuzz {
            Defuzzifier::MeanOfMaximum => {
                if greater {
                    (top, smallest, largest, plateau) = (m, x, x, true);
                } else if plateau && eq(m, top) {
                    largest = x;
                } else if m < top && !eq(m, top) {
                    plateau = false;
                }
            }
            Defuzzifier::SmallestOfMaximum => {
                if greater {
                    (top, smallest) = (m, x);
                }
            }
            _ => {
                if greater || eq(m, top) {
                    (top, largest) = (m, x);
                }
            }
        }
    }
    Some(match defuzz {
        Defuzzifier::MeanOfMaximum => 0.5 * (largest + smallest),
        Defuzzifier::SmallestOfMaximum => smallest,
        _ => largest,
    })
}
