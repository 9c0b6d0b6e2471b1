//! Plot plumbing shared by every command that draws: the embedded font.
//!
//! The font is compiled into the binary so that plotting needs no system font libraries at build
//! or run time (DejaVu Sans, licence in `assets/fonts/DejaVuSans-COPYRIGHT`).

use std::sync::Once;

/// The family name every chart in spacearm uses.
pub const FONT: &str = "sans-serif";

static FONT_BYTES: &[u8] = include_bytes!("../assets/fonts/DejaVuSans.ttf");

/// Register the embedded font with plotters, once per process. Call before drawing any text.
pub fn ensure_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // The bytes are a font we ship; failing to parse them is a build defect, not bad input.
        if plotters::style::register_font(FONT, plotters::style::FontStyle::Normal, FONT_BYTES)
            .is_err()
        {
            panic!("embedded DejaVu Sans font failed to load");
        }
    });
}
