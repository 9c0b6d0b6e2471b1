//! Where everything of a [`Figure`] goes, in pixels: the title (shrunk or wrapped so that it
//! never runs into the tag), each panel's plot rectangle and legend strip, axis ranges and
//! ticks. Plain numbers, so that tests can check the geometry without rendering.

use crate::figure::{Figure, Panel, Range};
use crate::scale::{Bounds, equal_aspect, fraction, labelled_ticks};
use crate::text::{CAP_MIDDLE, char_em, text_width};

/// Title font sizes tried in turn before the title wraps (at the last one).
pub const TITLE_SIZES: [f64; 3] = [20.0, 18.0, 16.0];
/// Font size of the tag right of the title, px.
pub const TAG_SIZE: f64 = 13.0;
/// Space left and right of the title strip, px.
pub const TITLE_MARGIN: f64 = 12.0;
/// Least space between the title and the tag, px.
pub const TAG_GAP: f64 = 16.0;
/// Font size of tick labels, px.
pub const TICK_SIZE: f64 = 13.0;
/// Font size of the axis captions, px.
pub const DESC_SIZE: f64 = 15.0;
/// Font size of legend entries, px.
pub const LEGEND_SIZE: f64 = 14.0;
/// Height of one legend entry, px.
pub const LEGEND_ROW: f64 = 22.0;
/// Width of a legend entry's line sample, px.
pub const LEGEND_GLYPH: f64 = 30.0;
/// Length of a tick mark outside the plot, px.
pub const TICK_LENGTH: f64 = 5.0;
/// At most this many ticks on x and y (at least [`crate::scale::MIN_TICKS`]).
pub const X_TICKS: usize = 11;
/// At most this many ticks on y.
pub const Y_TICKS: usize = 8;

const Y_LABEL_AREA: f64 = 78.0;
const Y_LABEL_AREA_MAX: f64 = 220.0;
const X_LABEL_AREA_BOTTOM: f64 = 48.0;
const X_LABEL_AREA_INNER: f64 = 26.0;
const BAR_LABEL_AREA_MAX: f64 = 320.0;
const MARGIN_TOP: f64 = 10.0;
const MARGIN_LEFT: f64 = 8.0;
const MARGIN_RIGHT: f64 = 14.0;
const MARGIN_BOTTOM: f64 = 4.0;
const COLOUR_BAR_STRIP: f64 = 150.0;
const COLOUR_BAR_WIDTH: f64 = 22.0;

/// A rectangle in pixels, y pointing down from the top of the image (SVG's convention).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rect {
    /// Left edge, px.
    pub x: f64,
    /// Top edge, px.
    pub y: f64,
    /// Width, px.
    pub w: f64,
    /// Height, px.
    pub h: f64,
}

impl Rect {
    /// Right edge, px.
    pub fn right(&self) -> f64 {
        self.x + self.w
    }

    /// Bottom edge, px.
    pub fn bottom(&self) -> f64 {
        self.y + self.h
    }
}

/// One line of text: `x` is its centre (title lines) or its right end (the tag).
#[derive(Debug, Clone, PartialEq)]
pub struct TextLine {
    /// The text.
    pub text: String,
    /// Its anchor, px (see above).
    pub x: f64,
    /// Its baseline, px from the top.
    pub baseline: f64,
    /// Font size, px.
    pub size: f64,
    /// Its width as measured with the embedded font, px.
    pub width: f64,
}

/// The title strip: the title's lines and the tag.
#[derive(Debug, Clone, PartialEq)]
pub struct TitleLayout {
    /// Centred lines.
    pub lines: Vec<TextLine>,
    /// Right-aligned at its `x`.
    pub tag: Option<TextLine>,
    /// Height of the title strip, px.
    pub height: f64,
}

impl TitleLayout {
    /// Leftmost and rightmost pixel any title line reaches (`None` without a title).
    pub fn extent(&self) -> Option<(f64, f64)> {
        self.lines
            .iter()
            .map(|l| (l.x - l.width / 2.0, l.x + l.width / 2.0))
            .reduce(|a, b| (a.0.min(b.0), a.1.max(b.1)))
    }
}

