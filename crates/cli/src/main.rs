//! The `spacearm` binary: the only place in the workspace that does file or terminal I/O.
// Doc comments on the argument structs are clap's help text, written for a terminal, not rustdoc.
#![allow(rustdoc::broken_intra_doc_links, rustdoc::invalid_html_tags)]

mod charts;
mod dynamics;
mod fuzzy_cmd;
mod load;
mod output;
mod plot;
mod report;
mod reproduce;
mod simulate;
mod sweep;
mod tune;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

#[derive(Parser)]
#[command(
    name = "spacearm",
    version,
    about = "Control of planar manipulators on the ground and in orbit"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run the paper's section 4: figures, summary.json, report.md and report.html.
    Reproduce(reproduce::ReproduceArgs),
    /// Run one scenario file: CSV, resolved scenario, summary.json, figures.
    Simulate(simulate::SimulateArgs),
    /// Run one scenario over a grid of values of any of its keys.
    Sweep(sweep::SweepArgs),
    /// Tune numeric scenario keys (gains, scalings) to minimise the worst cost over scenarios.
    Tune(tune::TuneArgs),
    /// Print the dynamics of a model at one state as one JSON object.
    Dynamics(dynamics::DynamicsArgs),
    /// Fuzzy inference systems: evaluate and plot MATLAB .fis files.
    #[command(subcommand)]
    Fuzzy(fuzzy_cmd::FuzzyCommand),
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(err) => {
            if !err.use_stderr() {
                // --help and --version go to stdout and succeed.
                let _ = err.print();
                return ExitCode::SUCCESS;
            }
            if err.kind() == clap::error::ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand {
                // `spacearm` alone (or a command group alone): the help is the useful answer.
                let _ = err.print();
                return ExitCode::from(2);
            }
            // One line naming the argument and what was expected; the usage block is noise here.
            let rendered = err.render().to_string();
            let mut lines = rendered.lines().map(str::trim).filter(|l| !l.is_empty());
            let mut line = lines
                .next()
                .unwrap_or("error: invalid arguments")
                .to_string();
            // "the following required arguments were not provided:" names them on the next line.
            if line.ends_with(':') {
                if let Some(next) = lines.next() {
                    line = format!("{line} {next}");
                }
            }
            eprintln!("{line}");
            return ExitCode::from(2);
        }
    };
    let result = match cli.command {
        Command::Reproduce(args) => reproduce::run(args),
        Command::Simulate(args) => simulate::run(args),
        Command::Sweep(args) => sweep::run(args),
        Command::Tune(args) => tune::run(args),
        Command::Dynamics(args) => dynamics::run(args),
        Command::Fuzzy(cmd) => fuzzy_cmd::run(cmd),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(err) if reader_went_away(&err) => ExitCode::SUCCESS,
        Err(err) => {
            eprintln!("error: {err:#}");
            ExitCode::from(2)
        }
    }
}

/// `spacearm fuzzy eval … | head`: the reader closing the pipe early is what
/// it asked for, not a failure worth a message.
fn reader_went_away(err: &anyhow::Error) -> bool {
    err.chain().any(|cause| {
        cause
            .downcast_ref::<std::io::Error>()
            .is_some_and(|e| e.kind() == std::io::ErrorKind::BrokenPipe)
    })
}
