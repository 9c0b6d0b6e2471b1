//! `spacearm fuzzy plot FILE --out DIR` (FILE a .fis, .fll or .fcl): one chart per variable with every term labelled,
//! and each output's control surface over the first two inputs as a heat map with a colour
//! bar (a curve for one-input systems). PNG and SVG of each, from the figures of
//! `spacearm_plot::fuzzy_figures`. The charts are written into a temporary sibling folder that
//! replaces DIR only when everything has been drawn.

use std::path::{Path, PathBuf};

use anyhow::{Context, bail};
use clap::Args;
use spacearm_fuzzy::{Engine, EngineOptions, Format, Resolution};
use spacearm_plot::Figure;
use spacearm_plot::fuzzy_figures::fis_figures;

#[derive(Args)]
pub struct PlotArgs {
    /// The fuzzy system: a MATLAB .fis, fuzzylite .fll or IEC 61131-7 .fcl file.
    pub fis: PathBuf,
    /// The file's format, when its extension does not say (fis, fll, fcl).
    #[arg(long)]
    pub format: Option<Format>,
    /// Folder to write the charts into (default: out/fuzzy-plot/<file stem>). Replaced as a
    /// whole when drawing succeeds, and only if `spacearm fuzzy plot` wrote it.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Cells per axis of the control-surface heat maps.
    #[arg(long, default_value_t = 100)]
    pub grid: usize,
    /// Defuzzification used for the control surfaces.
    #[arg(long, default_value = "exact")]
    pub resolution: Resolution,
}

/// Every chart, as PNG and SVG, into `dir`.
fn draw_all(figures: &[(String, Figure)], dir: &Path) -> anyhow::Result<()> {
    for (stem, fig) in figures {
        spacearm_output::charts::write_figure(dir, stem, fig)?;
    }
    Ok(())
}

pub fn run(args: PlotArgs) -> anyhow::Result<()> {
    let doc = super::load(&args.fis, args.format)?;
    let system = doc.system.clone();
    let options = EngineOptions {
        resolution: args.resolution,
        ..doc.options()
    };
    let engine =
        Engine::new(&system, options).with_context(|| format!("{}", args.fis.display()))?;
    if args.grid == 0 || args.grid > 1000 {
        bail!("--grid must be between 1 and 1000, found {}", args.grid);
    }
    let dest = args.out.clone().unwrap_or_else(|| {
        let stem = args.fis.file_stem().unwrap_or_default().to_string_lossy();
        spacearm_output::default_dest("fuzzy-plot", &spacearm_scenario::name_from(&stem))
    });
    let out = spacearm_output::OutputFolder::claim(&dest, "fuzzy-plot")?;
    // The figures are plain data: made (and their bounds checked) before anything is written.
    let figures = fis_figures(&system, &engine, args.grid)
        .with_context(|| format!("{}", args.fis.display()))?;
    out.commit(|tmp| draw_all(&figures, tmp))?;
    Ok(())
}
