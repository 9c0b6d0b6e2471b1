//! `spacearm simulate SCENARIO.toml`: loading a scenario and what it refers to, running it
//! with progress, writing its folder (through `spacearm_output::case`).

use std::cell::OnceCell;
use std::path::PathBuf;
use std::time::{Duration, Instant};

use anyhow::Context;
use clap::Args;
use spacearm_sim::metrics::worst;
use spacearm_sim::scenario::Case;
use spacearm_sim::{Metrics, Record};

use spacearm_output::case::write_simulation;
use spacearm_output::{OutputFolder, default_dest};

use crate::progress::Progress;

#[derive(Args, Debug)]
pub struct SimulateArgs {
    /// Scenario file (TOML); see examples/ and the README.
    scenario: PathBuf,
    /// Output folder (default: out/simulate/<scenario name>). Replaced only when the run
    /// succeeds, and only if `spacearm simulate` wrote it.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Skip the PNG/SVG figures.
    #[arg(long)]
    no_plots: bool,
    /// No progress on stderr (shown only for long runs: a bar on a terminal, a few lines
    /// otherwise).
    #[arg(long)]
    quiet: bool,
}

pub use spacearm_sim::load::{Template, load_case};

/// Planned RK4 steps beyond which `simulate` shows its progress on a terminal from the start.
const LONG_RUN_STEPS: u64 = 1_000_000;

/// [`spacearm_sim::load::run_case`], with progress on stderr (see [`Progress`]) once the run proves long: more than
/// [`LONG_RUN_STEPS`] RK4 steps planned, or still running after a second (the only sign for
/// Dormand–Prince, whose steps are not known ahead). Nothing for a short run or with `quiet`.
fn run_case_showing_progress(case: &Case, quiet: bool) -> anyhow::Result<Record> {
    let periods = case.reference.t.len().saturating_sub(1);
    let long = case
        .integrator
        .planned_steps(periods)
        .is_some_and(|steps| steps > LONG_RUN_STEPS);
    let start = Instant::now();
    let progress: OnceCell<Progress> = OnceCell::new();
    let show = |done: usize, total: usize| {
        if quiet || !(long || start.elapsed() >= Duration::from_secs(1)) {
            return;
        }
        progress
            .get_or_init(|| Progress::new("simulate", total, false))
            .at(done, "control periods");
    };
    let rec = case
        .run_with_progress(&show)
        .with_context(|| format!("case {}", case.name));
    if let Some(p) = progress.get() {
        p.finish();
    }
    rec
}

pub fn run(args: SimulateArgs) -> anyhow::Result<()> {
    let case = load_case(&args.scenario)?;
    let dest = args
        .out
        .unwrap_or_else(|| default_dest("simulate", &case.name));
    let out = OutputFolder::claim(&dest, "simulate")?;
    let rec = run_case_showing_progress(&case, args.quiet)?;
    let metrics = Metrics::of(&rec);
    out.commit(|dir| write_simulation(dir, &case, &rec, &metrics, !args.no_plots))?;
    say!(
        "{}: RMS joint error {:.4} rad, final {:.4} rad, RMS task error {:.4} m, peak torque {:.2} N·m -> {}",
        case.name,
        worst(&metrics.rms_joint_error),
        worst(&metrics.final_joint_error),
        metrics.rms_task_error,
        worst(&metrics.max_abs_torque),
        dest.display()
    );
    Ok(())
}
