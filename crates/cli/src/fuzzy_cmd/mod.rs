//! `spacearm fuzzy eval|plot|convert`: evaluate fuzzy systems (MATLAB .fis, fuzzylite FLL,
//! IEC 61131-7 FCL) on rows of inputs, draw them, convert between the formats.

mod convert;
mod eval;
mod plot;

use std::path::Path;

use anyhow::Context;
use clap::Subcommand;
use spacearm_fuzzy::{Document, Format};

#[derive(Subcommand)]
pub enum FuzzyCommand {
    /// Evaluate a fuzzy system (.fis, .fll or .fcl) on rows of inputs and write CSV to stdout.
    Eval(eval::EvalArgs),
    /// Draw a fuzzy system's membership functions and control surfaces (PNG and SVG).
    Plot(plot::PlotArgs),
    /// Convert a fuzzy system between .fis, .fll and .fcl (formats by extension).
    Convert(convert::ConvertArgs),
}

pub fn run(cmd: FuzzyCommand) -> anyhow::Result<()> {
    match cmd {
        FuzzyCommand::Eval(args) => eval::run(args),
        FuzzyCommand::Plot(args) => plot::run(args),
        FuzzyCommand::Convert(args) => convert::run(args),
    }
}

/// The format of `path`: `format` if given, else by its extension (`.fis`, `.fll`, `.fcl`).
fn format_of(path: &Path, format: Option<Format>) -> anyhow::Result<Format> {
    if let Some(f) = format {
        return Ok(f);
    }
    Format::from_extension(&path.to_string_lossy()).with_context(|| {
        format!(
            "{}: cannot tell the format from the extension (expected .fis, .fll or .fcl, or give --format)",
            path.display()
        )
    })
}

/// Read and parse a fuzzy system file; errors name the file (and the line, from the parser).
fn load(path: &Path, format: Option<Format>) -> anyhow::Result<Document> {
    let format = format_of(path, format)?;
    let text = crate::load::read_text(path, crate::load::ReadLimit::FUZZY_SYSTEM)?;
    spacearm_fuzzy::parse(&text, format).with_context(|| format!("{}", path.display()))
}