/// An axis: data range, the pixels its ends map to, and labelled ticks.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    /// The data values at the two ends.
    pub range: (f64, f64),
    /// The pixels the two ends map to (for y the first is the bottom, the larger pixel).
    pub px: (f64, f64),
    /// The ticks: data value and its label.
    pub ticks: Vec<(f64, String)>,
}

impl Axis {
    /// The pixel of data value `v` (linear; outside the range for a value outside it).
    pub fn to_px(&self, v: f64) -> f64 {
        let (r0, r1) = self.range;
        self.px.0 + fraction(v, r0, r1) * (self.px.1 - self.px.0)
    }

    /// Whether `v` lies within the range, ends included.
    pub fn contains(&self, v: f64) -> bool {
        v >= self.range.0.min(self.range.1) && v <= self.range.0.max(self.range.1)
    }
}

/// A heat map's colour bar: the gradient's rectangle and its value axis.
#[derive(Debug, Clone, PartialEq)]
pub struct ColourBar {
    /// The gradient.
    pub rect: Rect,
    /// The value axis along it.
    pub axis: Axis,
    /// Baseline of the caption above it, px.
    pub caption_baseline: f64,
}

/// Where one panel's parts go.
#[derive(Debug, Clone, PartialEq)]
pub struct PanelLayout {
    /// The whole band of the figure this panel owns.
    pub area: Rect,
    /// Where data is drawn.
    pub plot: Rect,
    /// The legend (or colour bar) strip right of the plot.
    pub side: Rect,
    /// The x axis.
    pub x: Axis,
    /// The y axis.
    pub y: Axis,
    /// Whether the x caption is drawn (not on a panel above another that shares its x axis).
    pub show_x_label: bool,
    /// Baseline of the x caption, px.
    pub x_label_baseline: f64,
    /// Baseline of the rotated y label (an x position).
    pub y_label_baseline: f64,
    /// A heat map's colour bar, in the side strip.
    pub colour_bar: Option<ColourBar>,
}

/// A whole figure in pixels.
#[derive(Debug, Clone, PartialEq)]
pub struct Layout {
    /// Image width, px.
    pub width: f64,
    /// Image height, px.
    pub height: f64,
    /// The title strip.
    pub title: TitleLayout,
    /// One per panel of the figure, top to bottom.
    pub panels: Vec<PanelLayout>,
}

impl Layout {
    /// Image size in whole pixels.
    pub fn pixel_size(&self) -> (u32, u32) {
        (self.width.round() as u32, self.height.round() as u32)
    }
}

/// The layout of `fig`.
pub fn layout(fig: &Figure) -> Layout {
    let width = f64::from(fig.width);
    let title = title_layout(&fig.title, &fig.tag, width);
    let top = title.height;
    let side = side_width(fig);
    // Room for the y tick labels: the default unless some label needs more (same for every
    // panel, so that stacked plots line up).
    let mut y_area = Y_LABEL_AREA;
    let mut panels = place_panels(fig, top, side, y_area);
    let widest = panels
        .iter()
        .zip(&fig.panels)
        .filter(|(_, p)| p.bars.is_empty())
        .flat_map(|(l, _)| l.y.ticks.iter())
        .map(|(_, label)| text_width(label, TICK_SIZE))
        .fold(0.0, f64::max);
    let needed = (widest + TICK_LENGTH + 6.0 + 1.6 * DESC_SIZE).ceil();
    if needed > y_area {
        y_area = needed.min(Y_LABEL_AREA_MAX);
        panels = place_panels(fig, top, side, y_area);
    }
    Layout {
        width,
        height: top + f64::from(fig.body_height),
        title,
        panels,
    }
}

