//! `spacearm fuzzy ...` (being written: see issue 3).

use clap::Subcommand;

#[derive(Subcommand)]
pub enum FuzzyCommand {
    /// Evaluate a .fis file on rows of inputs and write CSV.
    Eval,
}

pub fn run(cmd: FuzzyCommand) -> anyhow::Result<()> {
    match cmd {
        FuzzyCommand::Eval => anyhow::bail!("fuzzy eval is not built yet"),
    }
}
