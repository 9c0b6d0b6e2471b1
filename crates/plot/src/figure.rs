//! The figure model: plain data describing what a figure shows, in data units.
//!
//! A [`Figure`] is a title, an optional tag (the case name, shown right of the title) and a
//! stack of [`Panel`]s. A panel holds line [`Series`], [`Marker`]s, vertical event lines
//! ([`VLine`]), text [`Annotation`]s, horizontal [`Bar`]s or a [`HeatMap`]. Nothing here knows
//! about pixels: [`crate::layout`] places it, [`crate::svg`] and [`crate::raster`] draw it.

/// An sRGB colour.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Colour {
    pub r: u8,
    pub g: u8,
    pub b: u8,
}

impl Colour {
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
    Solid,
    /// Reference lines (desired values): drawn on top of the solid ones.
    Dashed,
}

/// A polyline in data units. Non-finite points break the line.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    pub points: Vec<(f64, f64)>,
    pub colour: Colour,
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

    pub fn label(mut self, label: impl Into<String>) -> Self {
        self.label = Some(label.into());
        self
    }

    pub fn width(mut self, width: f64) -> Self {
        self.width = width;
        self
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MarkerShape {
    Circle,
    Diamond,
}

/// A point of interest (start, release), filled with `colour` and rimmed in black.
#[derive(Debug, Clone, PartialEq)]
pub struct Marker {
    pub at: (f64, f64),
    pub colour: Colour,
    pub shape: MarkerShape,
    pub label: Option<String>,
}

/// A vertical line across the plot at `x` marking an event, labelled at its top.
#[derive(Debug, Clone, PartialEq)]
pub struct VLine {
    pub x: f64,
    pub label: String,
    pub colour: Colour,
}

/// Text centred just above a data point (e.g. the name of a membership function at its peak).
#[derive(Debug, Clone, PartialEq)]
pub struct Annotation {
    pub at: (f64, f64),
    pub text: String,
    pub colour: Colour,
}

/// One horizontal bar of a bar panel: its value is printed at its end.
#[derive(Debug, Clone, PartialEq)]
pub struct Bar {
    pub label: String,
    pub value: f64,
}

/// Values on a regular grid over a rectangle, coloured on the sequential palette, with a
/// colour bar beside the plot.
#[derive(Debug, Clone, PartialEq)]
pub struct HeatMap {
    /// Extent along x and y, data units.
    pub x: (f64, f64),
    pub y: (f64, f64),
    pub columns: usize,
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
    Auto { pad: f64 },
    /// Exactly these ends.
    Fixed(f64, f64),
}

/// One plot with its axes and its legend (or colour bar) strip.
#[derive(Debug, Clone, PartialEq)]
pub struct Panel {
    pub x_label: String,
    pub y_label: String,
    pub x_range: Range,
    pub y_range: Range,
    /// A data unit is as long on both axes (x–y paths).
    pub equal_aspect: bool,
    /// Stacked panels share this x axis: only the bottom one is labelled.
    pub shared_x: bool,
    /// Light grid lines at the ticks.
    pub grid: bool,
    pub series: Vec<Series>,
    pub markers: Vec<Marker>,
    pub vlines: Vec<VLine>,
    pub annotations: Vec<Annotation>,
    /// When not empty, a bar panel: one bar per entry, the first on top, categories on y.
    pub bars: Vec<Bar>,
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
    pub label: &'a str,
    pub colour: Colour,
    pub glyph: Glyph,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Glyph {
    Line(Stroke),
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
    pub title: String,
    /// A short name shown in grey right of the title (the case); empty for none.
    pub tag: String,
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