fn place_panels(fig: &Figure, top: f64, side: f64, y_area: f64) -> Vec<PanelLayout> {
    let width = f64::from(fig.width);
    let n = fig.panels.len().max(1);
    let band = f64::from(fig.body_height) / n as f64;
    let last = fig.panels.len().saturating_sub(1);
    fig.panels
        .iter()
        .enumerate()
        .map(|(i, panel)| {
            let y0 = (top + i as f64 * band).round();
            let y1 = (top + (i + 1) as f64 * band).round();
            let area = Rect {
                x: 0.0,
                y: y0,
                w: width,
                h: y1 - y0,
            };
            let show_x_label = i == last || !panel.shared_x;
            panel_layout(panel, area, side, y_area, show_x_label)
        })
        .collect()
}

fn panel_layout(
    panel: &Panel,
    area: Rect,
    side_w: f64,
    y_area: f64,
    show_x_label: bool,
) -> PanelLayout {
    let left_area = if panel.bars.is_empty() {
        y_area
    } else {
        bar_label_area(panel)
    };
    let x_area = if show_x_label {
        X_LABEL_AREA_BOTTOM
    } else {
        X_LABEL_AREA_INNER
    };
    let px0 = (area.x + MARGIN_LEFT + left_area).round();
    let px1 = (area.right() - side_w - MARGIN_RIGHT)
        .round()
        .max(px0 + 1.0);
    let py0 = (area.y + MARGIN_TOP).round();
    let py1 = (area.bottom() - MARGIN_BOTTOM - x_area)
        .round()
        .max(py0 + 1.0);
    let plot = Rect {
        x: px0,
        y: py0,
        w: px1 - px0,
        h: py1 - py0,
    };
    let side = Rect {
        x: area.right() - side_w,
        y: area.y,
        w: side_w,
        h: area.h,
    };
    let (x, y) = axes(panel, plot);
    let colour_bar = panel.heat_map.as_ref().map(|m| {
        let rect = Rect {
            x: side.x + 14.0,
            y: plot.y + 28.0,
            w: COLOUR_BAR_WIDTH,
            h: (plot.h - 28.0).max(1.0),
        };
        let range = checked_range(m.range.0, m.range.1);
        ColourBar {
            rect,
            axis: Axis {
                range,
                px: (rect.bottom(), rect.y),
                ticks: labelled_ticks(range, Y_TICKS),
            },
            caption_baseline: plot.y + 14.0,
        }
    });
    PanelLayout {
        area,
        plot,
        side,
        x,
        y,
        show_x_label,
        x_label_baseline: plot.bottom() + 40.0,
        y_label_baseline: px0 - left_area + 0.8 * DESC_SIZE,
        colour_bar,
    }
}

/// The x and y axes of a panel whose plot is `plot`.
fn axes(panel: &Panel, plot: Rect) -> (Axis, Axis) {
    let xpx = (plot.x, plot.right());
    let ypx = (plot.bottom(), plot.y);
    if !panel.bars.is_empty() {
        let n = panel.bars.len();
        let xr = bar_value_range(panel);
        // Bar k sits at y = n − 1 − k: the first bar on top, as a table reads.
        let ticks = (0..n)
            .map(|k| ((n - 1 - k) as f64, panel.bars[k].label.clone()))
            .rev()
            .collect();
        return (
            Axis {
                range: xr,
                px: xpx,
                ticks: labelled_ticks(xr, X_TICKS),
            },
            Axis {
                range: (-0.5, n as f64 - 0.5),
                px: ypx,
                ticks,
            },
        );
    }
    let (xb, yb) = data_bounds(panel);
    let mut xr = resolve(panel.x_range, xb);
    let mut yr = resolve(panel.y_range, yb);
    if panel.equal_aspect {
        (xr, yr) = equal_aspect(xr, yr, plot.w, plot.h);
    }
    let axis = |range: (f64, f64), px, max| Axis {
        range,
        px,
        ticks: labelled_ticks(range, max),
    };
    (axis(xr, xpx, X_TICKS), axis(yr, ypx, Y_TICKS))
}

