//! `spacearm study`: tune every controller of the study with CMA-ES under the shared actuator
//! budget, then re-run the tuned ones in the three environments and under the perturbations,
//! and write the tables, the figure, the report and the presets.

use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};

use anyhow::{Context, bail};
use clap::Args;
use spacearm_sim::study::{self, Budget, Contender, Presets};
use spacearm_sim::tune::CmaEs;

use spacearm_output::OutputFolder;
use spacearm_output::study::{summary, write_study};

use crate::progress::Progress;

/// Most evaluations one controller's search may ask for.
const MAX_EVALUATIONS: usize = 1_000_000;

#[derive(Args, Debug)]
pub struct StudyArgs {
    /// Most CMA-ES evaluations per controller (each runs the ground, orbit and release cases).
    #[arg(long, default_value_t = 2000)]
    evaluations: usize,
    /// Seed of the CMA-ES sampling: the same seed, the same study.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Tune only these controllers (comma-separated names; default all).
    #[arg(long, value_delimiter = ',')]
    only: Vec<String>,
    /// Output folder (default: out/study). Replaced only on success, and only if
    /// `spacearm study` wrote it.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Skip the figure.
    #[arg(long)]
    no_plots: bool,
    /// No progress on stderr.
    #[arg(long, short)]
    quiet: bool,
}

fn contenders(only: &[String]) -> anyhow::Result<Vec<Contender>> {
    if only.is_empty() {
        return Ok(Contender::ALL.to_vec());
    }
    let names = Contender::ALL.map(|c| c.name()).join(", ");
    only.iter()
        .map(|n| {
            Contender::from_name(n.trim()).with_context(|| {
                format!("--only: unknown controller {n:?}, expected one of {names}")
            })
        })
        .collect()
}

/// The command line that reproduces a study (what the presets record).
fn command_line(args: &StudyArgs) -> String {
    let mut s = format!(
        "spacearm study --evaluations {} --seed {}",
        args.evaluations, args.seed
    );
    if !args.only.is_empty() {
        s += &format!(" --only {}", args.only.join(","));
    }
    s
}

pub fn run(args: StudyArgs) -> anyhow::Result<()> {
    if args.evaluations == 0 || args.evaluations > MAX_EVALUATIONS {
        bail!(
            "--evaluations {}: expected 1 to {MAX_EVALUATIONS}",
            args.evaluations
        );
    }
    let chosen = contenders(&args.only)?;
    let dest = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("out").join("study"));
    let out = OutputFolder::claim(&dest, "study")?;
    let budget = Budget::default();
    let search = CmaEs {
        seed: args.seed,
        max_evaluations: args.evaluations,
        ..CmaEs::default()
    };
    let mut tuned = Vec::new();
    for c in &chosen {
        let label = c.name();
        let progress = Progress::new("study", args.evaluations, args.quiet);
        let last = AtomicUsize::new(0);
        let t = study::tune(*c, &budget, &search, |g| {
            let before = last.swap(g.evaluations, Ordering::Relaxed);
            for _ in before..g.evaluations.min(args.evaluations) {
                progress.tick(label);
            }
        })?;
        progress.finish();
        if !args.quiet {
            say!(
                "study: {label}: cost {:.5} -> {:.5} in {} evaluations, {} restarts",
                t.start_cost,
                t.cost,
                t.evaluations,
                t.restarts.unwrap_or(0)
            );
        }
        tuned.push(t);
    }
    let presets = Presets {
        command: command_line(&args),
        seed: args.seed,
        max_evaluations: args.evaluations,
        budget,
        tuned,
    };
    let ev = study::evaluate(&presets, &|| {})?;
    let plots = !args.no_plots;
    out.commit(|dir| {
        spacearm_output::files::write_text(&dir.join("study.toml"), presets.to_toml())?;
        write_study(dir, &ev, &presets, plots)?;
        spacearm_output::files::write_json(&dir.join("summary.json"), &summary(&ev, &presets))
    })?;
    say!(
        "study: {} -> {}",
        study::report::answer(&ev.verdicts()),
        dest.display()
    );
    Ok(())
}
