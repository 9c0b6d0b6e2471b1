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
