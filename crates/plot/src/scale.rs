//! Scales and ticks: axis ranges from data, nice tick steps and their labels, equal-aspect
//! ranges, and the thinning of long time series per pixel column.

/// Fewest labelled ticks on any axis with a non-empty range.
pub const MIN_TICKS: usize = 4;

/// Running min/max of the values seen.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bounds {
    /// Smallest value seen (+∞ when none).
    pub lo: f64,
    /// Largest value seen (−∞ when none).
    pub hi: f64,
}

impl Default for Bounds {
    fn default() -> Self {
        Bounds {
            lo: f64::INFINITY,
            hi: f64::NEG_INFINITY,
        }
    }
}

impl Bounds {
    /// Widen to include `v` (a NaN is ignored).
    pub fn add(&mut self, v: f64) {
        self.lo = self.lo.min(v);
        self.hi = self.hi.max(v);
    }

    /// Whether no value has been added.
    pub fn is_empty(&self) -> bool {
        self.lo > self.hi
    }

    /// A usable axis range: `frac` of the span added on each side; a constant signal gets a band
    /// around its value, and no data at all gets [-1, 1].
    pub fn padded(self, frac: f64) -> (f64, f64) {
        if self.is_empty() {
            return (-1.0, 1.0);
        }
        // Keep hi − lo finite however wild the data (both ends clamped: data all beyond
        // -1e300 had lo = -1e300 above hi).
        let (lo, hi) = (self.lo.clamp(-1e300, 1e300), self.hi.clamp(-1e300, 1e300));
        let mag = lo.abs().max(hi.abs());
        let span = hi - lo;
        if span <= 1e-9 * mag || span == 0.0 {
            // 5 % of a value a few subnormals from zero is zero: pad by the value itself.
            let pad = match 0.05 * mag {
                p if p > 0.0 => p,
                _ if mag > 0.0 => mag,
                _ => 1.0,
            };
            return (lo - pad, hi + pad);
        }
        (lo - frac * span, hi + frac * span)
    }
}

/// Widen one of the ranges so that a data unit has the same length in pixels on both axes of a
/// `pw`×`ph` plot.
pub fn equal_aspect(xr: (f64, f64), yr: (f64, f64), pw: f64, ph: f64) -> ((f64, f64), (f64, f64)) {
    let (pw, ph) = (pw.max(1.0), ph.max(1.0));
    let (dx, dy) = (xr.1 - xr.0, yr.1 - yr.0);
    let per_px = (dx / pw).max(dy / ph);
    let (cx, cy) = ((xr.0 + xr.1) / 2.0, (yr.0 + yr.1) / 2.0);
    let (hx, hy) = (per_px * pw / 2.0, per_px * ph / 2.0);
    ((cx - hx, cx + hx), (cy - hy, cy + hy))
}

/// The fewest ticks an axis may be asked for: enough for the proof in [`tick_step`].
pub const MAX_TICKS_FLOOR: usize = 8;

/// The most ticks an axis may be asked for: a figure is 1000 pixels wide, so more labels could
/// not be told apart, and [`ticks`] allocates one value per tick.
pub const MAX_TICKS_CEIL: usize = 1000;

/// The finest tick step, in ulps (f64::EPSILON) of the range's magnitude: even halved once
/// for [`MIN_TICKS`], 8 ulps keep neighbouring ticks apart after rounding.
const FINEST_STEP_ULPS: f64 = 16.0;

/// `lo + (hi − lo) · num / den` for `0 ≤ num ≤ den`, also where `hi − lo` or its product
/// with `num` overflows (then on the halved axis, with the fraction taken first).
pub fn at_fraction(lo: f64, hi: f64, num: f64, den: f64) -> f64 {
    let scaled = (hi - lo) * num;
    if scaled.is_finite() {
        lo + scaled / den
    } else {
        2.0 * (lo / 2.0 + (hi / 2.0 - lo / 2.0) * (num / den))
    }
}

/// Where `v` lies between `lo` (0) and `hi` (1), also where `hi − lo` overflows.
pub fn fraction(v: f64, lo: f64, hi: f64) -> f64 {
    let width = hi - lo;
    if width.is_finite() {
        (v - lo) / width
    } else {
        (v / 2.0 - lo / 2.0) / (hi / 2.0 - lo / 2.0)
    }
}

