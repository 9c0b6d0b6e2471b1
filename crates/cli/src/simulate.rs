//! `spacearm simulate SCENARIO.toml` and the pieces `reproduce` shares with it: loading a
//! scenario and what it refers to, running it, writing one case's files.

use std::cell::Cell;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use anyhow::Context;
use clap::Args;
use serde_json::json;
use spacearm_sim::SimError;
use spacearm_sim::metrics::worst;
use spacearm_sim::scenario::{Case, Resources, Scenario, TrajectorySpec, check_name};
use spacearm_sim::trajectory::Samples;
use spacearm_sim::{Metrics, Record};

use crate::charts::{self, CaseInfo};
use crate::load::{locate, parse_toml, read_text, set_key};
use crate::out_dir::{OutputFolder, default_dest};
use crate::output::{case_summary, write_csv, write_json, write_scenario};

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
}

/// Read `t, x, y` rows (comma or whitespace separated, optional header) from a CSV trajectory.
pub fn read_samples(path: &Path) -> anyhow::Result<Samples> {
    let text = read_text(path)?;
    Samples::parse(&text, &path.display().to_string()).map_err(anyhow::Error::from)
}

/// Parse a scenario file, load the files it names (relative to it) and build the case.
pub fn load_case(path: &Path) -> anyhow::Result<Case> {
    let text = read_text(path)?;
    let scenario: Scenario = parse_toml(path, &text)?;
    build_case(path, scenario).map_err(|e| locate(path, &text, e))
}

/// Load the files `scenario` names (relative to `path`, the file it came from) and build it.
pub fn build_case(path: &Path, mut scenario: Scenario) -> anyhow::Result<Case> {
    let dir = path.parent().unwrap_or(Path::new("."));
    let mut res = Resources::default();
    if let Some(fis) = scenario.fis_file().map(str::to_string) {
        let fis_path = dir.join(&fis);
        res.fis_text = Some(read_text(&fis_path).map_err(|e| SimError::Invalid {
            key: "controller.fuzzy.fis".into(),
            reason: format!("{e:#}"),
        })?);
        // The resolved scenario must work from wherever it is written.
        let abs = std::path::absolute(&fis_path).unwrap_or(fis_path);
        if let Some(f) = scenario.controller.fuzzy.as_mut() {
            f.fis = abs.display().to_string();
        }
    }
    if let Some(csv) = scenario.csv_file().map(str::to_string) {
        let csv_path = dir.join(&csv);
        // Blamed on the scenario's key, so the message also says where the file was named.
        res.samples = Some(read_samples(&csv_path).map_err(|e| SimError::Invalid {
            key: "trajectory.file".into(),
            reason: format!("{e:#}"),
        })?);
        let abs = std::path::absolute(&csv_path).unwrap_or(csv_path);
        if let TrajectorySpec::Csv { file, .. } = &mut scenario.trajectory {
            *file = abs.display().to_string();
        }
    }
    if let Some(urdf) = scenario.urdf_file().map(str::to_string) {
        let urdf_path = dir.join(&urdf);
        let text = read_text(&urdf_path).map_err(|e| SimError::Invalid {
            key: "plant.model".into(),
            reason: format!("{e:#}"),
        })?;
        // URDF errors name the file as the scenario gave it, relative to the scenario.
        res.urdf = Some((text, urdf_path.display().to_string()));
        let abs = std::path::absolute(&urdf_path).unwrap_or(urdf_path);
        scenario.plant.model = Some(abs.display().to_string());
    }
    scenario
        .build(&file_stem(path), &res)
        .with_context(|| path.display().to_string())
}

/// A scenario's fallback name: its file's stem.
fn file_stem(path: &Path) -> String {
    path.file_stem()
        .map_or_else(|| "scenario".into(), |s| s.to_string_lossy().into_owned())
}

/// A scenario file kept as a TOML table too, so that sweeps and tuning can set keys in it
/// before each build.
pub struct Template {
    pub path: PathBuf,
    /// The scenario's `name`, else its file's stem.
    pub name: String,
    text: String,
    table: toml::Table,
}

impl Template {
    pub fn load(path: &Path) -> anyhow::Result<Self> {
        let text = read_text(path)?;
        // Parsed once as a scenario for the file's own errors (with lines), once as a table.
        let scenario: Scenario = parse_toml(path, &text)?;
        let table = toml::from_str(&text).with_context(|| path.display().to_string())?;
        // The name picks the output folder, which is claimed before any case is built.
        if let Some(name) = &scenario.name {
            check_name(name).with_context(|| path.display().to_string())?;
        }
        Ok(Template {
            path: path.to_path_buf(),
            name: scenario.name_or(&file_stem(path)),
            text,
            table,
        })
    }

    /// Set `key` for every case made from now on; `flag` names the option, for errors.
    pub fn set(&mut self, flag: &str, key: &str, value: toml::Value) -> anyhow::Result<()> {
        set_key(&mut self.table, key, value.clone()).with_context(|| format!("{flag} {key}"))?;
        // Judged at once, so that a mistake is the option's, before any run.
        self.case(flag, [(key, value)]).map(|_| ())
    }

