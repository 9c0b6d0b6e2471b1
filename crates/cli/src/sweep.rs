//! `spacearm sweep SCENARIO.toml --vary KEY=V1,V2,...`: the same scenario over a grid of values
//! of any of its keys, in parallel, one row of metrics per combination.

use std::path::PathBuf;

use anyhow::bail;
use clap::Args;
use rayon::prelude::*;
use spacearm_output::sweep::write_sweep;
use spacearm_output::{OutputFolder, default_dest};
use spacearm_sim::sweep::{Axis, RunOutcome, check_grid, run_combination};

use crate::progress::Progress;
use crate::simulate::Template;

/// Most completed runs drawn as bar charts (one bar per run); a larger sweep writes its table
/// and summary only, and says so on stderr.
pub const MAX_CHART_RUNS: usize = 60;

#[derive(Args, Debug)]
pub struct SweepArgs {
    /// Scenario file (TOML) to vary.
    scenario: PathBuf,
    /// KEY=V1,V2,...: a scenario key (dotted path, e.g. plant.g or controller.fuzzy.k2) and the
    /// values to try, as TOML values (bare words are strings: tables=as-printed,swapped).
    /// Repeat for a grid over several keys.
    #[arg(long = "vary", required = true, value_name = "KEY=V1,V2,...")]
    vary: Vec<String>,
    /// Output folder (default: out/sweep/<scenario name>). Replaced only when the sweep
    /// succeeds, and only if `spacearm sweep` wrote it.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Skip the charts (skipped anyway above MAX_CHART_RUNS = 60 completed runs: one bar per
    /// run).
    #[arg(long)]
    no_plots: bool,
    /// No progress on stderr (the summary line and errors still print).
    #[arg(long, short)]
    quiet: bool,
}

/// Split at commas that are not inside brackets or quotes, so `kp=[250, 200],[100, 80]` works.
fn split_values(text: &str) -> Vec<&str> {
    let (mut parts, mut depth, mut quoted, mut start) = (Vec::new(), 0i32, false, 0);
    for (i, c) in text.char_indices() {
        match c {
            '"' => quoted = !quoted,
            '[' | '{' if !quoted => depth += 1,
            ']' | '}' if !quoted => depth -= 1,
            ',' if !quoted && depth == 0 => {
                parts.push(text[start..i].trim());
                start = i + 1;
            }
            _ => {}
        }
    }
    parts.push(text[start..].trim());
    parts
}

fn parse_axis(spec: &str) -> anyhow::Result<Axis> {
    let Some((key, values)) = spec.split_once('=') else {
        bail!("--vary {spec}: expected KEY=V1,V2,... (e.g. --vary plant.g=1.62,3.71,9.8)");
    };
    let key = key.trim();
    if key.is_empty() || key.split('.').any(|k| k.trim().is_empty()) {
        bail!("--vary {spec}: the key must be a dotted path such as controller.kp");
    }
    let values = split_values(values)
        .into_iter()
        .map(|v| {
            if v.is_empty() {
                bail!("--vary {spec}: empty value");
            }
            Ok(crate::load::toml_value(v))
        })
        .collect::<anyhow::Result<Vec<_>>>()?;
    Ok(Axis {
        key: key.to_string(),
        values,
    })
}

pub fn run(args: SweepArgs) -> anyhow::Result<()> {
    let path = &args.scenario;
    let template = Template::load(path)?;
    let axes = args
        .vary
        .iter()
        .map(|s| parse_axis(s))
        .collect::<anyhow::Result<Vec<_>>>()?;
    let grid = check_grid(&template, "--vary", axes)?;
    let name = &template.name;
    let dest = args
        .out
        .clone()
        .unwrap_or_else(|| default_dest("sweep", name));
    let out = OutputFolder::claim(&dest, "sweep")?;
    let progress = Progress::new("sweep", grid.runs(), args.quiet);
    let results: Vec<(Vec<String>, RunOutcome)> = (0..grid.runs())
        .into_par_iter()
        .map(|k| {
            let (labels, outcome) = run_combination(&template, "--vary", &grid, k);
            progress.tick(&labels.join(", "));
            (labels, outcome)
        })
        .collect();
    progress.finish();
    // A key that is wrong for every value is a mistake in the command, not a result.
    if let Some((_, Err(first))) = results.first()
        && results.iter().all(|(_, r)| r.is_err())
    {
        bail!("every run of the sweep failed; the first: {first}");
    }
    let ok = results.iter().filter(|(_, r)| r.is_ok()).count();
    if !args.no_plots && ok > MAX_CHART_RUNS {
        say!(
            "sweep: {ok} completed runs, more than {MAX_CHART_RUNS} bars: no bar charts \
             (the table is sweep.csv)"
        );
    }
    let charts = !args.no_plots && ok <= MAX_CHART_RUNS;
    out.commit(|dir| write_sweep(dir, path, grid.axes(), &results, charts))?;
    say!(
        "sweep {name}: {ok} of {} runs completed -> {}",
        results.len(),
        dest.display()
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_split_outside_brackets_and_quotes() {
        assert_eq!(split_values("1, 2.5,3"), vec!["1", "2.5", "3"]);
        assert_eq!(
            split_values("[250, 200],[100, 80]"),
            vec!["[250, 200]", "[100, 80]"]
        );
        assert_eq!(split_values("\"a,b\",c"), vec!["\"a,b\"", "c"]);
    }

    #[test]
    fn axes_parse_toml_values_and_bare_words() {
        let a = parse_axis("controller.fuzzy.tables=as-printed,swapped").unwrap();
        assert_eq!(
            a.values,
            vec![
                toml::Value::String("as-printed".into()),
                toml::Value::String("swapped".into())
            ]
        );
        let a = parse_axis("plant.g=1.62, 9.8").unwrap();
        assert_eq!(
            a.values,
            vec![toml::Value::Float(1.62), toml::Value::Float(9.8)]
        );
        assert!(parse_axis("plant.g").is_err());
        assert!(parse_axis("=1").is_err());
        assert!(parse_axis("plant..g=1").is_err());
    }
}
