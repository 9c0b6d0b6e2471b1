//! Small pieces of Markdown shared by the paper's report and the study's.

/// Per-joint numbers as one cell: `0.012 / 0.034`.
pub(crate) fn list(v: &[f64], digits: usize) -> String {
    v.iter()
        .map(|x| format!("{x:.digits$}"))
        .collect::<Vec<_>>()
        .join(" / ")
}

/// Text for a Markdown table cell: a literal `|` (as in |e|) would end the cell.
pub(crate) fn cell(text: &str) -> String {
    text.replace('|', "\\|")
}
