//! Reading input files with errors that say where: `FILE:LINE:COL: key …: what was expected`.
//! The reading itself lives in `spacearm_scenario::load`, shared with the Python package.

pub use spacearm_scenario::load::{
    ReadLimit, locate, parse_toml, read_at_most, read_text, toml_value,
};

/// A clap value parser for finite numbers: NaN and infinities are bad input, not values.
pub fn finite_f64(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        Ok(_) => Err(format!("expected a finite number, got {s}")),
        Err(_) => Err(format!("expected a number, got {s:?}")),
    }
}
