//! The one font of every figure, compiled in, and text widths measured with it.
//!
//! DejaVu Sans (licence in `assets/fonts/DejaVuSans-COPYRIGHT`) is embedded so that drawing needs
//! no system font at build or run time, and so that the layout measures labels with the very
//! font the PNG is rasterised with.

use std::sync::LazyLock;

use skrifa::instance::{LocationRef, Size};
use skrifa::{FontRef, GlyphId, MetadataProvider};

/// The font file.
pub static FONT_BYTES: &[u8] = include_bytes!("../assets/fonts/DejaVuSans.ttf");

/// Its family name, as SVG text names it.
pub const FONT_FAMILY: &str = "DejaVu Sans";

/// Distance from the baseline to the middle of a capital letter, in em: adding it to a centre
/// line gives the baseline that centres text on it.
pub const CAP_MIDDLE: f64 = 0.36;

struct Advances {
    /// Advance widths of the ASCII characters, em.
    ascii: [f32; 128],
    font: FontRef<'static>,
}

static ADVANCES: LazyLock<Advances> = LazyLock::new(|| {
    // The bytes are a font we ship; failing to parse them is a build defect, not bad input.
    let font = FontRef::new(FONT_BYTES).expect("embedded DejaVu Sans font failed to parse");
    let mut ascii = [0.0; 128];
    for (c, w) in ascii.iter_mut().enumerate() {
        *w = advance(&font, char::from(c as u8));
    }
    Advances { ascii, font }
});

fn advance(font: &FontRef<'_>, c: char) -> f32 {
    let glyph = font.charmap().map(c).unwrap_or(GlyphId::NOTDEF);
    font.glyph_metrics(Size::new(1.0), LocationRef::default())
        .advance_width(glyph)
        .unwrap_or(0.6)
}

/// Advance width of `c`, em.
pub fn char_em(c: char) -> f32 {
    let a = &*ADVANCES;
    match a.ascii.get(c as usize) {
        Some(w) => *w,
        None => advance(&a.font, c),
    }
}

/// Width of `text` set at `size` px, from the glyph advances (no kerning: DejaVu's kerning moves
/// a label by a pixel or two at most): `size` times the advances summed in order, so a width
/// can also be grown one character at a time with [`char_em`].
pub fn text_width(text: &str, size: f64) -> f64 {
    let em: f32 = text.chars().map(char_em).sum();
    f64::from(em) * size
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn widths_add_up_and_scale_with_size() {
        let a = text_width("joint 1", 14.0);
        assert!(a > 30.0 && a < 70.0, "{a}");
        assert!((text_width("joint 1joint 1", 14.0) - 2.0 * a).abs() < 1e-9);
        assert!((text_width("joint 1", 28.0) - 2.0 * a).abs() < 1e-9);
        assert_eq!(text_width("", 20.0), 0.0);
        // Greek and other non-ASCII labels are measured too, and a wide letter is wider.
        assert!(text_width("θ", 14.0) > 0.0);
        assert!(text_width("W", 14.0) > text_width("i", 14.0));
    }
}
