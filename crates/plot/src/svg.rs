//! SVG text of a figure, written from its [`Layout`]. The PNG is this very text rasterised
//! ([`crate::raster`], with the font the layout measured), so the two agree by construction.
//!
//! Every data series is one `<path>` (its gaps are separate subpaths) carrying its label as a
//! `<title>`, which browsers show on hover.

use std::fmt::{self, Display, Write};

use crate::figure::{Colour, Figure, Glyph, HeatMap, Marker, MarkerShape, Panel, Series, Stroke};
use crate::layout::{
    Axis, DESC_SIZE, LEGEND_GLYPH, LEGEND_ROW, LEGEND_SIZE, Layout, PanelLayout, Rect, TICK_LENGTH,
    TICK_SIZE, layout,
};
use crate::palette::{self, BACKGROUND, TAG, TEXT};
use crate::scale::{at_fraction, finite_runs, fraction, significant, simplify, thin_per_column};
use crate::text::{CAP_MIDDLE, FONT_FAMILY};

const DASH: &str = "9 6";
const EVENT_DASH: &str = "5 4";
const MARKER_RADIUS: f64 = 6.5;
const EVENT_SIZE: f64 = 11.0;
const ANNOTATION_SIZE: f64 = 16.0;
/// Polylines are simplified to within this distance, px: invisible, and far fewer segments.
const SIMPLIFY_PX: f64 = 0.1;
/// Grid and axis lines in opaque greys (12 % and 80 % black on white): no blending to compute.
const GRID: &str = "#e0e0e0";
const AXIS: &str = "#333333";
/// 1 px lines at pixel centres are drawn without anti-aliasing: the same pixels, much faster.
const CRISP: &str = " shape-rendering=\"crispEdges\"";

/// The SVG of `fig`.
pub fn render_svg(fig: &Figure) -> String {
    render_svg_with(fig, &layout(fig))
}

/// The SVG of `fig` laid out as `l` (which must be `layout(fig)`).
pub fn render_svg_with(fig: &Figure, l: &Layout) -> String {
    let mut s = String::with_capacity(64 * 1024);
    let (w, h) = l.pixel_size();
    let _ = writeln!(
        s,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" \
         viewBox=\"0 0 {w} {h}\" font-family=\"{FONT_FAMILY}, sans-serif\">"
    );
    s.push_str(&background(w, h));
    for line in &l.title.lines {
        text(
            &mut s,
            line.x,
            line.baseline,
            line.size,
            "middle",
            TEXT,
            &line.text,
        );
    }
    if let Some(tag) = &l.title.tag {
        text(&mut s, tag.x, tag.baseline, tag.size, "end", TAG, &tag.text);
    }
    for (i, (panel, pl)) in fig.panels.iter().zip(&l.panels).enumerate() {
        draw_panel(&mut s, i, panel, pl);
    }
    s.push_str("</svg>\n");
    s
}

/// The first element of every figure's SVG: the white page.
fn background(w: u32, h: u32) -> String {
    format!(
        "<rect x=\"0\" y=\"0\" width=\"{w}\" height=\"{h}\" fill=\"{}\"/>\n",
        BACKGROUND.hex()
    )
}

/// `svg` (as [`render_svg`] writes it for a `w`×`h` figure) without its white page, for a
/// rasteriser whose canvas starts white: the same pixels without painting each twice.
pub fn without_background(svg: &str, w: u32, h: u32) -> String {
    svg.replacen(&background(w, h), "", 1)
}

/// A coordinate, rounded to hundredths and written without trailing zeros ("12", "3.5",
/// "-0.25"). Written by hand: the SVG holds thousands, and `{:.2}` is much slower.
struct N(f64);

