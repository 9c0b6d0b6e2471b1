//! fuzzylite's `Discrete x1 y1 x2 y2 …`: the polyline through points sorted by x, linear
//! between consecutive points and constant outside (the first point's degree before it, the
//! last point's after it). It is piecewise linear, so the exact strategies integrate it
//! segment by segment like a triangle.
//!
//! fuzzylite 6 evaluates it the same way, except that it compares `x` with the points within
//! its 1e-6 tolerance (an `x` within 1e-6 of a point takes that point's degree instead of the
//! interpolated one, a difference of at most the slope times 1e-6); this module compares
//! exactly, so the function is continuous between points.
//!
//! Where two points share an x (a jump), the function takes the first one's degree at that x
//! and the last one's just after it, as fuzzylite's search does.

/// Most points of one Discrete term (FLL's limit of 4096 parameters per term), checked
/// before anything is allocated for them.
pub const MAX_DISCRETE_POINTS: usize = 2048;

/// The points of `p` (`[x1, y1, x2, y2, …]`, finite), or the constraint they break.
pub(crate) fn points(p: &[f64]) -> Result<Box<[(f64, f64)]>, &'static str> {
    if p.is_empty() || !p.len().is_multiple_of(2) {
        return Err("discrete needs one or more points 'x y' (an even number of parameters)");
    }
    if p.len() / 2 > MAX_DISCRETE_POINTS {
        return Err("discrete takes at most 2048 points");
    }
    let pts: Box<[(f64, f64)]> = p.chunks_exact(2).map(|c| (c[0], c[1])).collect();
    if pts.windows(2).any(|w| w[0].0 > w[1].0) {
        return Err("discrete needs its points sorted by x (non-decreasing)");
    }
    if pts.iter().any(|&(_, y)| !(0.0..=1.0).contains(&y)) {
        return Err("discrete needs every degree in [0, 1]");
    }
    Ok(pts)
}

/// The degree at `x` on the segment from `a` to `b` (`a.0 < b.0`), as fuzzylite's
/// `Op::scale` computes it.
#[inline]
fn on_segment(a: (f64, f64), b: (f64, f64), x: f64) -> f64 {
    (b.1 - a.1) / (b.0 - a.0) * (x - a.0) + a.1
}

/// Index of the first point whose x is `>= x` (`pts.len()` when none is).
#[inline]
fn first_not_below(pts: &[(f64, f64)], x: f64) -> usize {
    pts.partition_point(|p| p.0 < x)
}

/// The degree at `x`. Kept out of line so that the other membership functions' evaluation
/// (one `match`) does not grow a larger frame for its binary search.
#[inline(never)]
pub(crate) fn eval(pts: &[(f64, f64)], x: f64) -> f64 {
    let (first, last) = (pts[0], pts[pts.len() - 1]);
    // No point compares with NaN: the search below would find none (fuzzylite: NaN too).
    if x.is_nan() {
        return f64::NAN;
    }
    if x <= first.0 {
        return first.1;
    }
    if x >= last.0 {
        return last.1;
    }
    // first.0 < x < last.0: 0 < i < len.
    let i = first_not_below(pts, x);
    if pts[i].0 == x {
        return pts[i].1;
    }
    on_segment(pts[i - 1], pts[i], x)
}

/// The x of every point (where the function may bend or jump).
pub(crate) fn knots(pts: &[(f64, f64)], out: &mut Vec<f64>) {
    out.extend(pts.iter().map(|p| p.0));
}

/// The one-sided limits at `l` (from the right) and `r` (from the left) of the linear piece
/// covering `(l, r)`, an interval without a point inside.
pub(crate) fn linear_piece(pts: &[(f64, f64)], l: f64, r: f64) -> (f64, f64) {
    let (first, last) = (pts[0], pts[pts.len() - 1]);
    let m = 0.5 * (l + r);
    if m.is_nan() {
        return (f64::NAN, f64::NAN);
    }
    if m <= first.0 {
        return (first.1, first.1);
    }
    if m >= last.0 {
        return (last.1, last.1);
    }
    // The segment pts[i - 1] .. pts[i] holds m strictly inside (no point lies in (l, r)), so
    // pts[i - 1].0 <= l and r <= pts[i].0; at the ends the segment's own degrees are exact.
    let i = first_not_below(pts, m);
    let (a, b) = (pts[i - 1], pts[i]);
    let at = |x: f64| {
        if x == a.0 {
            a.1
        } else if x == b.0 {
            b.1
        } else {
            on_segment(a, b, x)
        }
    };
    (at(l), at(r))
}

/// Where the function can be non-zero, when it is 0 before its first and after its last
/// point.
pub(crate) fn zero_outside(pts: &[(f64, f64)]) -> Option<(f64, f64)> {
    let (first, last) = (pts[0], pts[pts.len() - 1]);
    (first.1 == 0.0 && last.1 == 0.0).then_some((first.0, last.0))
}

/// Whether every segment's width is finite (two x near ±1.8e308 of opposite signs overflow).
pub(crate) fn widths_finite(pts: &[(f64, f64)]) -> bool {
    pts.windows(2).all(|w| (w[1].0 - w[0].0).is_finite())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolates_between_points_and_holds_outside() {
        let p = points(&[1.0, 0.2, 3.0, 1.0, 4.0, 0.0]).unwrap();
        assert_eq!(eval(&p, 0.0), 0.2);
        assert_eq!(eval(&p, 1.0), 0.2);
        assert!((eval(&p, 2.0) - 0.6).abs() < 1e-15);
        assert_eq!(eval(&p, 3.0), 1.0);
        assert_eq!(eval(&p, 3.5), 0.5);
        assert_eq!(eval(&p, 9.0), 0.0);
    }

    #[test]
    fn a_jump_takes_the_first_degree_at_its_x() {
        let p = points(&[0.0, 0.0, 1.0, 0.25, 1.0, 0.75, 2.0, 0.75]).unwrap();
        assert_eq!(eval(&p, 1.0), 0.25);
        assert_eq!(eval(&p, 1.5), 0.75);
        assert_eq!(linear_piece(&p, 0.0, 1.0), (0.0, 0.25));
        assert_eq!(linear_piece(&p, 1.0, 2.0), (0.75, 0.75));
    }

    /// NaN lies before, after and between no point: it was searched for and indexed one
    /// before the first point (a panic).
    #[test]
    fn nan_has_no_degree() {
        let p = points(&[0.0, 0.0, 1.0, 1.0, 2.0, 0.0]).unwrap();
        assert!(eval(&p, f64::NAN).is_nan());
        let (u, v) = linear_piece(&p, f64::NAN, 1.0);
        assert!(u.is_nan() && v.is_nan());
        let mf = crate::MembershipFunction::Discrete { points: p };
        assert!(mf.eval(f64::NAN).is_nan());
    }

    #[test]
    fn rejects_what_it_cannot_evaluate() {
        assert!(points(&[]).is_err());
        assert!(points(&[1.0, 0.5, 2.0]).is_err());
        assert!(points(&[2.0, 0.5, 1.0, 0.5]).is_err());
        assert!(points(&[1.0, 1.5]).is_err());
        assert!(points(&vec![0.0; 2 * MAX_DISCRETE_POINTS + 2]).is_err());
    }
}
