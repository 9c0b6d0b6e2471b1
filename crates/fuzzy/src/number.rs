//! Numbers as text.

/// Shortest text that parses back to the same `f64`, bit for bit; exponent form only for very
/// large or small magnitudes. MATLAB's reader accepts both forms, and so do fuzzylite's.
pub(crate) fn format_number(x: f64) -> String {
    let a = x.abs();
    if a != 0.0 && !(1e-5..1e16).contains(&a) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}