impl Display for N {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let v = if self.0.is_finite() { self.0 } else { 0.0 };
        let c = (v * 100.0).round();
        if c.abs() >= 1e15 {
            return write!(f, "{:e}", c / 100.0);
        }
        let c = c as i64;
        let (int, frac) = (c.unsigned_abs() / 100, c.unsigned_abs() % 100);
        // Sign, up to 13 integer digits, a point and two decimals.
        let mut buf = [0u8; 20];
        let mut at = buf.len();
        let mut push = |b: u8| {
            at -= 1;
            buf[at] = b;
        };
        if frac != 0 {
            if frac % 10 != 0 {
                push(b'0' + (frac % 10) as u8);
            }
            push(b'0' + (frac / 10) as u8);
            push(b'.');
        }
        let mut i = int;
        loop {
            push(b'0' + (i % 10) as u8);
            i /= 10;
            if i == 0 {
                break;
            }
        }
        if c < 0 {
            push(b'-');
        }
        // Only ASCII digits, '.' and '-' were written.
        f.write_str(std::str::from_utf8(&buf[at..]).unwrap_or("0"))
    }
}

/// XML-escaped text.
struct Esc<'a>(&'a str);

impl Display for Esc<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for c in self.0.chars() {
            match c {
                '&' => f.write_str("&amp;")?,
                '<' => f.write_str("&lt;")?,
                '>' => f.write_str("&gt;")?,
                '"' => f.write_str("&quot;")?,
                c => f.write_char(c)?,
            }
        }
        Ok(())
    }
}

fn text(s: &mut String, x: f64, baseline: f64, size: f64, anchor: &str, c: Colour, t: &str) {
    let _ = writeln!(
        s,
        "<text x=\"{}\" y=\"{}\" font-size=\"{}\" text-anchor=\"{anchor}\" fill=\"{}\">{}</text>",
        N(x),
        N(baseline),
        N(size),
        c.hex(),
        Esc(t)
    );
}

/// The centre of the pixel row or column holding `v`, so that 1 px lines are crisp.
fn crisp(v: f64) -> f64 {
    v.floor() + 0.5
}

fn draw_panel(s: &mut String, i: usize, panel: &Panel, pl: &PanelLayout) {
    let p = pl.plot;
    if let Some(map) = &panel.heat_map {
        draw_heat_map(s, map, pl);
    }
    draw_axes(s, panel, pl);
    if !panel.bars.is_empty() {
        draw_bars(s, panel, pl);
    }
    for v in panel.vlines.iter().filter(|v| pl.x.contains(v.x)) {
        let x = pl.x.to_px(v.x);
        let _ = writeln!(
            s,
            "<path d=\"M{} {}V{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"1.5\" \
             stroke-dasharray=\"{EVENT_DASH}\"/>",
            N(x),
            N(p.y),
            N(p.bottom()),
            v.colour.hex()
        );
    }
    draw_series(s, panel, pl);
    for v in panel.vlines.iter().filter(|v| pl.x.contains(v.x)) {
        event_label(s, pl.x.to_px(v.x), p, &v.label, v.colour);
    }
    for a in &panel.annotations {
        if a.at.0.is_finite() && a.at.1.is_finite() {
            let x = pl.x.to_px(a.at.0).clamp(p.x, p.right());
            let y = pl.y.to_px(a.at.1).clamp(p.y, p.bottom());
            text(s, x, y - 4.0, ANNOTATION_SIZE, "middle", a.colour, &a.text);
        }
    }
    // Circles (the start) under diamonds (the release): the circle is the wider, so a release
    // where the run started (after whole laps) shows as a diamond inside the start's ring.
    let circles = panel
        .markers
        .iter()
        .filter(|m| m.shape == MarkerShape::Circle);
    let diamonds = panel
        .markers
        .iter()
        .filter(|m| m.shape == MarkerShape::Diamond);
    for m in circles.chain(diamonds) {
        if m.at.0.is_finite() && m.at.1.is_finite() {
            let x = pl.x.to_px(m.at.0).clamp(p.x, p.right());
            let y = pl.y.to_px(m.at.1).clamp(p.y, p.bottom());
            marker(s, x, y, m);
        }
    }
    match &pl.colour_bar {
        Some(_) => draw_colour_bar(s, i, panel, pl),
        None => draw_legend(s, panel, pl.side),
    }
}

