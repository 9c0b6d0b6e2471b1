//! `spacearm fuzzy eval|plot`: evaluate MATLAB .fis files on rows of inputs, draw them.

mod eval;
mod plot;

use std::path::Path;

use anyhow::Context;
use clap::Subcommand;
use spacearm_fuzzy::{FuzzySystem, parse_fis};

#[derive(Subcommand)]
pub enum FuzzyCommand {
    /// Evaluate a .fis file on rows of inputs and write CSV to stdout.
    Eval(eval::EvalArgs),
    /// Draw a .fis file's membership functions and control surfaces (PNG and SVG).
    Plot(plot::PlotArgs),
}

pub fn run(cmd: FuzzyCommand) -> anyhow::Result<()> {
    match cmd {
        FuzzyCommand::Eval(args) => eval::run(args),
        FuzzyCommand::Plot(args) => plot::run(args),
    }
}

/// Read and parse a .fis file; errors name the file (and the line, from the parser).
fn load_fis(path: &Path) -> anyhow::Result<FuzzySystem> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
    parse_fis(&text).with_context(|| format!("{}", path.display()))
}