/// The tick step for `range`: the smallest 1, 2 or 5 × 10ᵏ that puts at most `max_ticks` ticks
/// in it (`max_ticks` raised to [`MAX_TICKS_FLOOR`] if smaller), halved to 2.5 × 10ᵏ when a
/// 5 × 10ᵏ step leaves fewer than [`MIN_TICKS`].
///
/// Why at least [`MIN_TICKS`]: the next smaller candidate s′ gave more than 8 ticks, so the span
/// is at least 8 s′. After a 1 or a 2, s′ = s / 2 and the span holds 4 steps s. After a 5,
/// s′ = 2 s / 5 and the span holds 3.2 steps; if that gives 3 ticks the span is under 4 s, so
/// s / 2 fits at most 8 ticks and at least 6. An empty or non-finite range gets a step of 1;
/// `max_ticks` is also capped at [`MAX_TICKS_CEIL`].
pub fn tick_step(range: (f64, f64), max_ticks: usize) -> f64 {
    let max = max_ticks.clamp(MAX_TICKS_FLOOR, MAX_TICKS_CEIL);
    let span = range.1 - range.0;
    if !(range.0 < range.1 && range.0.is_finite() && range.1.is_finite()) {
        return 1.0;
    }
    if span.is_infinite() {
        // Ticks k·s of the halved range are the ticks k·2s of the range itself.
        return 2.0 * tick_step((range.0 / 2.0, range.1 / 2.0), max);
    }
    // Start a decade below any step that could fit, so the first candidate never fits. A span
    // of a few subnormals divided by `max` is 0, whose logarithm would start the search at
    // i32::MIN: take the difference of the logarithms there.
    let per_tick = span / max as f64;
    let decade = if per_tick > 0.0 {
        per_tick.log10()
    } else {
        span.log10() - (max as f64).log10()
    };
    let mut exp = decade.floor() as i32 - 1;
    // Ticks k·step closer than a few ulps of the values round onto each other: on a range
    // only tens of ulps wide the count alone would pick such a step.
    let finest = FINEST_STEP_ULPS * f64::EPSILON * range.0.abs().max(range.1.abs());
    loop {
        for m in [1.0, 2.0, 5.0] {
            let step = m * pow10(exp);
            let n = tick_count(range, step);
            if step > 0.0 && step.is_finite() && step >= finest && n <= max {
                return if n < MIN_TICKS { step / 2.0 } else { step };
            }
        }
        exp += 1;
        if exp > 310 {
            return span;
        }
    }
}

/// 10^`exp`, also below 1e-308, where `powi` divides by an infinite 10^-exp: subnormal
/// ranges need subnormal steps (else their only tick falls outside them).
fn pow10(exp: i32) -> f64 {
    if exp >= -300 {
        10f64.powi(exp)
    } else {
        10f64.powi(exp + 300) * 1e-300
    }
}

/// Decimals a tick step needs, and its decade: 0.25 needs 2, 2.5 needs 1, 25 none.
fn step_digits(step: f64) -> (f64, f64) {
    let exp = (step.log10() + 1e-9).floor();
    let mantissa = step / 10f64.powf(exp);
    let extra = if (mantissa - mantissa.round()).abs() > 1e-6 {
        1.0
    } else {
        0.0
    };
    (exp, extra)
}

/// Indices k of the ticks k·step inside `range` (a hair of slack at both ends for rounding).
fn tick_indices(range: (f64, f64), step: f64) -> (f64, f64) {
    let first = (range.0 / step - 1e-9).ceil();
    let last = (range.1 / step + 1e-9).floor();
    (first, last)
}

fn tick_count(range: (f64, f64), step: f64) -> usize {
    let (first, last) = tick_indices(range, step);
    if last < first {
        0
    } else {
        // Saturates for absurd counts; those only ever mean "too many".
        (last - first + 1.0).min(usize::MAX as f64 / 2.0) as usize
    }
}

