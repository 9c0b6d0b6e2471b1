//! Power-of-two rescaling of extreme ranges, so that no intermediate overflows or underflows.

use crate::FuzzyError;
use crate::mf::MembershipFunction;

/// Variables whose range reaches beyond 2^`FRAME_EXP` in magnitude (outputs: or stays below
/// 2^−`FRAME_EXP`) are computed on an axis rescaled by a power of two, so that the squares in
/// the centroid integrals and the differences in the membership functions neither overflow
/// nor underflow. Power-of-two scaling is exact, so it changes no result bit; ranges within
/// these bounds (all practical ones) are not rescaled at all.
const FRAME_EXP: i32 = 400;

/// 2^k for k in [-1022, 1023].
fn pow2(k: i32) -> f64 {
    debug_assert!((-1022..=1023).contains(&k));
    f64::from_bits(((k + 1023) as u64) << 52)
}

/// Exponent e with 2^e ≤ m < 2^(e+1), for finite m > 0 (subnormals included).
fn exponent(m: f64) -> i32 {
    let biased = ((m.to_bits() >> 52) & 0x7ff) as i32;
    if biased == 0 {
        // Subnormal: m = mantissa · 2^-1074.
        63 - (m.to_bits().leading_zeros() as i32) - 1074
    } else {
        biased - 1023
    }
}

/// The power of two by which a variable's axis is multiplied before computing with it: 1
/// unless the range reaches beyond 2^FRAME_EXP in magnitude (or, with `up`, stays below
/// 2^−FRAME_EXP); then the range's magnitude is brought to that bound.
pub(super) fn frame(range: [f64; 2], up: bool) -> f64 {
    let m = range[0].abs().max(range[1].abs());
    if m == 0.0 {
        return 1.0;
    }
    let e = exponent(m);
    if e >= FRAME_EXP {
        pow2(FRAME_EXP - e)
    } else if up && e < -FRAME_EXP {
        pow2(-FRAME_EXP - e)
    } else {
        1.0
    }
}

/// Scaled ranges stay below 2^`RANGE_EXP` in magnitude, so that their width stays finite.
const RANGE_EXP: i32 = 1020;

/// The exact strategies' products of a term's width and position (its area and first moment)
/// stay at or above 2^−`MOMENT_EXP`: 53 bits above the subnormals, so none loses precision.
const MOMENT_EXP: i32 = 969;

/// The power of two by which a Mamdani output's axis is multiplied for the exact strategies,
/// from its range and the `supports` of the terms its rules use (each within the range, or
/// the whole range for terms that are nowhere 0 or negated). Like [`frame`] it is 1 where
/// nothing can overflow or underflow, so ordinary systems are computed unscaled; unlike it,
/// it is chosen from where the terms are, not from the range alone: a term of width 0.5 in a
/// range of ±1e300 was rescaled with the range, by 2^−596, and its first moment underflowed
/// to 0 (the centroid came out 0 for 0.75). `Err(i)`: no power of two carries support `i`
/// beside the others and the range.
pub(super) fn exact_frame(range: [f64; 2], supports: &[(f64, f64)]) -> Result<f64, usize> {
    let magnitude = |(l, r): (f64, f64)| l.abs().max(r.abs());
    let r = magnitude((range[0], range[1]));
    if r == 0.0 {
        return Ok(1.0);
    }
    let extent = supports.iter().map(|&s| magnitude(s)).fold(0.0, f64::max);
    let e = exponent(if extent > 0.0 { extent } else { r });
    let k_hi = (FRAME_EXP - e).min(RANGE_EXP - exponent(r));
    // Needed: every term's moments normal. Wanted too, as `frame` does: the extent brought up
    // to 2^-FRAME_EXP when it is below.
    let (mut k_lo, mut narrowest) = (i32::MIN, 0);
    for (i, &(l, u)) in supports.iter().enumerate() {
        let half = u / 2.0 - l / 2.0;
        if half.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
            continue;
        }
        // 2k + log2(width · position) >= -MOMENT_EXP, with log2 of the product from below.
        let moment_exp = exponent(half) + 1 + exponent(magnitude((l, u)));
        let need = (1 - MOMENT_EXP - moment_exp).div_euclid(2);
        if need > k_lo {
            (k_lo, narrowest) = (need, i);
        }
    }
    if k_lo > k_hi {
        return Err(narrowest);
    }
    let wanted = if e < -FRAME_EXP { -FRAME_EXP - e } else { 0 };
    Ok(pow2(wanted.clamp(k_lo, k_hi)))
}

/// `mf` on the axis multiplied by `scale`, checked to be computable there: its parameters
/// finite and their differences too. `scale` = 1 changes nothing but the check.
pub(super) fn on_axis(
    mf: MembershipFunction,
    scale: f64,
    variable: &str,
    term: &str,
    range: [f64; 2],
) -> Result<MembershipFunction, FuzzyError> {
    let params = mf.params();
    let out_of_scale = |reason| FuzzyError::OutOfScale {
        variable: variable.to_string(),
        term: term.to_string(),
        params: params.clone(),
        min: range[0],
        max: range[1],
        reason,
    };
    let scaled = if scale == 1.0 {
        mf
    } else {
        MembershipFunction::from_matlab(mf.matlab_name(), &mf.scaled_params(scale), variable, term)
            .map_err(|_| {
                out_of_scale("rescaled with its range by a power of two, a parameter would overflow or a width vanish")
            })?
    };
    if !scaled.widths_finite() {
        return Err(out_of_scale(
            "two of its parameters are so far apart that their difference overflows",
        ));
    }
    Ok(scaled)
}