/// The label of an event line, just above the plot (in its top margin, where no data is),
/// right of the line, or left of it when there is no room on the right.
fn event_label(s: &mut String, x: f64, p: Rect, label: &str, c: Colour) {
    let w = crate::text::text_width(label, EVENT_SIZE);
    let (at, anchor) = if x + 3.0 + w <= p.right() {
        (x + 3.0, "start")
    } else {
        (x - 3.0, "end")
    };
    text(s, at, p.y - 2.0, EVENT_SIZE, anchor, c, label);
}

/// Grid, axis lines, tick marks, tick labels and axis labels.
fn draw_axes(s: &mut String, panel: &Panel, pl: &PanelLayout) {
    let p = pl.plot;
    let xs: Vec<f64> =
        pl.x.ticks
            .iter()
            .map(|(v, _)| crisp(pl.x.to_px(*v)))
            .collect();
    let ys: Vec<f64> =
        pl.y.ticks
            .iter()
            .map(|(v, _)| crisp(pl.y.to_px(*v)))
            .collect();
    let (left, bottom) = (crisp(p.x - 1.0), crisp(p.bottom()));
    if panel.grid {
        let mut d = String::new();
        for &x in &xs {
            let _ = write!(d, "M{} {}V{}", N(x), N(p.y), N(p.bottom()));
        }
        if panel.bars.is_empty() {
            for &y in &ys {
                let _ = write!(d, "M{} {}H{}", N(p.x), N(y), N(p.right()));
            }
        }
        if !d.is_empty() {
            let _ = writeln!(
                s,
                "<path d=\"{d}\" fill=\"none\" stroke=\"{GRID}\"{CRISP}/>"
            );
        }
    }
    let mut d = format!("M{} {}V{}H{}", N(left), N(p.y), N(bottom), N(p.right()));
    for &x in &xs {
        let _ = write!(d, "M{} {}v{}", N(x), N(bottom), N(TICK_LENGTH));
    }
    for &y in &ys {
        let _ = write!(d, "M{} {}h{}", N(left), N(y), N(-TICK_LENGTH));
    }
    let _ = writeln!(
        s,
        "<path d=\"{d}\" fill=\"none\" stroke=\"{AXIS}\"{CRISP}/>"
    );
    let x_base = bottom + TICK_LENGTH + 3.0 + 0.75 * TICK_SIZE;
    let x_labels =
        pl.x.ticks
            .iter()
            .zip(&xs)
            .map(|((_, l), &x)| (x, x_base, l));
    tick_labels(s, "middle", x_labels);
    let y_at = left - TICK_LENGTH - 3.0;
    let y_labels =
        (pl.y.ticks.iter().zip(&ys)).map(|((_, l), &y)| (y_at, y + CAP_MIDDLE * TICK_SIZE, l));
    tick_labels(s, "end", y_labels);
    if pl.show_x_label && !panel.x_label.is_empty() {
        let cx = p.x + p.w / 2.0;
        text(
            s,
            cx,
            pl.x_label_baseline,
            DESC_SIZE,
            "middle",
            TEXT,
            &panel.x_label,
        );
    }
    if !panel.y_label.is_empty() {
        let (bx, cy) = (pl.y_label_baseline, p.y + p.h / 2.0);
        let _ = writeln!(
            s,
            "<text x=\"{0}\" y=\"{1}\" transform=\"rotate(-90 {0} {1})\" font-size=\"{2}\" \
             text-anchor=\"middle\" fill=\"{3}\">{4}</text>",
            N(bx),
            N(cy),
            N(DESC_SIZE),
            TEXT.hex(),
            Esc(&panel.y_label)
        );
    }
}

