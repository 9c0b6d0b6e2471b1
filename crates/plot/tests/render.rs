//! The PNG is the SVG rasterised: decoded, it has the layout's size, and its pixels are where
//! the layout says the data, the text and the heat map are.

use spacearm_plot::figure::{Figure, HeatMap, Panel, Series, Stroke};
use spacearm_plot::layout::{Layout, layout};
use spacearm_plot::{palette, render};

/// The PNG decoded: width, height and RGBA rows.
fn decode(png: &[u8]) -> (u32, u32, Vec<u8>) {
    let mut reader = png::Decoder::new(std::io::Cursor::new(png))
        .read_info()
        .expect("a PNG");
    let mut buf = vec![0; reader.output_buffer_size().expect("a size")];
    let info = reader.next_frame(&mut buf).expect("its pixels");
    assert_eq!(info.color_type, png::ColorType::Rgba);
    buf.truncate(info.buffer_size());
    (info.width, info.height, buf)
}

fn pixel(img: &(u32, u32, Vec<u8>), x: f64, y: f64) -> [u8; 3] {
    let (w, _, data) = img;
    let i = 4 * (y as usize * *w as usize + x as usize);
    [data[i], data[i + 1], data[i + 2]]
}

fn close(a: [u8; 3], b: [u8; 3], tol: i32) -> bool {
    (0..3).all(|k| (i32::from(a[k]) - i32::from(b[k])).abs() <= tol)
}

const WHITE: [u8; 3] = [255, 255, 255];

fn line_figure() -> Figure {
    let mut p = Panel::fixed("x", "y", (0.0, 10.0), (0.0, 10.0));
    let red = palette::run(3);
    p.series.push(
        Series::points(vec![(0.0, 5.0), (10.0, 5.0)], red, Stroke::Solid)
            .width(4.0)
            .label("five"),
    );
    Figure::new("A red line at y = 5", "tag", vec![p])
}

#[test]
fn the_png_has_the_layout_size_and_the_line_where_the_layout_puts_it() {
    let fig = line_figure();
    let l: Layout = layout(&fig);
    let img = decode(&render(&fig).unwrap().png);
    assert_eq!((img.0, img.1), l.pixel_size());
    let p = &l.panels[0];
    let red = palette::run(3);
    // On the line (half-way between grid lines, which sit at whole x), and well off it.
    let (x, y) = (p.x.to_px(5.5), p.y.to_px(5.0));
    assert!(
        close(pixel(&img, x, y), [red.r, red.g, red.b], 8),
        "{:?}",
        pixel(&img, x, y)
    );
    assert_eq!(pixel(&img, x, p.y.to_px(7.5)), WHITE);
    // Outside the plot, right of the legend: the page.
    assert_eq!(pixel(&img, f64::from(img.0) - 3.0, p.plot.bottom()), WHITE);
}

#[test]
fn text_is_drawn_with_the_embedded_font() {
    let fig = line_figure();
    let l = layout(&fig);
    let img = decode(&render(&fig).unwrap().png);
    // Dark pixels along the title's baseline, inside its extent, none right of the tag.
    let title = &l.title.lines[0];
    let (left, right) = (title.x - title.width / 2.0, title.x + title.width / 2.0);
    let dark = |x0: f64, x1: f64, y: f64| {
        (x0 as usize..x1 as usize)
            .filter(|&x| pixel(&img, x as f64, y)[0] < 128)
            .count()
    };
    let row = title.baseline - 0.3 * title.size;
    assert!(dark(left, right, row) > 10, "the title is not drawn");
    assert_eq!(dark(0.0, left - 2.0, row), 0);
    let tag = l.title.tag.as_ref().unwrap();
    assert_eq!(dark(tag.x + 2.0, f64::from(img.0), row), 0);
}

#[test]
fn heat_map_cells_have_the_palette_colour_and_no_seams() {
    let values: Vec<f64> = (0..16).map(f64::from).collect();
    let map = HeatMap {
        x: (0.0, 4.0),
        y: (0.0, 4.0),
        columns: 4,
        rows: 4,
        values,
        range: (0.0, 15.0),
        label: "v".into(),
    };
    let fig = Figure::new("cells", "", vec![Panel::heat_map("a", "b", map)]);
    let l = layout(&fig);
    let img = decode(&render(&fig).unwrap().png);
    let p = &l.panels[0];
    for (i, j) in [(0, 0), (3, 0), (1, 2), (3, 3)] {
        let v = f64::from(4 * j + i);
        let c = palette::heat(v / 15.0);
        let (x, y) = (p.x.to_px(i as f64 + 0.5), p.y.to_px(j as f64 + 0.5));
        assert_eq!(pixel(&img, x, y), [c.r, c.g, c.b], "cell ({i}, {j})");
    }
    // Along the edge between two cells of the bottom row, no white shows through.
    let x = p.x.to_px(1.0).round();
    for dy in [-1.0, 0.0, 1.0] {
        assert_ne!(pixel(&img, x + dy, p.y.to_px(0.5)), WHITE);
    }
}