    /// The case with `values` set at their dotted keys; `flag` names the command-line option
    /// they came from, for errors.
    pub fn case<'a>(
        &self,
        flag: &str,
        values: impl IntoIterator<Item = (&'a str, toml::Value)>,
    ) -> anyhow::Result<Case> {
        let values: Vec<(&str, toml::Value)> = values.into_iter().collect();
        let mut t = self.table.clone();
        for (key, value) in &values {
            set_key(&mut t, key, value.clone()).with_context(|| format!("{flag} {key}"))?;
        }
        // An error at or under a key set here is that option's fault, not the file's.
        let blame = |path: &str| {
            values
                .iter()
                .find(|(k, _)| {
                    path == *k
                        || path
                            .strip_prefix(*k)
                            .is_some_and(|r| r.starts_with(['.', '[']))
                })
                .map(|(k, v)| {
                    (
                        *k,
                        format!("{flag} {k}={}", spacearm_sim::sweep::show_value(v)),
                    )
                })
        };
        let scenario: Scenario =
            serde_path_to_error::deserialize(toml::Value::Table(t)).map_err(|e| {
                let path = e.path().to_string();
                let message = e.inner().message().trim().replace('\n', " ");
                match blame(&path) {
                    Some((_, who)) => anyhow::anyhow!("{who}: {message}"),
                    None => anyhow::anyhow!("{}: key {path}: {message}", self.path.display()),
                }
            })?;
        build_case(&self.path, scenario).map_err(|e| {
            match e.root_cause().downcast_ref::<SimError>() {
                Some(SimError::Invalid { key, reason }) => match blame(key) {
                    Some((k, who)) if k == key => anyhow::anyhow!("{who}: {reason}"),
                    Some((_, who)) => anyhow::anyhow!("{who}: {key}: {reason}"),
                    None => locate(&self.path, &self.text, e),
                },
                _ => e,
            }
        })
    }
}

/// Run a case, naming it in any error.
pub fn run_case(case: &Case) -> anyhow::Result<Record> {
    case.run().with_context(|| format!("case {}", case.name))
}

/// Planned RK4 steps beyond which `simulate` shows its progress on a terminal from the start.
const LONG_RUN_STEPS: u64 = 1_000_000;

/// [`run_case`], with a progress line on stderr when stderr is a terminal and the run is long:
/// more than [`LONG_RUN_STEPS`] RK4 steps planned, or still running after a second (the only
/// sign for Dormand–Prince, whose steps are not known ahead). Nothing otherwise.
fn run_case_showing_progress(case: &Case) -> anyhow::Result<Record> {
    if !std::io::stderr().is_terminal() {
        return run_case(case);
    }
    let periods = case.reference.t.len().saturating_sub(1);
    let long = case
        .integrator
        .planned_steps(periods)
        .is_some_and(|steps| steps > LONG_RUN_STEPS);
    let start = Instant::now();
    let shown = Cell::new(false);
    let show = |done: usize, total: usize| {
        if long || start.elapsed() >= Duration::from_secs(1) {
            let percent = done * 100 / total.max(1);
            eprint!("\r{}: {percent:3}% of {total} control periods", case.name);
            shown.set(true);
        }
    };
    let rec = case
        .run_with_progress(&show)
        .with_context(|| format!("case {}", case.name));
    if shown.get() {
        // Erase the progress line: the summary or the error takes its place.
        eprint!("\r\x1b[2K");
    }
    rec
}

/// Write one case's files into `dir`: `<name>.csv`, `scenario.toml` and, unless `plots` is
/// false, its figures. Returns the figure file names.
pub fn write_case(
    dir: &Path,
    case: &Case,
    rec: &Record,
    plots: bool,
) -> anyhow::Result<Vec<String>> {
    write_csv(&dir.join(format!("{}.csv", case.name)), rec)?;
    write_scenario(&dir.join("scenario.toml"), &case.resolved)?;
    if !plots {
        return Ok(Vec::new());
    }
    let title = case
        .resolved
        .description
        .clone()
        .unwrap_or_else(|| case.name.clone());
    charts::case_charts(
        dir,
        &CaseInfo {
            name: &case.name,
            title: &title,
            release_at: case.resolved.release.map(|r| r.at),
        },
        rec,
    )
}

pub fn run(args: SimulateArgs) -> anyhow::Result<()> {
    let case = load_case(&args.scenario)?;
    let dest = args
        .out
        .unwrap_or_else(|| default_dest("simulate", &case.name));
    let out = OutputFolder::claim(&dest, "simulate")?;
    let rec = run_case_showing_progress(&case)?;
    let metrics = Metrics::of(&rec);
    out.commit(|dir| {
        let figures = write_case(dir, &case, &rec, !args.no_plots)?;
        // The animated page draws planar arms; a URDF run has its figures and CSV.
        if case.plant.planar().is_some() {
            let page = crate::report_html::simulate_page(&case, &rec, &metrics, &figures)?;
            std::fs::write(dir.join("report.html"), page).context("cannot write report.html")?;
        }
        let summary = json!({
            "cases": [case_summary(&case, &metrics, &format!("{}.csv", case.name))],
            "claims": [],
        });
        write_json(&dir.join("summary.json"), &summary)
    })?;
    eprintln!(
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
