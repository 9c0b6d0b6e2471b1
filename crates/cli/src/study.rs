//! `spacearm study`: tune every controller of the study with CMA-ES under the shared actuator
//! budget, then re-run the tuned ones in the three environments and under the perturbations,
//! and write the tables, the figure, the report and the presets.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

use anyhow::{Context, bail};
use clap::Args;
use spacearm_sim::study::{self, Budget, Contender, Evaluation, Presets};
use spacearm_sim::tune::CmaEs;

use crate::charts;
use crate::out_dir::OutputFolder;
use crate::output::write_table;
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
            eprintln!(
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
        std::fs::write(dir.join("study.toml"), presets.to_toml()).context("writing study.toml")?;
        write_study(dir, &ev, &presets, plots)?;
        crate::output::write_json(&dir.join("summary.json"), &summary(&ev, &presets))
    })?;
    eprintln!(
        "study: {} -> {}",
        study::report::answer(&ev.verdicts()),
        dest.display()
    );
    Ok(())
}

/// Write the study's tables, figure and report section (`study.md`) into `dir`.
pub fn write_study(
    dir: &Path,
    ev: &Evaluation,
    presets: &Presets,
    plots: bool,
) -> anyhow::Result<()> {
    write_table(
        &dir.join("table.csv"),
        &study::report::table_columns(),
        study::report::table_rows(ev),
    )?;
    write_table(
        &dir.join("robustness.csv"),
        &study::report::robustness_columns(),
        study::report::robustness_rows(ev),
    )?;
    let figure = if plots && !ev.releases.is_empty() {
        let runs: Vec<(&str, &spacearm_sim::Record)> = ev
            .releases
            .iter()
            .map(|(c, r)| (c.description(), r))
            .collect();
        charts::compare_runs(
            dir,
            "errors-through-release",
            "Joint errors through the ground-to-orbit release, tuned controllers",
            spacearm_plot::record_figures::Signal::Error,
            &runs,
            Some(spacearm_sim::paper::RELEASE_AT),
        )?;
        Some("errors-through-release.png")
    } else {
        None
    };
    let md = study::report::markdown(ev, presets, figure);
    std::fs::write(dir.join("study.md"), md).context("writing study.md")?;
    Ok(())
}

/// The study's numbers for a summary.json: how it was tuned, the verdicts, every run.
pub fn summary(ev: &Evaluation, presets: &Presets) -> serde_json::Value {
    let rows: Vec<serde_json::Value> = ev
        .rows
        .iter()
        .map(|r| {
            let mut v = serde_json::json!({
                "controller": r.contender,
                "environment": r.environment,
                "variant": r.variant,
            });
            let o = v.as_object_mut().expect("object");
            match &r.score {
                Ok(s) => {
                    o.insert("score".into(), serde_json::json!(s));
                    o.insert("tracks_well".into(), serde_json::json!(s.tracks_well()));
                }
                Err(e) => {
                    o.insert("error".into(), serde_json::json!(e));
                }
            }
            v
        })
        .collect();
    serde_json::json!({
        "command": presets.command,
        "budget": presets.budget,
        "answer": study::report::answer(&ev.verdicts()),
        "verdicts": ev.verdicts(),
        "payload_holding_torque": ev.payload_holding_torque,
        "runs": rows,
    })
}