/// The labels of one axis as one text element, a `<tspan>` each (one element to lay out and
/// fill instead of one per label).
fn tick_labels<'a>(
    s: &mut String,
    anchor: &str,
    labels: impl Iterator<Item = (f64, f64, &'a String)>,
) {
    let _ = write!(
        s,
        "<text font-size=\"{}\" text-anchor=\"{anchor}\" fill=\"{}\">",
        N(TICK_SIZE),
        TEXT.hex()
    );
    for (x, y, label) in labels {
        let _ = write!(
            s,
            "<tspan x=\"{}\" y=\"{}\">{}</tspan>",
            N(x),
            N(y),
            Esc(label)
        );
    }
    s.push_str("</text>\n");
}

/// Solid series first, then dashed ones on top: where tracking is good the dashes still show.
///
/// Every point is clamped into the axis ranges, which hold all the data (see
/// [`crate::layout`]), so no clip path is needed (resvg draws a clipped group on a layer of its
/// own, which would cost more than all the lines).
fn draw_series(s: &mut String, panel: &Panel, pl: &PanelLayout) {
    if panel.series.is_empty() {
        return;
    }
    s.push_str("<g fill=\"none\" stroke-linejoin=\"round\">\n");
    let order = panel
        .series
        .iter()
        .filter(|l| l.stroke == Stroke::Solid)
        .chain(panel.series.iter().filter(|l| l.stroke == Stroke::Dashed));
    for series in order {
        series_path(s, series, pl);
    }
    s.push_str("</g>\n");
}

fn series_path(s: &mut String, series: &Series, pl: &PanelLayout) {
    let (xr, yr) = (pl.x.range, pl.y.range);
    let mut d = String::with_capacity(16 * series.points.len().min(8 * 1024));
    for run in finite_runs(&series.points) {
        let thinned;
        let pts = if series.x_sorted {
            thinned = thin_per_column(run, xr, pl.plot.w as usize);
            thinned.as_deref().unwrap_or(run)
        } else {
            run
        };
        // The ranges hold every finite point except beyond ±1e300 (see `Bounds::padded`);
        // clamping keeps the pixel coordinates sane there.
        let px = |&(x, y): &(f64, f64)| {
            (
                pl.x.to_px(x.clamp(xr.0, xr.1)),
                pl.y.to_px(y.clamp(yr.0.min(yr.1), yr.0.max(yr.1))),
            )
        };
        let pts = simplify(&pts.iter().map(px).collect::<Vec<_>>(), SIMPLIFY_PX);
        let mut it = pts.iter().copied();
        let Some((x0, y0)) = it.next() else { continue };
        let _ = write!(d, "M{} {}", N(x0), N(y0));
        if pts.len() == 1 {
            // A lone sample: a dot (a zero-length segment with round caps).
            let _ = write!(d, "h0.01");
        }
        let mut first = true;
        for (x, y) in it {
            let sep = if first { "L" } else { " " };
            first = false;
            let _ = write!(d, "{sep}{} {}", N(x), N(y));
        }
    }
    if d.is_empty() {
        return;
    }
    let dash = match series.stroke {
        Stroke::Solid => " stroke-linecap=\"round\"".to_string(),
        Stroke::Dashed => format!(" stroke-dasharray=\"{DASH}\""),
    };
    let _ = write!(
        s,
        "<path class=\"series\" d=\"{d}\" stroke=\"{}\" stroke-width=\"{}\"{dash}>",
        series.colour.hex(),
        N(series.width)
    );
    if let Some(label) = &series.label {
        let _ = write!(s, "<title>{}</title>", Esc(label));
    }
    s.push_str("</path>\n");
}

fn marker(s: &mut String, x: f64, y: f64, m: &Marker) {
    marker_shape(s, x, y, m.shape, m.colour, MARKER_RADIUS);
}

/// A circle's radius over `r`: wider than a diamond's half-diagonal ([`DIAMOND`] r), so that a
/// diamond drawn on a circle leaves the circle's rim showing all round.
const CIRCLE: f64 = 1.2;
/// A diamond's half-diagonal over `r`.
const DIAMOND: f64 = 1.0;

