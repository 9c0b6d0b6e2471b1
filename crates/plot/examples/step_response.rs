//! Draw a figure to SVG text: the step response of a damped second-order system against its
//! set point, with the settling time marked, and the error in a second panel.
//! The SVG goes to standard output (redirect it to a file to view it); nothing is written.
//!
//! `cargo run -p spacearm-plot --example step_response > step.svg`

use spacearm_plot::figure::{Figure, Panel, Series, Stroke, VLine};
use spacearm_plot::{layout, palette, svg};

fn main() {
    // y'' + 2ζω y' + ω² y = ω² u, u = 1 from t = 0: ω = 4 rad/s, ζ = 0.3 (underdamped).
    let (w, zeta): (f64, f64) = (4.0, 0.3);
    let wd = w * (1.0 - zeta * zeta).sqrt();
    let t: Vec<f64> = (0..=500).map(|k| k as f64 * 0.01).collect();
    let y: Vec<f64> = t
        .iter()
        .map(|&t| {
            let decay = (-zeta * w * t).exp();
            1.0 - decay * ((wd * t).cos() + zeta * w / wd * (wd * t).sin())
        })
        .collect();
    let error: Vec<f64> = y.iter().map(|y| 1.0 - y).collect();
    // 2 % settling time of the envelope e^(−ζωt).
    let settling = (0.02f64).ln() / (-zeta * w);

    let mut response = Panel::time("position (rad)");
    response.series.push(
        Series::time(&t, &vec![1.0; t.len()], palette::DESIRED, Stroke::Dashed).label("set point"),
    );
    response
        .series
        .push(Series::time(&t, &y, palette::joint(0), Stroke::Solid).label("y"));
    response.vlines.push(VLine {
        x: settling,
        label: format!("2 % at {settling:.2} s"),
        colour: palette::EVENT,
    });
    let mut error_panel = Panel::time("error (rad)");
    error_panel
        .series
        .push(Series::time(&t, &error, palette::joint(1), Stroke::Solid).label("1 − y"));

    let fig = Figure::new(
        "Step response, ω = 4 rad/s, ζ = 0.3",
        "example",
        vec![response, error_panel],
    );
    // The layout is plain numbers (pixels), the SVG plain text.
    let l = layout::layout(&fig);
    let (width, height) = l.pixel_size();
    let text = svg::render_svg(&fig);
    eprintln!("{width}×{height} px, {} bytes of SVG", text.len());
    print!("{text}");
}
