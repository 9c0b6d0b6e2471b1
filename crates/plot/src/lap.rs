//! A periodic path drawn once: the desired path of a two-lap run repeats itself, and a dashed
//! line drawn over itself fills its own gaps. Used by the PNG figures and by the animated
//! report alike.

/// How many leading points of the path (x, y) to draw: up to and including the point that
/// closes its first lap, when from there on the path repeats itself (every point within a
/// millionth of the path's extent of the point one lap earlier); all of them otherwise.
pub fn one_lap(x: &[f64], y: &[f64]) -> usize {
    one_lap_of(&[x, y])
}

/// [`one_lap`] of a path given by its coordinate series, any number of them (x, y, z for a
/// spatial path); the path has as many points as the shortest series.
pub fn one_lap_of(axes: &[&[f64]]) -> usize {
    let n = axes.iter().map(|a| a.len()).min().unwrap_or(0);
    if n < 3 {
        return n;
    }
    let extent = |v: &[f64]| {
        let (lo, hi) = v
            .iter()
            .filter(|v| v.is_finite())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &v| {
                (l.min(v), h.max(v))
            });
        if hi >= lo { hi - lo } else { 0.0 }
    };
    let tol = 1e-6 * axes.iter().map(|a| extent(&a[..n])).fold(0.0, f64::max);
    if !(tol > 0.0 && tol.is_finite()) {
        return n;
    }
    let near = |i: usize, j: usize| axes.iter().all(|a| (a[i] - a[j]).abs() <= tol);
    (1..n)
        .find(|&k| near(k, 0) && (k..n).all(|i| near(i, i - k)))
        .map_or(n, |k| k + 1)
}