fn marker_shape(s: &mut String, x: f64, y: f64, shape: MarkerShape, c: Colour, r: f64) {
    match shape {
        MarkerShape::Circle => {
            let r = r * CIRCLE;
            let _ = writeln!(
                s,
                "<circle cx=\"{}\" cy=\"{}\" r=\"{}\" fill=\"{}\" stroke=\"#000000\"/>",
                N(x),
                N(y),
                N(r),
                c.hex()
            );
        }
        MarkerShape::Diamond => {
            let r = r * DIAMOND;
            let _ = writeln!(
                s,
                "<path d=\"M{} {}L{} {} {} {} {} {}Z\" fill=\"{}\" stroke=\"#000000\"/>",
                N(x),
                N(y - r),
                N(x + r),
                N(y),
                N(x),
                N(y + r),
                N(x - r),
                N(y),
                c.hex()
            );
        }
    }
}

fn draw_legend(s: &mut String, panel: &Panel, side: Rect) {
    let x0 = side.x + 4.0;
    // The first entry level with the top of the plot.
    let mut y = side.y + 10.0 + LEGEND_ROW / 2.0 + 4.0;
    for entry in panel.legend() {
        match entry.glyph {
            Glyph::Line(stroke) => {
                let dash = match stroke {
                    Stroke::Solid => String::new(),
                    Stroke::Dashed => format!(" stroke-dasharray=\"{DASH}\""),
                };
                let _ = writeln!(
                    s,
                    "<path d=\"M{} {}h{}\" stroke=\"{}\" stroke-width=\"2\"{dash}/>",
                    N(x0),
                    N(y),
                    N(LEGEND_GLYPH),
                    entry.colour.hex()
                );
            }
            Glyph::Marker(shape) => {
                marker_shape(s, x0 + LEGEND_GLYPH / 2.0, y, shape, entry.colour, 5.0);
            }
        }
        let base = y + CAP_MIDDLE * LEGEND_SIZE;
        text(
            s,
            x0 + LEGEND_GLYPH + 8.0,
            base,
            LEGEND_SIZE,
            "start",
            TEXT,
            entry.label,
        );
        y += LEGEND_ROW;
    }
}

fn draw_bars(s: &mut String, panel: &Panel, pl: &PanelLayout) {
    let n = panel.bars.len();
    // The first run colour at 85 %, on white.
    let c = palette::run(0);
    let on_white = |v: u8| (255.0 - 0.85 * (255.0 - f64::from(v))).round() as u8;
    let colour = Colour::rgb(on_white(c.r), on_white(c.g), on_white(c.b));
    let zero = pl.x.to_px(0.0);
    for (k, bar) in panel.bars.iter().enumerate() {
        let y = (n - 1 - k) as f64;
        let v = if bar.value.is_finite() {
            bar.value
        } else {
            0.0
        };
        let end = pl.x.to_px(v);
        let (top, bottom) = (pl.y.to_px(y + 0.32), pl.y.to_px(y - 0.32));
        let _ = writeln!(
            s,
            "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"{}\"/>",
            N(zero.min(end)),
            N(top),
            N((end - zero).abs()),
            N(bottom - top),
            colour.hex()
        );
        let (x, anchor) = if v < 0.0 {
            (end - 5.0, "end")
        } else {
            (end + 5.0, "start")
        };
        let base = pl.y.to_px(y) + CAP_MIDDLE * TICK_SIZE;
        text(
            s,
            x,
            base,
            TICK_SIZE,
            anchor,
            TEXT,
            &significant(bar.value, 3),
        );
    }
}