/// Bounds of the points a panel draws. A point counts only if both coordinates are usable: a
/// NaN y at a finite t must not stretch the time axis, nor an infinite x the y axis.
fn data_bounds(panel: &Panel) -> (Bounds, Bounds) {
    let mut xb = Bounds::default();
    let mut yb = Bounds::default();
    let points = panel
        .series
        .iter()
        .flat_map(|s| s.points.iter().copied())
        .chain(panel.markers.iter().map(|m| m.at));
    for (x, y) in points {
        if x.is_finite() && y.is_finite() {
            xb.add(x);
            yb.add(y);
        }
    }
    (xb, yb)
}

fn resolve(range: Range, data: Bounds) -> (f64, f64) {
    match range {
        Range::Auto { pad } => data.padded(pad),
        Range::Fixed(lo, hi) => checked_range(lo, hi),
    }
}

/// `(lo, hi)` if it is a usable range (its width may overflow: the axis maps it on its
/// halves, see [`fraction`]), else a band around what it holds.
fn checked_range(lo: f64, hi: f64) -> (f64, f64) {
    if lo < hi && lo.is_finite() && hi.is_finite() {
        return (lo, hi);
    }
    let mut b = Bounds::default();
    for v in [lo, hi] {
        if v.is_finite() {
            b.add(v);
        }
    }
    b.padded(0.0)
}

/// Values along x with room at the bar ends for the printed values; bars all of one sign start
/// at the axis.
fn bar_value_range(panel: &Panel) -> (f64, f64) {
    let mut b = Bounds::default();
    b.add(0.0);
    for bar in &panel.bars {
        if bar.value.is_finite() {
            b.add(bar.value);
        }
    }
    let pad = match panel.x_range {
        Range::Auto { pad } => pad,
        Range::Fixed(..) => 0.12,
    };
    let mut xr = b.padded(pad);
    if b.lo >= 0.0 {
        xr.0 = 0.0;
    }
    if b.hi <= 0.0 {
        xr.1 = 0.0;
    }
    if xr.0 >= xr.1 {
        xr = (0.0, 1.0);
    }
    xr
}

fn bar_label_area(panel: &Panel) -> f64 {
    let widest = panel
        .bars
        .iter()
        .map(|b| text_width(&b.label, TICK_SIZE))
        .fold(0.0, f64::max);
    (widest + 20.0)
        .clamp(Y_LABEL_AREA, BAR_LABEL_AREA_MAX)
        .ceil()
}

/// Width of the strip right of the plots: the widest legend label plus its glyph, the same for
/// every panel so that the plots line up; room for a colour bar when a panel has a heat map.
fn side_width(fig: &Figure) -> f64 {
    let widest = fig
        .panels
        .iter()
        .flat_map(Panel::legend)
        .map(|e| text_width(e.label, LEGEND_SIZE))
        .reduce(f64::max);
    let legend = match widest {
        Some(w) => (w + 56.0).clamp(110.0, 360.0).ceil(),
        None => 16.0,
    };
    if fig.panels.iter().any(|p| p.heat_map.is_some()) {
        legend.max(COLOUR_BAR_STRIP)
    } else {
        legend
    }
}

/// The title at the largest of [`TITLE_SIZES`] at which it fits on one line between the left
/// margin and the tag, else wrapped at the smallest; centred on the figure where that keeps it
/// clear of the tag, else centred in the room it has.
pub fn title_layout(title: &str, tag: &str, width: f64) -> TitleLayout {
    let mut tag = (!tag.is_empty() && tag != title).then(|| TextLine {
        text: tag.to_string(),
        x: width - TITLE_MARGIN,
        baseline: 0.0,
        size: TAG_SIZE,
        width: text_width(tag, TAG_SIZE),
    });
    let left = TITLE_MARGIN;
    let right = match &tag {
        Some(t) => width - TITLE_MARGIN - t.width - TAG_GAP,
        None => width - TITLE_MARGIN,
    };
    let avail = (right - left).max(1.0);
    let (size, texts) = if title.is_empty() {
        (TITLE_SIZES[0], Vec::new())
    } else {
        TITLE_SIZES
            .iter()
            .find(|&&s| text_width(title, s) <= avail)
            .map_or_else(
                || {
                    let s = TITLE_SIZES[TITLE_SIZES.len() - 1];
                    (s, wrap_title(title, s, avail))
                },
                |&s| (s, vec![title.to_string()]),
            )
    };
    let widths: Vec<f64> = texts.iter().map(|t| text_width(t, size)).collect();
    let widest = widths.iter().copied().fold(0.0, f64::max);
    let centre = (width / 2.0)
        .min(right - widest / 2.0)
        .max(left + widest / 2.0);
    let line_h = 1.3 * size;
    let n = texts.len() as f64;
    let height = (n * line_h + 16.0)
        .max(f64::from(crate::figure::TITLE_HEIGHT))
        .ceil();
    let block_top = (height - n * line_h) / 2.0;
    let lines: Vec<TextLine> = texts
        .into_iter()
        .zip(widths)
        .enumerate()
        .map(|(i, (text, w))| TextLine {
            text,
            x: centre,
            baseline: block_top + (i as f64 + 0.5) * line_h + CAP_MIDDLE * size,
            size,
            width: w,
        })
        .collect();
    if let Some(t) = tag.as_mut() {
        t.baseline = match lines.first() {
            Some(l) => l.baseline,
            None => height / 2.0 + CAP_MIDDLE * TAG_SIZE,
        };
    }
    TitleLayout { lines, tag, height }
}

