//! `spacearm fuzzy convert IN OUT [--from F] [--to F]`: read a fuzzy system in one format and
//! write it in another (.fis, .fll, .fcl, by extension unless given). A system the target
//! cannot express is an error naming the part and why; nothing is written then. OUT is written
//! whole or not at all, and only if it is a regular file or missing: a folder, a device, a FIFO
//! or the input itself (by name, symbolic or hard link) is refused before anything is read; a
//! symbolic link to a regular file has that file replaced and stays a link.

use std::path::PathBuf;

use anyhow::Context;
use clap::Args;
use spacearm_fuzzy::Format;
use spacearm_output::files::{file_to_replace, replace_file};

#[derive(Args)]
pub struct ConvertArgs {
    /// The system to read (.fis, .fll or .fcl).
    pub input: PathBuf,
    /// The file to write (.fis, .fll or .fcl); `-` writes standard output (then give --to).
    pub output: PathBuf,
    /// The input's format, when its extension does not say.
    #[arg(long)]
    pub from: Option<Format>,
    /// The output's format, when its extension does not say.
    #[arg(long)]
    pub to: Option<Format>,
}

pub fn run(args: ConvertArgs) -> anyhow::Result<()> {
    let to_stdout = args.output.as_os_str() == "-";
    if !to_stdout {
        // Before reading: OUT must be a regular file (or missing) and not IN itself.
        file_to_replace(&args.output, &[&args.input])?;
    }
    let doc = super::load(&args.input, args.from)?;
    let to = if to_stdout {
        args.to
            .context("writing to standard output: give the format with --to fis|fll|fcl")?
    } else {
        super::format_of(&args.output, args.to)?
    };
    let text = spacearm_fuzzy::write(&doc, to)
        .with_context(|| format!("{} -> {}", args.input.display(), args.output.display()))?;
    if to_stdout {
        use std::io::Write as _;
        std::io::stdout()
            .write_all(text.as_bytes())
            .context("writing output")?;
    } else {
        replace_file(&args.output, text.as_bytes(), &[&args.input])?;
    }
    Ok(())
}
