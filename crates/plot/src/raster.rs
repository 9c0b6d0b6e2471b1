//! PNG from SVG text: parsed by usvg with the embedded font (loaded into its font database once
//! per process; no system fonts), rasterised by resvg onto a white pixmap, encoded as 8-bit RGB.

use std::sync::{Arc, LazyLock};

use resvg::tiny_skia::{Pixmap, Transform};
use resvg::usvg::{self, fontdb};

use crate::text::{FONT_BYTES, FONT_FAMILY};

/// Why a PNG could not be made.
#[derive(Debug, thiserror::Error)]
pub enum RasterError {
    /// The SVG text does not parse (not one this crate wrote).
    #[error("the figure's SVG does not parse: {0}")]
    Svg(#[from] usvg::Error),
    /// No pixmap of this width × height, px, can be made (zero, or too large).
    #[error("cannot make a {0}×{1} image")]
    Size(u32, u32),
    /// The PNG encoder failed.
    #[error("PNG encoding failed: {0}")]
    Png(#[from] png::EncodingError),
}

static FONTS: LazyLock<Arc<fontdb::Database>> = LazyLock::new(|| {
    let mut db = fontdb::Database::new();
    db.load_font_source(fontdb::Source::Binary(Arc::new(FONT_BYTES)));
    db.set_sans_serif_family(FONT_FAMILY);
    Arc::new(db)
});

/// The pixels of `svg` at its own size, premultiplied RGBA (opaque: the background is white).
pub fn rasterise(svg: &str) -> Result<Pixmap, RasterError> {
    let options = usvg::Options {
        font_family: FONT_FAMILY.to_string(),
        fontdb: FONTS.clone(),
        ..usvg::Options::default()
    };
    let tree = usvg::Tree::from_str(svg, &options)?;
    let size = tree.size().to_int_size();
    let (w, h) = (size.width(), size.height());
    // White from the start: one pass over the memory instead of zeroing and then filling.
    let bytes = (w as usize) * (h as usize) * 4;
    let mut pixmap = Pixmap::from_vec(vec![255; bytes], size).ok_or(RasterError::Size(w, h))?;
    resvg::render(&tree, Transform::identity(), &mut pixmap.as_mut());
    Ok(pixmap)
}

/// `pixmap` as a PNG file's bytes. The canvas starts opaque and everything is painted over it,
/// so the premultiplied pixels are plain RGBA with alpha 255 throughout; they are encoded as
/// they are (dropping the alpha byte first would cost more than the Paeth filter and fdeflate's
/// fastest mode save on it: after filtering, the alpha bytes are zeros and compress away).
pub fn encode_png(pixmap: &Pixmap) -> Result<Vec<u8>, RasterError> {
    let mut out = Vec::with_capacity(pixmap.data().len() / 16);
    {
        let mut enc = png::Encoder::new(&mut out, pixmap.width(), pixmap.height());
        enc.set_color(png::ColorType::Rgba);
        enc.set_depth(png::BitDepth::Eight);
        enc.set_compression(png::Compression::Fastest);
        enc.set_filter(png::Filter::Paeth);
        let mut w = enc.write_header()?;
        w.write_image_data(pixmap.data())?;
        w.finish()?;
    }
    Ok(out)
}

/// The PNG of `svg`.
pub fn svg_to_png(svg: &str) -> Result<Vec<u8>, RasterError> {
    encode_png(&rasterise(svg)?)
}
