//! The `spacearm` binary: arguments, the terminal, and every file a command writes (the sim
//! crate reads a scenario's own files through the `Files` source this binary gives it).
// Doc comments on the argument structs are clap's help text, written for a terminal, not rustdoc.
#![allow(rustdoc::broken_intra_doc_links, rustdoc::invalid_html_tags)]

/// `eprintln!` that never panics: a line of progress, a summary or an error on stderr, dropped
/// when stderr cannot take it (closed, or a full disk) instead of ending the run with a panic.
macro_rules! say {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stderr(), $($arg)*);
    }};
}

mod checked_json;
mod dynamics;
mod dynamics_urdf;
mod fuzzy_cmd;
mod load;
mod progress;
mod reproduce;
mod simulate;
mod study;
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
    /// Run one scenario file: CSV, resolved scenario, summary.json, figures, report.html.
    Simulate(simulate::SimulateArgs),
    /// Run one scenario over a grid of values of any of its keys.
    Sweep(sweep::SweepArgs),
    /// Tune numeric scenario keys (gains, scalings) to minimise the worst cost over scenarios.
    Tune(tune::TuneArgs),
    /// Tune every controller under one actuator budget for the ground, orbit and the release,
    /// and compare them (the study `reproduce` re-runs from presets/study.toml).
    Study(study::StudyArgs),
    /// Print the dynamics of a model at one state as one JSON object.
    Dynamics(dynamics::DynamicsArgs),
    /// Fuzzy inference systems: evaluate, plot and convert .fis, .fll and .fcl files.
    #[command(subcommand)]
    Fuzzy(fuzzy_cmd::FuzzyCommand),
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(err) => {
            if !err.use_stderr() {
                // --help and --version go to stdout and succeed, if stdout takes them.
                return match err.print() {
                    Ok(()) => ExitCode::SUCCESS,
                    Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => ExitCode::SUCCESS,
                    Err(e) => {
                        say!("error: writing output: {e}");
                        ExitCode::from(2)
                    }
                };
            }
            if err.kind() == clap::error::ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand {
                // `spacearm` alone (or a command group alone): the help is the useful answer.
                let _ = err.print();
                return ExitCode::from(2);
            }
            say!("{}", one_line(&err.render().to_string()));
            return ExitCode::from(2);
        }
    };
    spacearm_output::folder::install_signal_cleanup();
    let result = match cli.command {
        Command::Reproduce(args) => reproduce::run(args),
        Command::Simulate(args) => simulate::run(args),
        Command::Sweep(args) => sweep::run(args),
        Command::Tune(args) => tune::run(args),
        Command::Study(args) => study::run(args),
        Command::Dynamics(args) => dynamics::run(args),
        Command::Fuzzy(cmd) => fuzzy_cmd::run(cmd),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(err) if reader_went_away(&err) => ExitCode::SUCCESS,
        Err(err) => {
            say!("error: {}", shorten_long_words(&format!("{err:#}")));
            ExitCode::from(2)
        }
    }
}

/// clap's message in one line: what is wrong, the possible values and the "did you mean" tip,
/// without the usage block.
fn one_line(rendered: &str) -> String {
    let mut line = String::new();
    let mut listing = false;
    for part in rendered
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .take_while(|l| !l.starts_with("Usage:") && !l.starts_with("For more information"))
    {
        if line.is_empty() {
            // "…were not provided:" names them on the next lines; other lines are remarks.
            listing = part.ends_with(':');
        } else if line.ends_with(':') || part.starts_with('[') {
            line.push(' ');
        } else {
            line.push_str(if listing { ", " } else { "; " });
        }
        line.push_str(part);
    }
    if line.is_empty() {
        line.push_str("error: invalid arguments");
    }
    line
}

/// Longest run of characters without a space that an error message repeats whole: longer runs
/// are pieces of the input (a 3000-character key, a field of a CSV), shortened.
const LONGEST_WORD: usize = 160;

/// The message with every overlong word cut to its first characters, an ellipsis and its
/// closing quote, if it had one.
fn shorten_long_words(message: &str) -> String {
    message
        .split(' ')
        .map(|word| {
            if word.chars().count() <= LONGEST_WORD {
                return word.to_string();
            }
            let mut cut: String = word.chars().take(60).collect();
            cut.push('…');
            if let Some(end) = word.trim_end_matches([':', ',', ';', '.']).chars().last()
                && matches!(end, '`' | '"' | '\'' | ')' | ']')
            {
                cut.push(end);
            }
            cut
        })
        .collect::<Vec<_>>()
        .join(" ")
}

/// Print `line` and a newline on stdout: a stdout that cannot take it (a full disk, `/dev/full`)
/// is an error ("writing output: …", exit 2), not the panic of `println!`.
fn print_line(line: &str) -> anyhow::Result<()> {
    use std::io::Write as _;
    let mut out = std::io::stdout().lock();
    writeln!(out, "{line}")
        .and_then(|()| out.flush())
        .map_err(|e| anyhow::Error::new(e).context("writing output"))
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