/// A title in two lines after its last ": " (before what the figure shows) when both halves
/// fit, else wrapped word by word.
fn wrap_title(title: &str, size: f64, max_w: f64) -> Vec<String> {
    if let Some(i) = title.rfind(": ") {
        let (head, tail) = (&title[..=i], &title[i + 2..]);
        if !tail.is_empty() && [head, tail].iter().all(|t| text_width(t, size) <= max_w) {
            return vec![head.to_string(), tail.to_string()];
        }
    }
    wrap(title, size, max_w)
}

/// Greedy word wrap of `text` at `size` into lines at most `max_w` wide; a word wider than that
/// is broken between characters.
pub fn wrap(text: &str, size: f64, max_w: f64) -> Vec<String> {
    let mut lines = Vec::new();
    let mut line = String::new();
    for word in text.split_whitespace() {
        let candidate = if line.is_empty() {
            word.to_string()
        } else {
            format!("{line} {word}")
        };
        if text_width(&candidate, size) <= max_w {
            line = candidate;
            continue;
        }
        if !line.is_empty() {
            lines.push(std::mem::take(&mut line));
        }
        // The word alone, broken where it must be: its width grown one advance at a time (as
        // `text_width` sums them), not measured again per character, which was quadratic in
        // the word's length.
        let (mut em, mut count) = (0.0f32, 0usize);
        for c in word.chars() {
            line.push(c);
            em += char_em(c);
            count += 1;
            if f64::from(em) * size > max_w && count > 1 {
                line.pop();
                lines.push(std::mem::take(&mut line));
                line.push(c);
                (em, count) = (char_em(c), 1);
            }
        }
    }
    if !line.is_empty() {
        lines.push(line);
    }
    lines
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::figure::{Series, Stroke};
    use crate::palette;
    use crate::scale::MIN_TICKS;

    const LONG: &str = "Ground to orbit in one run: PID with adaptive gravity compensation, \
                        released at 10 s: gravity estimate";

    /// The title of `beyond-release-adaptive/gravity-estimate` ran into its tag.
    #[test]
    fn a_long_title_never_overlaps_the_tag() {
        for (title, tag) in [
            (LONG, "beyond-release-adaptive"),
            (
                "Fig. 10: PID with gravity compensation (9.8 m/s²) in orbit: joint errors",
                "fig10-pid-space",
            ),
            (
                LONG,
                "a-very-long-case-name-that-takes-room-0123456789-abcdefghij",
            ),
            (&LONG.replace(' ', "_"), "beyond-release-adaptive"),
        ] {
            let t = title_layout(title, tag, 1000.0);
            let tag = t.tag.as_ref().expect("a tag");
            let tag_left = tag.x - tag.width;
            let (l, r) = t.extent().expect("a title");
            assert!(l >= TITLE_MARGIN - 1e-9, "{title}: starts at {l}");
            assert!(
                r <= tag_left - TAG_GAP + 1e-9,
                "{title}: ends at {r}, tag at {tag_left}"
            );
            assert!(tag.x <= 1000.0);
            // Every word is still there.
            let words: Vec<String> = t.lines.iter().map(|l| l.text.clone()).collect();
            assert_eq!(words.join(" ").replace(' ', ""), title.replace(' ', ""));
            // Lines do not overlap each other vertically, and all fit in the strip.
            for w in t.lines.windows(2) {
                assert!(w[1].baseline - w[0].baseline >= w[0].size);
            }
            let last = t.lines.last().unwrap();
            assert!(last.baseline + 0.3 * last.size <= t.height);
        }
    }

    #[test]
    fn a_title_wraps_before_what_the_figure_shows() {
        let t = title_layout(LONG, "beyond-release-adaptive", 1000.0);
        let lines: Vec<&str> = t.lines.iter().map(|l| l.text.as_str()).collect();
        assert_eq!(
            lines,
            [
                "Ground to orbit in one run: PID with adaptive gravity compensation, released at \
                 10 s:",
                "gravity estimate"
            ]
        );
    }

    #[test]
    fn a_short_title_stays_centred_on_one_line() {
        let t = title_layout("Joint errors", "fig09-pid-ground", 1000.0);
        assert_eq!(t.lines.len(), 1);
        assert_eq!(t.lines[0].size, TITLE_SIZES[0]);
        assert_eq!(t.lines[0].x, 500.0);
        assert_eq!(t.height, f64::from(crate::figure::TITLE_HEIGHT));
        // No tag when it repeats the title or is empty.
        assert!(title_layout("x", "x", 1000.0).tag.is_none());
        assert!(title_layout("x", "", 1000.0).tag.is_none());
        assert!(title_layout("", "", 1000.0).lines.is_empty());
    }

    #[test]
    fn a_wrapped_title_makes_the_figure_taller_not_the_panels_smaller() {
        let panel = || {
            let mut p = Panel::time("y");
            p.series.push(Series::time(
                &[0.0, 1.0],
                &[0.0, 1.0],
                palette::run(0),
                Stroke::Solid,
            ));
            p
        };
        let short = layout(&Figure::new("Short", "tag", vec![panel(), panel()]));
        let long = layout(&Figure::new(
            LONG,
            "beyond-release-adaptive",
            vec![panel(), panel()],
        ));
        assert!(long.title.lines.len() > 1);
        assert!(long.height > short.height);
        assert_eq!(short.panels[1].plot.h, long.panels[1].plot.h);
        assert!(long.panels[0].area.y >= long.title.height);
    }

    #[test]
    fn panels_stack_without_overlap_and_plots_line_up() {
        let mut panels: Vec<Panel> = (0..3).map(|_| Panel::time("y")).collect();
        panels[2].series.push(
            Series::time(
                &[0.0, 10.0],
                &[249.9, 249.99],
                palette::run(0),
                Stroke::Solid,
            )
            .label("a fairly long legend label"),
        );
        let l = layout(&Figure::new("t", "", panels));
        for w in l.panels.windows(2) {
            assert!(w[0].area.bottom() <= w[1].area.y);
            assert_eq!(w[0].plot.x, w[1].plot.x);
            assert_eq!(w[0].plot.right(), w[1].plot.right());
        }
        assert!(!l.panels[0].show_x_label && l.panels[2].show_x_label);
        for p in &l.panels {
            assert!(p.plot.right() <= p.side.x);
            assert!(p.y.ticks.len() >= MIN_TICKS && p.x.ticks.len() >= MIN_TICKS);
        }
    }

    #[test]
    fn wrap_breaks_long_words_and_keeps_every_character() {
        let lines = wrap("a Supercalifragilisticexpialidocious b", 16.0, 60.0);
        assert!(lines.len() > 2);
        assert!(lines.iter().all(|l| text_width(l, 16.0) <= 60.0));
        assert_eq!(
            lines.concat().replace(' ', ""),
            "aSupercalifragilisticexpialidociousb"
        );
    }
}
