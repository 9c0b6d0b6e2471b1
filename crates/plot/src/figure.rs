//! The figure model: plain data describing what a figure shows, in data units.
//!
//! A [`Figure`] is a title, an optional tag (the case name, shown right of the title) and a
//! stack of [`Panel`]s. A panel holds line [`Series`], [`Marker`]s, vertical event lines
//! ([`VLine`]), text [`Annotation`]s, horizontal [`Bar`]s or a [`HeatMap`]. Nothing here knows
//! about pixels: [`crate::layout`] places it, [`crate::svg`] and [`crate::raster`] draw it.

/// An sRGB colour.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Colour {
    /// Red, 0–255.
    pub r: u8,
    /// Green, 0–255.
    pub g: u8,
    /// Blue, 0–255.
    pub b: u8,
}

impl Colour {
    /// The colour of these sRGB components.
    pub const fn rgb(r: u8, g: u8, b: u8) -> Self {
        Colour { r, g, b }
    }

    /// `#rrggbb`.
    pub fn hex(self) -> String {
        format!("#{:02x}{:02x}{:02x}", self.r, self.g, self.b)
    }
}

/// How a line is stroked.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stroke {
    /// Measured or simulated values.
    Solid,
    /// Reference lines (desired values): drawn on top of the solid ones.
    Dashed,
}

/// A polyline in data units. Non-finite points break the line.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// The vertices (x, y), data units, in drawing order.
    pub points: Vec<(f64, f64)>,
    /// Line colour.
    pub colour: Colour,
    /// Solid or dashed.
    pub stroke: Stroke,
    /// Stroke width, px.
    pub width: f64,
    /// Shown in the legend when present.
    pub label: Option<String>,
    /// x never decreases (a time series): the renderer may thin it per pixel column.
    pub x_sorted: bool,
}

/// Default stroke width of data lines, px.
pub const LINE_WIDTH: f64 = 2.0;

impl Series {
    /// A time series: `y` over non-decreasing `t` (pairs up to the shorter of the two).
    pub fn time(t: &[f64], y: &[f64], colour: Colour, stroke: Stroke) -> Self {
        Series {
            points: t.iter().copied().zip(y.iter().copied()).collect(),
            colour,
            stroke,
            width: LINE_WIDTH,
            label: None,
            x_sorted: true,
        }
    }

    /// A path in the x–y plane.
    pub fn xy(x: &[f64], y: &[f64], colour: Colour, stroke: Stroke) -> Self {
        Series {
            x_sorted: false,
            ..Series::time(x, y, colour, stroke)
        }
    }

    /// Any polyline.
    pub fn points(points: Vec<(f64, f64)>, colour: Colour, stroke: Stroke) -> Self {
        Series {
            points,
            colour,
            stroke,
            width: LINE_WIDTH,
            label: None,
            x_sorted: false,
        }
    }

    /// This series with a legend entry.
    pub fn label(mut self, label: impl Into<String>) -> Self {
        self.label = Some(label.into());
        self
    }

    /// This series with another stroke width, px.
    pub fn width(mut self, width: f64) -> Self {
        self.width = width;
        self
    }
}

/// The shape of a [`Marker`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MarkerShape {
    /// A disc (a start point).
    Circle,
    /// A square on its corner (an event such as a release).
    Diamond,
}

/// A point of interest (start, release), filled with `colour` and rimmed in black.
#[derive(Debug, Clone, PartialEq)]
pub struct Marker {
    /// Where, data units.
    pub at: (f64, f64),
    /// Fill colour.
    pub colour: Colour,
    /// Its shape.
    pub shape: MarkerShape,
    /// Shown in the legend when present.
    pub label: Option<String>,
}

/// A vertical line across the plot at `x` marking an event, labelled at its top.
#[derive(Debug, Clone, PartialEq)]
pub struct VLine {
    /// Where, data units of the x axis.
    pub x: f64,
    /// The text at its top.
    pub label: String,
    /// Line and text colour.
    pub colour: Colour,
}

/// Text centred just above a data point (e.g. the name of a membership function at its peak).
#[derive(Debug, Clone, PartialEq)]
pub struct Annotation {
    /// The data point the text sits above.
    pub at: (f64, f64),
    /// The text.
    pub text: String,
    /// Text colour.
    pub colour: Colour,
}

/// One horizontal bar of a bar panel: its value is printed at its end.
#[derive(Debug, Clone, PartialEq)]
pub struct Bar {
    /// The category, written on the y axis.
    pub label: String,
    /// Its length, in the x axis's unit.
    pub value: f64,
}

/// Values on a regular grid over a rectangle, coloured on the sequential palette, with a
/// colour bar beside the plot.
#[derive(Debug, Clone, PartialEq)]
pub struct HeatMap {
    /// Extent along x, data units.
    pub x: (f64, f64),
    /// Extent along y, data units.
    pub y: (f64, f64),
    /// Grid cells along x.
    pub columns: usize,
    /// Grid cells along y.
    pub rows: usize,
    /// `values[row * columns + column]`, row 0 at the bottom (low y), column 0 at low x.
    pub values: Vec<f64>,
    /// The values mapped to the ends of the palette.
    pub range: (f64, f64),
    /// The colour bar's caption.
    pub label: String,
}

/// How an axis range is found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Range {
    /// From the data, padded by this fraction of the span on each side.
    Auto {
        /// The fraction of the data's span added beyond each end (0.05 for 5 %).
        pad: f64,
    },
    /// Exactly these ends.
    Fixed(f64, f64),
}

