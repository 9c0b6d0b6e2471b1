//! The exact centroid of max-aggregated, min-clipped trapezoids forming a chain (the evenly
//! spaced triangles of most controllers), in closed form: ∫max = Σ∫(clipped terms) −
//! Σ∫(neighbour overlaps), O(terms) arithmetic.

use super::terms::OutputTerm;

/// A unit-height trapezoid a ≤ b ≤ c ≤ d with a < d (trimf is b = c).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Trapezoid {
    a: f64,
    b: f64,
    c: f64,
    d: f64,
}

/// The trapezoids of `terms` in position order, if they form a chain inside [lo, hi].
pub(super) fn chain(
    terms: &[OutputTerm],
    lo: f64,
    hi: f64,
) -> Option<(Vec<Trapezoid>, Vec<usize>)> {
    use crate::mf::MembershipFunction as M;
    let traps: Vec<Trapezoid> = terms
        .iter()
        .map(|p| {
            let t = match (p.negate, &p.mf) {
                (false, &M::Triangular { a, b, c }) => Trapezoid { a, b, c: b, d: c },
                (false, &M::Trapezoidal { a, b, c, d }) if b <= c => Trapezoid { a, b, c, d },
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
fn clipped(t: Trapezoid, alpha: f64) -> (f64, f64) {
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
fn overlap(p: Trapezoid, q: Trapezoid, m: f64) -> (f64, f64) {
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
pub(crate) fn chain_centroid(traps: &[Trapezoid], order: &[usize], levels: &[f64]) -> Option<f64> {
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

#[cfg(test)]
mod tests {
    use proptest::prelude::{Just, ProptestConfig, prop, prop_assert, prop_oneof, proptest};
    use proptest::strategy::Strategy as _;

    use super::*;
    use crate::mf::MembershipFunction;

    fn term(mf: MembershipFunction) -> OutputTerm {
        OutputTerm { mf, negate: false }
    }

    /// Midpoint rule on 2·10⁵ cells of max_t min(α_t, μ_t(y)): independent of the closed forms.
    /// Returns the centroid and the area. Its error is O(h²) at each kink in the area and the
    /// moment, so on the centroid it grows as the area shrinks (a term barely fired).
    fn brute_centroid(
        terms: &[OutputTerm],
        levels: &[f64],
        lo: f64,
        hi: f64,
    ) -> Option<(f64, f64)> {
        let n = 200_000;
        let h = (hi - lo) / n as f64;
        let (mut a, mut m) = (0.0, 0.0);
        for i in 0..n {
            let y = lo + h * (i as f64 + 0.5);
            let v = terms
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
    fn chain_terms() -> impl proptest::strategy::Strategy<Value = (Vec<OutputTerm>, Vec<f64>)> {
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
                        terms.push(term(MembershipFunction::Trapezoidal { a, b, c, d }));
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
                    // The reference's own error: the midpoint rule at h = width / 2e5 is off by
                    // O(h²) at every kink of the clipped union (up to ~20 of them on 8 terms),
                    // about 1e-8 here; a wrong closed form is off by orders more.
                    let tol = 1e-7 + 1e-9 / area;
                    prop_assert!((e - b).abs() < tol, "{e} vs {b} (area {area})");
                }
                (None, None) => {}
                other => prop_assert!(false, "{other:?}"),
            }
        }
    }

    #[test]
    fn overlapping_three_terms_or_negations_are_not_chains() {
        let t = |a, b, c| term(MembershipFunction::Triangular { a, b, c });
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
        let neg = OutputTerm {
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
