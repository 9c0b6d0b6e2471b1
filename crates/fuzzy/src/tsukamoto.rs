//! Tsukamoto's inference: an output term that is monotonic stands for one value at a firing
//! strength w, the x at which the term reaches w; the output is the weighted average of
//! those values. fuzzylite 6 computes that x per term class, and where its answer departs
//! from the exact inverse the engine gives fuzzylite's (it is what its examples record):
//!
//! * Ramp from s to e (`linsmf [s e]`, `linzmf [e s]`): s + w (e − s), the exact inverse.
//! * Sigmoid with slope a at c (`sigmf [a c]`): c − ln(1/w − 1) / a, the exact inverse;
//!   within 10⁻⁶ of w = 1 (or 0) it takes the end of the output range the sigmoid rises
//!   towards (or comes from), where the inverse is infinite.
//! * SShape from s to e (`smf [s e]`, s < e, d = e − s): of the two points
//!   s + d √(w/2) (the inverse of the lower half) and e + d √((1 − w)/2), the one whose
//!   degree is nearer w. Exact for w ≤ 1/2; above, fuzzylite keeps the first point while
//!   its degree is nearer w than 1 is, then jumps past e.
//! * ZShape from s to e (`zmf [s e]`): its mirror, s + d √((1 − w)/2) against e + d √(w/2).
//! * Concave with inflection i and end e (`concave [i e]`): (i − e)/μ(w) + 2e − i, the
//!   inverse of the rising (i < e) or falling (i > e) branch taken at the term's degree
//!   *at w itself* (1 within 10⁻⁶ of e, as fuzzylite compares), which is min(w, e) rising
//!   and max(w, e) falling.

use crate::mf::MembershipFunction;

/// fuzzylite's tolerance for "equal" (its `fuzzylite::macheps`).
const EQUAL: f64 = 1e-6;

/// Whether `mf` is a term Tsukamoto's inference can invert (fuzzylite's monotonic classes).
pub(crate) fn is_monotonic(mf: &MembershipFunction) -> bool {
    use MembershipFunction as M;
    match *mf {
        M::LinearS { .. } | M::LinearZ { .. } | M::Sigmoid { .. } => true,
        M::SShaped { a, b } | M::ZShaped { a, b } => a < b,
        M::Concave { inflection, end } => inflection != end,
        _ => false,
    }
}

/// The value term `mf` stands for at firing strength `w` ∈ (0, 1], on an output ranging over
/// `[lo, hi]` (see the module's documentation). `mf` must be [`is_monotonic`].
pub(crate) fn value(mf: &MembershipFunction, w: f64, lo: f64, hi: f64) -> f64 {
    use MembershipFunction as M;
    match *mf {
        M::LinearS { a, b } => a + w * (b - a),
        M::LinearZ { a, b } => b + w * (a - b),
        M::Sigmoid { a, c } => {
            if (w - 1.0).abs() < EQUAL {
                if a >= 0.0 { hi } else { lo }
            } else if w.abs() < EQUAL {
                if a >= 0.0 { lo } else { hi }
            } else {
                c + (1.0 / w - 1.0).ln() / -a
            }
        }
        M::SShaped { a, b } => {
            let d = b - a;
            nearer(
                mf,
                w,
                a + d * (0.5 * w).sqrt(),
                b + d * (0.5 * (1.0 - w)).sqrt(),
            )
        }
        M::ZShaped { a, b } => {
            let d = b - a;
            nearer(
                mf,
                w,
                a + d * (0.5 * (1.0 - w)).sqrt(),
                b + d * (0.5 * w).sqrt(),
            )
        }
        M::Concave {
            inflection: i,
            end: e,
        } => (i - e) / concave_at(i, e, w) + 2.0 * e - i,
        _ => unreachable!("tsukamoto::value of a term that is not monotonic"),
    }
}

/// fuzzylite's Concave at `x`, which is 1 within 10⁻⁶ of the end too.
fn concave_at(i: f64, e: f64, x: f64) -> f64 {
    let at_end = (x - e).abs() < EQUAL;
    if i <= e && x < e && !at_end {
        (e - i) / (2.0 * e - i - x)
    } else if i > e && x > e && !at_end {
        (i - e) / (-2.0 * e + i + x)
    } else {
        1.0
    }
}

/// `p` if its degree is strictly nearer `w` than `q`'s, else `q`.
fn nearer(mf: &MembershipFunction, w: f64, p: f64, q: f64) -> f64 {
    if (w - mf.eval(p)).abs() < (w - mf.eval(q)).abs() {
        p
    } else {
        q
    }
}
