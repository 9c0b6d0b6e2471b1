//! `spacearm simulate SCENARIO.toml` and the pieces `reproduce` shares with it: loading a
//! scenario and what it refers to, running it, writing one case's files.

use std::cell::Cell;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use anyhow::{Context, bail};
use clap::Args;
use serde_json::json;
use spacearm_sim::metrics::worst;
use spacearm_sim::scenario::{Case, Resources, Scenario, TrajectorySpec};
use spacearm_sim::trajectory::Samples;
use spacearm_sim::{Metrics, Record};

use crate::charts::{self, CaseInfo};
use crate::load::{parse_toml, read_text, set_key};
use crate::output::{case_summary, write_csv, write_folder_atomically, write_json, write_scenario};

#[derive(Args, Debug)]
pub struct SimulateArgs {
    /// Scenario file (TOML); see examples/ and the README.
    scenario: PathBuf,
    /// Output folder (default: out/<scenario name>). Replaced only when the run succeeds.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Skip the PNG/SVG figures.
    #[arg(long)]
    no_plots: bool,
}

/// Read `t, x, y` rows (comma or whitespace separated, optional header) from a CSV trajectory.
pub fn read_samples(path: &Path) -> anyhow::Result<Samples> {
    let text = read_text(path)?;
    let mut rows = Vec::new();
    let mut first = true;
    for (i, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let fields: Vec<&str> = line
            .split(|c: char| c == ',' || c.is_whitespace())
            .filter(|f| !f.is_empty())
            .collect();
        let bad = fields.iter().position(|f| f.parse::<f64>().is_err());
        if std::mem::take(&mut first) && bad.is_some() {
            continue; // a header row such as `t,x,y`
        }
        if let Some(c) = bad {
            bail!(
                "{}:{}: column {}: expected a number, found {:?}",
                path.display(),
                i + 1,
                c + 1,
                fields[c]
            );
        }
        if fields.len() != 3 {
            bail!(
                "{}:{}: expected 3 columns (t, x, y), found {}",
                path.display(),
                i + 1,
                fields.len()
            );
        }
        let v: Vec<f64> = fields
            .iter()
            .map(|f| f.parse::<f64>().unwrap_or(f64::NAN))
            .collect();
        if let Some(c) = v.iter().position(|x| !x.is_finite()) {
            bail!(
                "{}:{}: column {}: expected a finite number, found {}",
                path.display(),
                i + 1,
                c + 1,
                v[c]
            );
        }
        rows.push((v[0], v[1], v[2]));
    }
    Samples::new(&rows, &path.display().to_string()).map_err(anyhow::Error::from)
}

/// Parse a scenario file, load the files it names (relative to it) and build the case.
pub fn load_case(path: &Path) -> anyhow::Result<Case> {
    let text = read_text(path)?;
    let scenario: Scenario = parse_toml(path, &text)?;
    build_case(path, scenario)
}

/// Load the files `scenario` names (relative to `path`, the file it came from) and build it.
pub fn build_case(path: &Path, mut scenario: Scenario) -> anyhow::Result<Case> {
    let dir = path.parent().unwrap_or(Path::new("."));
    let mut res = Resources::default();
    if let Some(fis) = scenario.fis_file().map(str::to_string) {
        let fis_path = dir.join(&fis);
        res.fis_text = Some(
            read_text(&fis_path)
                .with_context(|| format!("{}: controller.fuzzy.fis", path.display()))?,
        );
        // The resolved scenario must work from wherever it is written.
        let abs = std::path::absolute(&fis_path).unwrap_or(fis_path);
        if let Some(f) = scenario.controller.fuzzy.as_mut() {
            f.fis = abs.display().to_string();
        }
    }
    if let Some(csv) = scenario.csv_file().map(str::to_string) {
        let csv_path = dir.join(&csv);
        res.samples = Some(
            read_samples(&csv_path)
                .with_context(|| format!("{}: trajectory.file", path.display()))?,
        );
        let abs = std::path::absolute(&csv_path).unwrap_or(csv_path);
        scenario.trajectory = TrajectorySpec::Csv {
            file: abs.display().to_string(),
        };
    }
    scenario
        .build(&file_stem(path), &res)
        .with_context(|| path.display().to_string())
}

/// A scenario's fallback name: its file's stem.
fn file_stem(path: &Path) -> String {
    path.file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "scenario".into())
}

/// A scenario file kept as a TOML table too, so that sweeps and tuning can set keys in it
/// before each build.
pub struct Template {
    pub path: PathBuf,
    /// The scenario's `name`, else its file's stem.
    pub name: String,
    table: toml::Table,
}

impl Template {
    pub fn load(path: &Path) -> anyhow::Result<Self> {
        let text = read_text(path)?;
        // Parsed once as a scenario for the file's own errors (with lines), once as a table.
        let scenario: Scenario = parse_toml(path, &text)?;
        let table = toml::from_str(&text).with_context(|| path.display().to_string())?;
        Ok(Template {
            path: path.to_path_buf(),
            name: scenario.name_or(&file_stem(path)),
            table,
        })
    }

    /// The case with `values` set at their dotted keys; `flag` names the command-line option
    /// they came from, for errors.
    pub fn case<'a>(
        &self,
        flag: &str,
        values: impl IntoIterator<Item = (&'a str, toml::Value)>,
    ) -> anyhow::Result<Case> {
        let mut t = self.table.clone();
        for (key, value) in values {
            set_key(&mut t, key, value).with_context(|| format!("{flag} {key}"))?;
        }
        let scenario: Scenario =
            serde_path_to_error::deserialize(toml::Value::Table(t)).map_err(|e| {
                anyhow::anyhow!(
                    "{}: key {}: {}",
                    self.path.display(),
                    e.path(),
                    e.inner().message()
                )
            })?;
        build_case(&self.path, scenario)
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
        },
        rec,
    )
}

pub fn run(args: SimulateArgs) -> anyhow::Result<()> {
    let case = load_case(&args.scenario)?;
    let rec = run_case_showing_progress(&case)?;
    let metrics = Metrics::of(&rec);
    let dest = args
        .out
        .unwrap_or_else(|| PathBuf::from("out").join(&case.name));
    write_folder_atomically(&dest, |dir| {
        write_case(dir, &case, &rec, !args.no_plots)?;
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