/// The tick values of `range` (see [`tick_step`]), ascending, each k·step exactly (not a running
/// sum), so that the tick at zero is zero.
pub fn ticks(range: (f64, f64), max_ticks: usize) -> Vec<f64> {
    let step = tick_step(range, max_ticks);
    let (first, last) = tick_indices(range, step);
    if !(first.is_finite() && last.is_finite()) || last < first {
        return Vec::new();
    }
    let n = (last - first) as usize + 1;
    (0..n).map(|i| (first + i as f64) * step).collect()
}

/// Tick labels with as many decimals as the tick step needs (no floating-point noise such as
/// 0.30000000000000004), scientific notation for tiny or huge magnitudes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TickFormat {
    decimals: usize,
    scientific: bool,
    /// Distance between ticks; values much closer to zero than this are zero.
    step: f64,
}

impl TickFormat {
    /// The format of the ticks [`ticks`] gives for the same arguments.
    pub fn new(range: (f64, f64), max_ticks: usize) -> Self {
        let step = tick_step(range, max_ticks);
        let mag = range.0.abs().max(range.1.abs());
        let mut f = TickFormat {
            decimals: 0,
            scientific: false,
            step,
        };
        if !(step > 0.0 && mag > 0.0 && step.is_finite() && mag.is_finite()) {
            return f;
        }
        let (step_exp, extra) = step_digits(step);
        if !(1e-3..1e6).contains(&mag) {
            // Mantissa digits enough to tell neighbouring ticks apart.
            f.scientific = true;
            f.decimals =
                ((mag.log10() + 1e-9).floor() - step_exp + extra).clamp(0.0, 15.0) as usize;
        } else {
            f.decimals = (extra - step_exp).clamp(0.0, 17.0) as usize;
        }
        f
    }

    /// The label of tick value `v`.
    pub fn format(&self, v: f64) -> String {
        // Ticks are products of floats: the tick at zero may come out as ±1e-21.
        if v.abs() <= self.step * 1e-6 {
            return if self.scientific || self.decimals == 0 {
                "0".to_string()
            } else {
                format!("{:.*}", self.decimals, 0.0)
            };
        }
        let s = if self.scientific {
            format!("{:.*e}", self.decimals, v)
        } else {
            format!("{:.*}", self.decimals, v)
        };
        // A tick just below zero prints as "-0.00": drop the sign.
        match s.strip_prefix('-') {
            Some(m) if m.bytes().all(|b| b == b'0' || b == b'.') => m.to_string(),
            _ => s,
        }
    }
}

/// Ticks of `range` with their labels.
pub fn labelled_ticks(range: (f64, f64), max_ticks: usize) -> Vec<(f64, String)> {
    let f = TickFormat::new(range, max_ticks);
    ticks(range, max_ticks)
        .into_iter()
        .map(|v| (v, f.format(v)))
        .collect()
}

/// `v` with `digits` significant digits, scientific outside [1e-3, 1e6).
pub fn significant(v: f64, digits: i32) -> String {
    if !v.is_finite() || v == 0.0 {
        return format!("{v}");
    }
    let exp = v.abs().log10().floor() as i32;
    if !(-3..6).contains(&exp) {
        return format!("{:.*e}", (digits - 1).max(0) as usize, v);
    }
    format!("{:.*}", (digits - 1 - exp).max(0) as usize, v)
}

/// The maximal runs of points with both coordinates finite: a NaN or infinite sample breaks the
/// line instead of being drawn at some clamped pixel.
pub fn finite_runs(points: &[(f64, f64)]) -> impl Iterator<Item = &[(f64, f64)]> {
    points
        .split(|(x, y)| !(x.is_finite() && y.is_finite()))
        .filter(|run| !run.is_empty())
}