/// Cells as rectangles, neighbours of one colour in a row merged, without anti-aliasing so that
/// no seams show between them.
fn draw_heat_map(s: &mut String, map: &HeatMap, pl: &PanelLayout) {
    let (cols, rows) = (map.columns, map.rows);
    if cols == 0 || rows == 0 || map.values.len() < cols * rows {
        return;
    }
    let scale = pl.colour_bar.as_ref().map_or(map.range, |c| c.axis.range);
    let t = |v: f64| fraction(v, scale.0, scale.1);
    let xe: Vec<f64> = (0..=cols)
        .map(|i| {
            pl.x.to_px(at_fraction(map.x.0, map.x.1, i as f64, cols as f64))
        })
        .collect();
    let ye: Vec<f64> = (0..=rows)
        .map(|j| {
            pl.y.to_px(at_fraction(map.y.0, map.y.1, j as f64, rows as f64))
        })
        .collect();
    s.push_str("<g shape-rendering=\"crispEdges\">\n");
    for j in 0..rows {
        let row = &map.values[j * cols..(j + 1) * cols];
        let mut i = 0;
        while i < cols {
            let c = palette::heat(t(row[i]));
            let mut end = i + 1;
            while end < cols && palette::heat(t(row[end])) == c {
                end += 1;
            }
            let (top, bottom) = (ye[j + 1].min(ye[j]), ye[j + 1].max(ye[j]));
            let _ = writeln!(
                s,
                "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"{}\"/>",
                N(xe[i]),
                N(top),
                N(xe[end] - xe[i]),
                N(bottom - top),
                c.hex()
            );
            i = end;
        }
    }
    s.push_str("</g>\n");
}

fn draw_colour_bar(s: &mut String, i: usize, panel: &Panel, pl: &PanelLayout) {
    let (Some(cb), Some(map)) = (&pl.colour_bar, &panel.heat_map) else {
        return;
    };
    let r = cb.rect;
    let _ = write!(
        s,
        "<linearGradient id=\"heat{i}\" x1=\"0\" y1=\"1\" x2=\"0\" y2=\"0\">"
    );
    for (t, c) in palette::HEAT_STOPS {
        let _ = write!(s, "<stop offset=\"{t}\" stop-color=\"{}\"/>", c.hex());
    }
    s.push_str("</linearGradient>\n");
    let _ = writeln!(
        s,
        "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"url(#heat{i})\" \
         stroke=\"{AXIS}\"/>",
        N(r.x),
        N(r.y),
        N(r.w),
        N(r.h)
    );
    let cx = r.x + r.w / 2.0;
    text(
        s,
        cx,
        cb.caption_baseline,
        DESC_SIZE,
        "middle",
        TEXT,
        &map.label,
    );
    colour_bar_ticks(s, &cb.axis, r);
}

fn colour_bar_ticks(s: &mut String, axis: &Axis, r: Rect) {
    let mut d = String::new();
    for (v, _) in &axis.ticks {
        let _ = write!(
            d,
            "M{} {}h{}",
            N(r.right()),
            N(crisp(axis.to_px(*v))),
            N(TICK_LENGTH)
        );
    }
    let _ = writeln!(
        s,
        "<path d=\"{d}\" fill=\"none\" stroke=\"{AXIS}\"{CRISP}/>"
    );
    for (v, label) in &axis.ticks {
        let y = crisp(axis.to_px(*v)) + CAP_MIDDLE * TICK_SIZE;
        text(
            s,
            r.right() + TICK_LENGTH + 3.0,
            y,
            TICK_SIZE,
            "start",
            TEXT,
            label,
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_and_text_are_written_safely() {
        assert_eq!(N(3.0).to_string(), "3");
        assert_eq!(N(-0.001).to_string(), "0");
        assert_eq!(N(2.456).to_string(), "2.46");
        assert_eq!(N(2.5).to_string(), "2.5");
        assert_eq!(N(-0.05).to_string(), "-0.05");
        assert_eq!(N(-12.3).to_string(), "-12.3");
        assert_eq!(N(1070.0).to_string(), "1070");
        assert_eq!(N(0.999).to_string(), "1");
        assert_eq!(N(f64::NAN).to_string(), "0");
        assert_eq!(N(1e300).to_string(), "1e300");
        for k in -2000..2000 {
            let v = f64::from(k) * 0.37;
            let parsed: f64 = N(v).to_string().parse().unwrap();
            assert!((parsed - v).abs() <= 0.005 + 1e-9, "{v}");
        }
        assert_eq!(
            Esc("a<b & \"c\">").to_string(),
            "a&lt;b &amp; &quot;c&quot;&gt;"
        );
    }
}
