//! `spacearm reproduce`: the paper's section 4 with its own parameters, the verdict on each of
//! its claims, an ablation over the choices it leaves open, figures and a report.

use std::path::PathBuf;
use std::time::Instant;

use clap::Args;
use spacearm_output::OutputFolder;
use spacearm_output::reproduce::write_reproduction;
use spacearm_sim::paper;

use crate::progress::Progress;

#[derive(Args, Debug)]
pub struct ReproduceArgs {
    /// Output folder. Replaced only when every case has run and every file is written, and
    /// only if `spacearm reproduce` wrote it.
    #[arg(long, default_value = "out/reproduce")]
    out: PathBuf,
    /// Skip the PNG/SVG figures.
    #[arg(long)]
    no_plots: bool,
    /// No progress on stderr (the summary line and errors still print).
    #[arg(long, short)]
    quiet: bool,
}

pub fn run(args: ReproduceArgs) -> anyhow::Result<()> {
    let started = Instant::now();
    let out = OutputFolder::claim(&args.out, "reproduce")?;
    let progress = Progress::new(
        "reproduce",
        paper::steps() + usize::from(!args.no_plots),
        args.quiet,
    );
    let rep = paper::reproduce(&|step| progress.tick(step))?;
    out.commit(|dir| write_reproduction(dir, &rep, !args.no_plots, &|| progress.tick("figures")))?;
    progress.finish();
    let failed: Vec<&str> = rep
        .claims
        .iter()
        .filter(|c| !c.holds)
        .map(|c| c.id)
        .collect();
    say!(
        "reproduce: {} cases, {} ablation variants, {} runs beyond the paper in {:.2} s -> {}/report.md; claims not holding: {}",
        rep.runs.len(),
        rep.ablation.len(),
        rep.beyond.len(),
        started.elapsed().as_secs_f64(),
        args.out.display(),
        if failed.is_empty() {
            "none".to_string()
        } else {
            failed.join(", ")
        }
    );
    Ok(())
}