/// For a time series much denser than the plot is wide, keep per pixel column only the first,
/// lowest, highest and last samples, in time order: the drawn polyline covers exactly the same
/// pixels. Returns `None` when thinning would not pay or x is not monotonic.
pub fn thin_per_column(
    run: &[(f64, f64)],
    xr: (f64, f64),
    columns: usize,
) -> Option<Vec<(f64, f64)>> {
    let columns = columns.max(1);
    if run.len() <= 4 * columns || xr.1 <= xr.0 {
        return None;
    }
    let scale = columns as f64 / (xr.1 - xr.0);
    let column = |x: f64| ((x - xr.0) * scale).floor() as i64;
    let mut out = Vec::with_capacity(4 * columns + 4);
    let mut start = 0;
    while start < run.len() {
        let col = column(run[start].0);
        let mut end = start + 1;
        let (mut lo, mut hi) = (start, start);
        while end < run.len() && column(run[end].0) == col {
            if run[end].0 < run[end - 1].0 {
                return None;
            }
            if run[end].1 < run[lo].1 {
                lo = end;
            }
            if run[end].1 > run[hi].1 {
                hi = end;
            }
            end += 1;
        }
        if end < run.len() && run[end].0 < run[end - 1].0 {
            return None;
        }
        let mut keep = [start, lo, hi, end - 1];
        keep.sort_unstable();
        let mut last = usize::MAX;
        for k in keep {
            if k != last {
                out.push(run[k]);
                last = k;
            }
        }
        start = end;
    }
    Some(out)
}

