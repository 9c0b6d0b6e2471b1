//! `report.html` of `spacearm reproduce`: the Markdown report (from [`spacearm_sim::paper::report`])
//! as one styled page, with the arm in motion (see [`crate::report_html`]) ahead of the figures.

/// The report as one self-contained HTML page (same content as the Markdown, styled), for
/// readers without a Markdown viewer, with `motion` (the animated section) inserted before the
/// figures. Figures stay beside it as PNG files.
pub fn html(markdown: &str, motion: &str) -> String {
    use pulldown_cmark::{Options, Parser, html::push_html};
    let mut body = String::new();
    push_html(&mut body, Parser::new_ext(markdown, Options::ENABLE_TABLES));
    // Verdicts stand out: the Markdown marks them in bold.
    let body = body
        .replace(
            "<strong>holds</strong>",
            "<strong class=\"holds\">holds</strong>",
        )
        .replace(
            "<strong>does not hold</strong>",
            "<strong class=\"fails\">does not hold</strong>",
        );
    let body = match body.find(FIGURES) {
        Some(i) => format!("{}{motion}{}", &body[..i], &body[i..]),
        None => format!("{body}{motion}"),
    };
    crate::report_html::page("spacearm reproduce", STYLE, &body)
}

/// Where the animated section goes: before the figures.
const FIGURES: &str = "<h2>Figures</h2>";

/// The style of the report pages (`report.html` of `reproduce` and `simulate`).
pub const STYLE: &str = "body { font-family: system-ui, -apple-system, 'Segoe UI', sans-serif; color: #222; background: #fafafa; margin: 0; }
main { max-width: 1100px; margin: 0 auto; padding: 1.5rem 2rem 4rem; background: #fff; line-height: 1.5; }
h1 { font-size: 1.6rem; } h2 { margin-top: 2.5rem; border-bottom: 1px solid #ddd; } h3 { margin-top: 2rem; }
table { border-collapse: collapse; margin: 1rem 0; font-size: 0.9rem; }
th, td { border: 1px solid #ddd; padding: 0.35rem 0.6rem; vertical-align: top; }
th { background: #f0f0f0; } tr:nth-child(even) td { background: #fbfbfb; }
code { background: #f3f3f3; padding: 0 0.2rem; border-radius: 3px; }
img { max-width: 100%; height: auto; display: block; margin: 0.5rem 0 1rem; border: 1px solid #eee; }
.holds { color: #1a7f37; } .fails { color: #c62828; }
";