/// One plot with its axes and its legend (or colour bar) strip.
#[derive(Debug, Clone, PartialEq)]
pub struct Panel {
    /// The x axis's caption, with its unit (`t (s)`).
    pub x_label: String,
    /// The y axis's caption, with its unit.
    pub y_label: String,
    /// How the x range is found.
    pub x_range: Range,
    /// How the y range is found.
    pub y_range: Range,
    /// A data unit is as long on both axes (x–y paths).
    pub equal_aspect: bool,
    /// Stacked panels share this x axis: only the bottom one is labelled.
    pub shared_x: bool,
    /// Light grid lines at the ticks.
    pub grid: bool,
    /// Lines, drawn solid first and dashed on top, each group in order.
    pub series: Vec<Series>,
    /// Points of interest, drawn over the lines.
    pub markers: Vec<Marker>,
    /// Vertical event lines.
    pub vlines: Vec<VLine>,
    /// Text labels in the plot.
    pub annotations: Vec<Annotation>,
    /// When not empty, a bar panel: one bar per entry, the first on top, categories on y.
    pub bars: Vec<Bar>,
    /// A heat map under everything else, with a colour bar instead of a legend.
    pub heat_map: Option<HeatMap>,
}

impl Panel {
    fn empty(x_label: String, y_label: String, x_range: Range, y_range: Range) -> Self {
        Panel {
            x_label,
            y_label,
            x_range,
            y_range,
            equal_aspect: false,
            shared_x: false,
            grid: true,
            series: Vec::new(),
            markers: Vec::new(),
            vlines: Vec::new(),
            annotations: Vec::new(),
            bars: Vec::new(),
            heat_map: None,
        }
    }

    /// Signals over time: x is exactly the sampled interval, y padded by 5 %.
    pub fn time(y_label: impl Into<String>) -> Self {
        Panel {
            shared_x: true,
            ..Panel::empty(
                "t (s)".into(),
                y_label.into(),
                Range::Auto { pad: 0.0 },
                Range::Auto { pad: 0.05 },
            )
        }
    }

    /// The x–y plane in metres, equal scales.
    pub fn xy() -> Self {
        Panel {
            equal_aspect: true,
            ..Panel::empty(
                "x (m)".into(),
                "y (m)".into(),
                Range::Auto { pad: 0.06 },
                Range::Auto { pad: 0.06 },
            )
        }
    }

    /// Fixed ranges on both axes.
    pub fn fixed(
        x_label: impl Into<String>,
        y_label: impl Into<String>,
        x: (f64, f64),
        y: (f64, f64),
    ) -> Self {
        Panel::empty(
            x_label.into(),
            y_label.into(),
            Range::Fixed(x.0, x.1),
            Range::Fixed(y.0, y.1),
        )
    }

    /// Horizontal bars, values along x.
    pub fn bars(x_label: impl Into<String>, bars: Vec<Bar>) -> Self {
        Panel {
            bars,
            ..Panel::empty(
                x_label.into(),
                String::new(),
                Range::Auto { pad: 0.12 },
                Range::Auto { pad: 0.0 },
            )
        }
    }

    /// A heat map filling the plot, no grid.
    pub fn heat_map(x_label: impl Into<String>, y_label: impl Into<String>, map: HeatMap) -> Self {
        let (x, y) = (map.x, map.y);
        Panel {
            grid: false,
            heat_map: Some(map),
            ..Panel::fixed(x_label, y_label, x, y)
        }
    }

    /// The legend entries: labelled series, then labelled markers.
    pub fn legend(&self) -> impl Iterator<Item = LegendEntry<'_>> {
        let lines = self.series.iter().filter_map(|s| {
            s.label.as_deref().map(|label| LegendEntry {
                label,
                colour: s.colour,
                glyph: Glyph::Line(s.stroke),
            })
        });
        let markers = self.markers.iter().filter_map(|m| {
            m.label.as_deref().map(|label| LegendEntry {
                label,
                colour: m.colour,
                glyph: Glyph::Marker(m.shape),
            })
        });
        lines.chain(markers)
    }
}

/// One row of a legend.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LegendEntry<'a> {
    /// The text.
    pub label: &'a str,
    /// The colour of its glyph.
    pub colour: Colour,
    /// What is drawn before the text.
    pub glyph: Glyph,
}

/// The sample drawn beside a legend entry.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Glyph {
    /// A short line stroked as the series is.
    Line(Stroke),
    /// The marker's shape.
    Marker(MarkerShape),
}

/// Figure width, px.
pub const WIDTH: u32 = 1000;
/// Height of a one-panel figure with a one-line title, px.
pub const SINGLE_HEIGHT: u32 = 650;
/// Height of a one-line title strip, px; a wrapped title adds lines below.
pub const TITLE_HEIGHT: u32 = 44;
/// Height of each panel of a stack, px.
pub const STACKED_PANEL_HEIGHT: u32 = 290;

/// A whole figure: what a PNG or an SVG file shows.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// The title, wrapped when it does not fit beside the tag.
    pub title: String,
    /// A short name shown in grey right of the title (the case); empty for none.
    pub tag: String,
    /// The panels, top to bottom.
    pub panels: Vec<Panel>,
    /// Width, px.
    pub width: u32,
    /// Height of the panels together (below the title), px.
    pub body_height: u32,
}

impl Figure {
    /// One panel fills the classic 1000×650; stacked panels get a fixed height each so that
    /// their plots stay readable.
    pub fn new(title: impl Into<String>, tag: impl Into<String>, panels: Vec<Panel>) -> Self {
        let n = panels.len().max(1) as u32;
        let body_height = if n == 1 {
            SINGLE_HEIGHT - TITLE_HEIGHT
        } else {
            n * STACKED_PANEL_HEIGHT
        };
        Figure {
            title: title.into(),
            tag: tag.into(),
            panels,
            width: WIDTH,
            body_height,
        }
    }
}