/// Douglas–Peucker simplification of a polyline (in pixels): keeps the ends and as few points
/// as needed for every dropped point to lie within `tol` of the segment that replaces it. At a
/// fraction of a pixel the drawing does not change; the renderer strokes far fewer segments.
pub fn simplify(pts: &[(f64, f64)], tol: f64) -> Vec<(f64, f64)> {
    let n = pts.len();
    if n < 3 {
        return pts.to_vec();
    }
    let mut keep = vec![false; n];
    keep[0] = true;
    keep[n - 1] = true;
    let mut stack = vec![(0, n - 1)];
    while let Some((a, b)) = stack.pop() {
        if b <= a + 1 {
            continue;
        }
        let (ax, ay) = pts[a];
        let (dx, dy) = (pts[b].0 - ax, pts[b].1 - ay);
        let len2 = dx * dx + dy * dy;
        let (mut worst, mut at) = (0.0, a);
        for (i, &(x, y)) in pts.iter().enumerate().take(b).skip(a + 1) {
            let (px, py) = (x - ax, y - ay);
            let t = if len2 > 0.0 {
                ((px * dx + py * dy) / len2).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let (ex, ey) = (px - t * dx, py - t * dy);
            let d2 = ex * ex + ey * ey;
            if d2 > worst {
                (worst, at) = (d2, i);
            }
        }
        if worst > tol * tol {
            keep[at] = true;
            stack.push((a, at));
            stack.push((at, b));
        }
    }
    pts.iter()
        .zip(keep)
        .filter_map(|(p, k)| k.then_some(*p))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn ranges_are_never_empty() {
        assert_eq!(Bounds::default().padded(0.05), (-1.0, 1.0));
        let mut b = Bounds::default();
        b.add(0.0);
        assert_eq!(b.padded(0.05), (-1.0, 1.0));
        let mut b = Bounds::default();
        b.add(250.0);
        assert_eq!(b.padded(0.05), (237.5, 262.5));
        let mut b = Bounds::default();
        b.add(-2.0);
        b.add(2.0);
        assert_eq!(b.padded(0.25), (-3.0, 3.0));
        let mut b = Bounds::default();
        b.add(-f64::MAX);
        b.add(f64::MAX);
        let (lo, hi) = b.padded(0.05);
        assert!(lo < hi && (hi - lo).is_finite());
    }

    #[test]
    fn equal_aspect_gives_both_axes_the_same_scale() {
        let ((x0, x1), (y0, y1)) = equal_aspect((0.5, 1.2), (-0.3, 0.3), 800.0, 500.0);
        assert!(((x1 - x0) / 800.0 - (y1 - y0) / 500.0).abs() < 1e-12);
        // Both original ranges stay inside, centred.
        assert!(x0 <= 0.5 && x1 >= 1.2 && y0 <= -0.3 && y1 >= 0.3);
        assert!(((x0 + x1) / 2.0 - 0.85).abs() < 1e-12 && ((y0 + y1) / 2.0).abs() < 1e-12);
    }

    #[test]
    fn tick_labels_are_clean() {
        let f = TickFormat::new((-0.3, 0.3), 10);
        assert_eq!(f.format(0.1 + 0.2), "0.3");
        assert_eq!(f.format(-1e-17), "0.0");
        assert_eq!(TickFormat::new((0.0, 10.0), 11).format(4.0), "4");
        assert_eq!(TickFormat::new((237.5, 262.5), 10).format(245.0), "245");
        let tiny = TickFormat::new((-2e-5, 3e-5), 10);
        assert_eq!(tiny.format(1e-5), "1e-5");
        assert_eq!(tiny.format(-1e-22), "0");
        assert_eq!(f.format(3e-18), "0.0");
        let near = TickFormat::new((250.0, 250.001), 10);
        assert_ne!(near.format(250.0002), near.format(250.0004));
    }

    /// The ranges that gave two labels (and none at all in a panel's top half) before: kp of
    /// Fig. 11 and joint 1 of Fig. 9.
    #[test]
    fn narrow_ranges_of_the_paper_get_enough_ticks() {
        let kp = labelled_ticks((249.893, 249.9875), 8);
        assert!(kp.len() >= MIN_TICKS, "{kp:?}");
        assert_eq!(kp[0].1, "249.90");
        let q1 = labelled_ticks((-3.12, -2.45), 8);
        assert!(q1.len() >= MIN_TICKS, "{q1:?}");
        // A label in the top quarter of the axis.
        assert!(q1.last().unwrap().0 > -2.45 - 0.25 * 0.67, "{q1:?}");
        let t = labelled_ticks((0.0, 20.0), 11);
        assert_eq!(t.len(), 11);
        assert_eq!(t[1].1, "2");
    }

    #[test]
    fn a_five_step_with_three_ticks_is_halved() {
        // Steps of 2 give 9 ticks, one too many; steps of 5 only 3.
        let t = labelled_ticks((0.1, 18.1), 8);
        let labels: Vec<&str> = t.iter().map(|(_, l)| l.as_str()).collect();
        assert_eq!(
            labels,
            ["2.5", "5.0", "7.5", "10.0", "12.5", "15.0", "17.5"]
        );
        assert_eq!(labelled_ticks((0.001, 0.181), 8)[0].1, "0.025");
        assert_eq!(labelled_ticks((1.0, 181.0), 8)[0].1, "25");
        let tiny = labelled_ticks((1e-7, 1.81e-5), 8);
        assert_eq!(tiny.last().unwrap().1, "1.75e-5");
    }

    /// A span of a few subnormals started the step search at 10^i32::MIN (log10(0)): two
    /// billion decades to climb. Now the search ends, with at most the ticks asked for.
    #[test]
    fn subnormal_spans_end_the_step_search() {
        for range in [
            (0.0, 5e-324),
            (0.0, 1e-320),
            (-1e-310, 1e-310),
            (1e-310, 1.00001e-310),
            (-f64::MIN_POSITIVE, f64::MIN_POSITIVE),
        ] {
            let step = tick_step(range, 8);
            assert!(step > 0.0 && step.is_finite(), "{range:?}: {step}");
            let t = labelled_ticks(range, 8);
            assert!(t.len() <= 8, "{range:?}: {t:?}");
        }
    }

    /// Ranges whose width overflows f64 get ticks as their halves do, twice as far apart.
    #[test]
    fn ranges_wider_than_f64_get_ticks() {
        let range = (-1.7e308, 1.7e308);
        let t = labelled_ticks(range, 11);
        assert!(t.len() >= MIN_TICKS && t.len() <= 11, "{t:?}");
        assert!(
            t.iter().all(|(v, _)| *v >= range.0 && *v <= range.1),
            "{t:?}"
        );
        assert_eq!(
            tick_step(range, 11),
            2.0 * tick_step((-0.85e308, 0.85e308), 11)
        );
        let (lo, hi) = (-f64::MAX, f64::MAX);
        assert_eq!(at_fraction(lo, hi, 1.0, 2.0), 0.0);
        assert_eq!(at_fraction(lo, hi, 1.0, 1.0), hi);
        assert_eq!(at_fraction(-1e308, 1e308, 400.0, 400.0), 1e308);
        assert_eq!(fraction(hi, lo, hi), 1.0);
        assert_eq!(fraction(0.0, lo, hi), 0.5);
        // Where nothing overflows, the same numbers as the plain formulas.
        assert_eq!(
            at_fraction(0.1, 0.7, 3.0, 7.0),
            0.1 + (0.7 - 0.1) * 3.0 / 7.0
        );
        assert_eq!(fraction(0.3, 0.1, 0.7), (0.3 - 0.1) / (0.7 - 0.1));
    }

    /// A range 35 ulps wide asked for 255 ticks got steps of 2 ulps, and ticks that rounded
    /// onto each other (found by the `scales` fuzz target).
    #[test]
    fn ticks_stay_apart_on_ranges_a_few_ulps_wide() {
        let range = (32.501960784313475, 32.501960784313724);
        let t = labelled_ticks(range, 255);
        assert!(!t.is_empty());
        for w in t.windows(2) {
            assert!(w[0].0 < w[1].0 && w[0].1 != w[1].1, "{t:?}");
        }
    }

    /// However many ticks are asked for, at most MAX_TICKS_CEIL are made (one value each).
    #[test]
    fn the_tick_count_is_capped() {
        assert!(ticks((0.0, 1.0), usize::MAX).len() <= MAX_TICKS_CEIL);
        assert!(ticks((0.0, 1e6), 1 << 40).len() <= MAX_TICKS_CEIL);
    }

    #[test]
    fn data_beyond_1e300_on_one_side_gets_a_band() {
        let mut b = Bounds::default();
        b.add(-4.1e304);
        let (lo, hi) = b.padded(0.05);
        assert!(lo < hi && hi <= -0.9e300, "{lo:e} {hi:e}");
    }

    #[test]
    fn subnormal_values_get_a_band() {
        let mut b = Bounds::default();
        b.add(5e-324);
        let (lo, hi) = b.padded(0.05);
        assert!(lo < hi, "{lo:e} {hi:e}");
    }

    #[test]
    fn empty_ranges_get_no_ticks_and_no_panic() {
        assert!(ticks((1.0, 1.0), 10).len() <= 1);
        assert!(ticks((f64::NAN, 1.0), 10).len() <= 1);
        assert!(ticks((2.0, 1.0), 10).is_empty());
    }

    proptest! {
        /// Any non-degenerate range, at any magnitude, gets between 4 and max ticks, inside it,
        /// ascending, with distinct labels.
        #[test]
        fn every_range_gets_at_least_four_distinct_ticks(
            centre_mantissa in -10.0f64..10.0,
            centre_exp in -30i32..30,
            span_mantissa in 1.0f64..10.0,
            // Spans below 1e-9 of the magnitude are degenerate: `Bounds::padded` widens them.
            span_exp_above in -8i32..30,
            max in 0usize..16,
        ) {
            let centre = centre_mantissa * 10f64.powi(centre_exp);
            let span = span_mantissa * 10f64.powi(centre_exp + span_exp_above);
            let range = (centre - span / 2.0, centre + span / 2.0);
            prop_assume!(range.0 < range.1);
            let t = labelled_ticks(range, max);
            prop_assert!(t.len() >= MIN_TICKS, "{range:?}: {t:?}");
            prop_assert!(t.len() <= max.max(MAX_TICKS_FLOOR), "{range:?}: {t:?}");
            let slack = 1e-6 * (range.1 - range.0);
            for w in t.windows(2) {
                prop_assert!(w[0].0 < w[1].0);
                prop_assert_ne!(&w[0].1, &w[1].1, "{:?}", range);
            }
            for (v, _) in &t {
                prop_assert!(*v >= range.0 - slack && *v <= range.1 + slack, "{range:?}: {v}");
            }
        }
    }

    #[test]
    fn thinning_keeps_every_column_extreme_in_order() {
        let run: Vec<(f64, f64)> = (0..10_000)
            .map(|k| {
                (
                    k as f64 * 1e-3,
                    (k as f64 * 0.37).sin() + if k == 4321 { 5.0 } else { 0.0 },
                )
            })
            .collect();
        let thin = thin_per_column(&run, (0.0, 10.0), 500).unwrap();
        assert!(thin.len() <= 4 * 500 + 4 && thin.len() > 500);
        assert_eq!(thin.first(), run.first());
        assert_eq!(thin.last(), run.last());
        assert!(thin.windows(2).all(|w| w[0].0 <= w[1].0));
        assert!(thin.iter().any(|p| p.1 > 4.0), "the spike survives");
        let col = |x: f64| (x * 50.0).floor() as i64;
        for c in 0..500 {
            let in_col = |p: &&(f64, f64)| col(p.0) == c;
            let max = |v: Vec<&(f64, f64)>| v.iter().map(|p| p.1).fold(f64::MIN, f64::max);
            assert_eq!(
                max(run.iter().filter(in_col).collect()),
                max(thin.iter().filter(in_col).collect())
            );
        }
        // Sparse or non-monotonic data is left alone.
        assert!(thin_per_column(&run[..1000], (0.0, 1.0), 500).is_none());
        let mut back = run.clone();
        back.swap(10, 5000);
        assert!(thin_per_column(&back, (0.0, 10.0), 500).is_none());
    }

    /// Distance from `p` to the segment a–b.
    fn to_segment(p: (f64, f64), a: (f64, f64), b: (f64, f64)) -> f64 {
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        let len2 = dx * dx + dy * dy;
        let t = if len2 > 0.0 {
            (((p.0 - a.0) * dx + (p.1 - a.1) * dy) / len2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        (p.0 - a.0 - t * dx).hypot(p.1 - a.1 - t * dy)
    }

    proptest! {
        /// Every point of the original is within the tolerance of the simplified polyline, which
        /// keeps both ends and only original points, in order.
        #[test]
        fn simplification_stays_within_its_tolerance(
            ys in proptest::collection::vec(-50.0f64..50.0, 0..300),
            smooth in proptest::bool::ANY,
            tol in 0.05f64..2.0,
        ) {
            let pts: Vec<(f64, f64)> = ys
                .iter()
                .enumerate()
                .map(|(i, y)| if smooth { (i as f64, 40.0 * (i as f64 / 30.0).sin() + y / 100.0) } else { (i as f64 * 0.3, *y) })
                .collect();
            let s = simplify(&pts, tol);
            prop_assert_eq!(s.first(), pts.first());
            prop_assert_eq!(s.last(), pts.last());
            let mut j = 0;
            for p in &s {
                while pts[j] != *p { j += 1; }
            }
            for p in &pts {
                let d = s
                    .windows(2)
                    .map(|w| to_segment(*p, w[0], w[1]))
                    .fold(if s.len() == 1 { 0.0 } else { f64::INFINITY }, f64::min);
                prop_assert!(d <= tol + 1e-9, "{p:?} is {d} away");
            }
        }
    }

    #[test]
    fn simplification_drops_collinear_points_and_keeps_corners() {
        let line: Vec<(f64, f64)> = (0..100)
            .map(|i| (f64::from(i), 2.0 * f64::from(i)))
            .collect();
        assert_eq!(simplify(&line, 0.1), vec![(0.0, 0.0), (99.0, 198.0)]);
        let corner = [(0.0, 0.0), (1.0, 0.0), (2.0, 0.0), (2.0, 1.0), (2.0, 2.0)];
        assert_eq!(
            simplify(&corner, 0.1),
            vec![(0.0, 0.0), (2.0, 0.0), (2.0, 2.0)]
        );
        // A spike that comes back is kept, even though it lies on the chord's line.
        let back = [(0.0, 0.0), (10.0, 0.0), (5.0, 0.0)];
        assert_eq!(simplify(&back, 0.1), back.to_vec());
    }

    #[test]
    fn non_finite_points_break_lines() {
        let pts = [
            (0.0, 1.0),
            (1.0, f64::NAN),
            (2.0, 2.0),
            (3.0, 3.0),
            (f64::INFINITY, 0.0),
        ];
        let runs: Vec<_> = finite_runs(&pts).collect();
        assert_eq!(runs, vec![&pts[..1], &pts[2..4]]);
    }

    #[test]
    fn significant_digits() {
        assert_eq!(significant(0.012345, 3), "0.0123");
        assert_eq!(significant(-0.3, 3), "-0.300");
        assert_eq!(significant(1234567.0, 3), "1.23e6");
        assert_eq!(significant(f64::NAN, 3), "NaN");
    }
}
