//! Figures of spacearm: the whole stack from data to image bytes, with no file I/O.
//!
//! - [`figure`]: the figure model, plain data in data units (panels, series, markers, event
//!   lines, bars, heat maps, legends, titles), and [`palette`], the fixed colours;
//! - [`scale`]: axis ranges, nice tick steps and labels, equal aspect, per-column thinning;
//! - [`layout`]: where everything goes in pixels (titles that never run into the tag);
//! - [`svg`]: the SVG text of a figure; [`raster`]: that SVG rasterised to PNG (resvg, with the
//!   embedded font of [`text`]), so that the PNG and the SVG agree by construction;
//! - [`record_figures`]: the figures of closed-loop runs ([`spacearm_sim::Record`]);
//!   [`path_figures`]: the end-effector path in the arm's world and a free base's drift;
//!   [`lap`]: a periodic path's first lap; [`fuzzy_figures`]: membership functions and
//!   control surfaces of fuzzy systems;
//! - [`animation`]: the arm's joints, links and base body over a run, plain data for a viewer;
//!   a planar arm in its plane, a URDF tree in 3D, from the robot behind the run.
//!
//! ```
//! use spacearm_plot::figure::{Figure, Panel, Series, Stroke};
//! use spacearm_plot::palette;
//!
//! let mut panel = Panel::time("y (m)");
//! panel.series.push(Series::time(&[0.0, 1.0, 2.0], &[0.0, 1.0, 0.5], palette::run(0), Stroke::Solid).label("y"));
//! let fig = Figure::new("A ramp", "", vec![panel]);
//! let out = spacearm_plot::render(&fig)?;
//! assert!(out.svg.contains("A ramp"));
//! assert_eq!(&out.png[..4], b"\x89PNG");
//! # Ok::<(), spacearm_plot::raster::RasterError>(())
//! ```
#![warn(missing_docs)]

pub mod animation;
pub mod figure;
pub mod fuzzy_figures;
pub mod lap;
pub mod layout;
pub mod palette;
pub mod path_figures;
pub mod raster;
pub mod record_figures;
pub mod scale;
pub mod svg;
pub mod text;

pub use figure::Figure;
pub use raster::RasterError;

/// A figure drawn both ways.
#[derive(Debug, Clone)]
pub struct Rendered {
    /// The SVG text.
    pub svg: String,
    /// The PNG bytes, rasterised from that SVG (so the two agree).
    pub png: Vec<u8>,
}

/// The SVG of `fig` and the PNG rasterised from it.
///
/// # Errors
///
/// [`RasterError`] when the image cannot be allocated (a zero or huge size) or encoded.
pub fn render(fig: &Figure) -> Result<Rendered, RasterError> {
    let l = layout::layout(fig);
    let svg = svg::render_svg_with(fig, &l);
    // The rasteriser's canvas starts white: painting the page again would only cost time.
    let (w, h) = l.pixel_size();
    let png = raster::svg_to_png(&svg::without_background(&svg, w, h))?;
    Ok(Rendered { svg, png })
}
