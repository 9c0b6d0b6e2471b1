//! The checks of the `scales` fuzz target (`fuzz/fuzz_targets/scales.rs`), shared with the test
//! that replays its findings and seeds (`tests/fuzz_regressions.rs`), so that a finding is
//! checked the same way by the fuzzer and by `cargo test`.
//!
//! The bytes are read as a mode byte, a range (two f64, little-endian bits), a tick count,
//! and, in figure mode, a membership function drawn over that range by `fuzzy_figures`. For
//! any of them: no panic, no hang, no allocation beyond the bounds; ticks inside the range,
//! ascending, at most the (capped) count asked for, with short labels, and at least
//! `MIN_TICKS` distinct labels on any range a chart can show; axis positions inside the
//! range; figures either drawn (an SVG with no NaN or infinite coordinate) or refused with a
//! one-line error.
#![allow(dead_code)]

use spacearm_plot::fuzzy_figures::fis_figures;
use spacearm_plot::scale::{
    Bounds, MAX_TICKS_CEIL, MAX_TICKS_FLOOR, MIN_TICKS, at_fraction, fraction, labelled_ticks,
    significant, tick_step,
};

/// The input, consumed from the front; zeros once it runs out.
struct Reader<'a>(&'a [u8]);

impl Reader<'_> {
    fn byte(&mut self) -> u8 {
        let (b, rest) = self.0.split_first().map_or((0, &[][..]), |(b, r)| (*b, r));
        self.0 = rest;
        b
    }

    fn u64(&mut self) -> u64 {
        u64::from_le_bytes(std::array::from_fn(|_| self.byte()))
    }

    fn f64(&mut self) -> f64 {
        f64::from_bits(self.u64())
    }
}

pub fn check(data: &[u8]) {
    let mut r = Reader(data);
    let mode = r.byte();
    let range = (r.f64(), r.f64());
    // Mostly the counts the figures ask for; sometimes any count at all.
    let max = if mode & 1 == 0 {
        usize::from(r.byte())
    } else {
        r.u64() as usize
    };
    ticks(range, max);
    positions(range, r.byte(), r.byte());
    bounds(&[range.0, range.1, r.f64()]);
    if mode & 2 != 0 {
        figure(range, &mut r);
    }
}

/// Whether a chart can show `range` (the bounds of `fuzzy_figures`, with room for the 1e-9
/// by which `Bounds::padded` widens a constant signal).
fn showable((lo, hi): (f64, f64)) -> bool {
    let half = hi / 2.0 - lo / 2.0;
    let mag = lo.abs().max(hi.abs());
    lo.is_finite() && hi.is_finite() && half >= 1e-300 && half >= 1e-8 * mag
}

fn ticks(range: (f64, f64), max: usize) {
    let step = tick_step(range, max);
    assert!(step > 0.0 && step.is_finite(), "{range:?}: step {step:e}");
    let t = labelled_ticks(range, max);
    let most = max.clamp(MAX_TICKS_FLOOR, MAX_TICKS_CEIL);
    assert!(t.len() <= most, "{range:?}: {} ticks for {max}", t.len());
    for w in t.windows(2) {
        assert!(w[0].0 < w[1].0, "{range:?}: {t:?}");
    }
    for (v, label) in &t {
        assert!(
            v.is_finite() && label.len() <= 32,
            "{range:?}: {v:e} {label:?}"
        );
    }
    let (lo, hi) = range;
    if !(lo < hi && lo.is_finite() && hi.is_finite()) {
        return;
    }
    // A tick k·step is one rounding of a product: it may sit an ulp outside a range only
    // tens of ulps wide.
    let ulps = 4.0 * f64::EPSILON * lo.abs().max(hi.abs());
    let slack = (1e-6 * (hi / 2.0 - lo / 2.0)).max(ulps);
    for (v, _) in &t {
        assert!(
            *v >= lo - slack && *v <= hi + slack,
            "{range:?}: tick {v:e} outside"
        );
    }
    if showable(range) {
        assert!(t.len() >= MIN_TICKS, "{range:?}: {t:?}");
        for w in t.windows(2) {
            assert_ne!(w[0].1, w[1].1, "{range:?}: {t:?}");
        }
    }
}

fn positions(range: (f64, f64), num: u8, den: u8) {
    let (lo, hi) = range;
    if !(lo < hi && lo.is_finite() && hi.is_finite()) {
        return;
    }
    let (num, den) = (f64::from(num.min(den)), f64::from(den.max(1)));
    let x = at_fraction(lo, hi, num, den);
    let ulps = 4.0 * f64::EPSILON * lo.abs().max(hi.abs());
    assert!(
        x.is_finite() && x >= lo - ulps && x <= hi + ulps,
        "{range:?} at {num}/{den}: {x:e}"
    );
    let f = fraction(x, lo, hi);
    assert!(
        f.is_finite() && (-1e-9..=1.0 + 1e-9).contains(&f),
        "{range:?}: {x:e} at {f}"
    );
    let _ = significant(x, 3);
}

fn bounds(values: &[f64]) {
    let mut b = Bounds::default();
    for &v in values.iter().filter(|v| v.is_finite()) {
        b.add(v);
    }
    let (lo, hi) = b.padded(0.05);
    assert!(
        lo < hi && (hi - lo).is_finite(),
        "{values:?}: ({lo:e}, {hi:e})"
    );
}

/// FLL terms with `n` parameters, by name.
const TERMS: [(&str, usize); 10] = [
    ("Triangle", 3),
    ("Trapezoid", 4),
    ("Gaussian", 2),
    ("Bell", 3),
    ("Sigmoid", 2),
    ("Discrete", 6),
    ("Ramp", 2),
    ("Rectangle", 2),
    ("Cosine", 2),
    ("SShape", 2),
];

/// One input over `range` with one term from the input (its shape and parameters), one
/// output, one rule: its figures, drawn as SVG (rasterising would dominate the run).
fn figure(range: (f64, f64), r: &mut Reader<'_>) {
    let (kind, n) = TERMS[usize::from(r.byte()) % TERMS.len()];
    let params: Vec<String> = (0..n).map(|_| format!("{:e}", r.f64())).collect();
    let fll = format!(
        "Engine: f\nInputVariable: x\n  range: {:e} {:e}\n  lock-range: false\n  \
         term: a {kind} {}\nOutputVariable: y\n  range: 0 1\n  aggregation: Maximum\n  \
         defuzzifier: Centroid 100\n  default: nan\n  term: t Triangle 0 0.5 1\n\
         RuleBlock:\n  conjunction: Minimum\n  implication: Minimum\n  \
         rule: if x is a then y is t\n",
        range.0,
        range.1,
        params.join(" ")
    );
    let Ok(doc) = spacearm_fuzzy::parse_fll(&fll) else {
        return;
    };
    let Ok(engine) = spacearm_fuzzy::Engine::new(&doc.system, doc.options()) else {
        return;
    };
    match fis_figures(&doc.system, &engine, 2) {
        Err(e) => {
            let msg = e.to_string();
            assert!(msg.len() < 400 && !msg.contains('\n'), "{msg}");
        }
        Ok(figs) => {
            for (stem, fig) in figs {
                let svg = spacearm_plot::svg::render_svg(&fig);
                assert!(
                    svg.ends_with("</svg>\n") || svg.ends_with("</svg>"),
                    "{stem}"
                );
                for bad in ["NaN", "inf"] {
                    assert!(!svg.contains(bad), "{stem}: {bad} in\n{fll}");
                }
            }
        }
    }
}
