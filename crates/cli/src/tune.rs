//! `spacearm tune SCENARIO.toml [MORE.toml ...] --param KEY=LO..HI ...`: Nelder–Mead or CMA-ES over any
//! numeric scenario keys, minimising the worst cost over all the scenarios given, so that one
//! set of gains must serve every environment (the ground and orbit, say).

use std::path::{Path, PathBuf};

use anyhow::{Context, bail};
use clap::Args;
use serde_json::{Value, json};
use spacearm_tune::objective::{Cost, Objective};
use spacearm_tune::session::{
    self, Evaluation, Param, Problem, Search, case, evaluate, score, start_value,
};
use spacearm_tune::{NelderMead, Solver};

/// The option the tuned keys come from, as errors name it.
const ORIGIN: &str = "--param";
use spacearm_tune::{Bounds, CmaEs};

use crate::progress::Progress;
use crate::simulate::Template;
use spacearm_output::charts;
use spacearm_output::files::{number, write_json, write_scenario, write_table};
use spacearm_output::{OutputFolder, default_dest};

/// Most iterations one tuning run may ask for.
const MAX_ITERATIONS: usize = 100_000;
/// Most CMA-ES evaluations one tuning run may ask for: as many points as the most Nelder–Mead
/// iterations (each evaluation runs every scenario once; about a day at 1 s per point).
const MAX_EVALUATIONS: usize = 100_000;

#[derive(Args, Debug)]
pub struct TuneArgs {
    /// Scenario files (TOML). Every parameter is set in every scenario; the cost is the worst
    /// over them.
    #[arg(required = true)]
    scenarios: Vec<PathBuf>,
    /// KEY=LO..HI: a numeric scenario key (dotted, e.g. controller.fuzzy.k2) and its bounds.
    /// Tuning starts from the first scenario's value (clamped into the bounds). Repeat per key.
    #[arg(long = "param", required = true, value_name = "KEY=LO..HI")]
    params: Vec<String>,
    /// What one run costs: rms (worst-joint RMS error), final (worst-joint mean |e| over the
    /// last second) or task (RMS end-effector error).
    #[arg(long, default_value = "rms", value_parser = str::parse::<Cost>)]
    cost: Cost,
    /// Weight on effort: adds W × the worst joint's RMS torque (N·m) to each run's cost.
    #[arg(long, default_value_t = 0.0, value_parser = non_negative, allow_hyphen_values = true)]
    effort: f64,
    /// The search: nelder-mead (local, from the scenario's values) or cma-es (global, a
    /// population with restarts).
    #[arg(long, value_enum, default_value_t = Method::NelderMead)]
    method: Method,
    /// Most Nelder–Mead iterations, at most 100 000.
    #[arg(long, default_value_t = 200)]
    iterations: usize,
    /// Most CMA-ES evaluations (each runs every scenario once), at most 100 000.
    #[arg(long, default_value_t = 2000)]
    evaluations: usize,
    /// Seed of the CMA-ES sampling: the same seed, the same search.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// KEY=VALUE set in every scenario before tuning (e.g. an actuator budget:
    /// --set plant.torque_limit=[60.0,20.0]). Repeat per key.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
    /// Output folder (default: out/tune/<first scenario name>). Replaced only on success, and
    /// only if `spacearm tune` wrote it.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Skip the chart.
    #[arg(long)]
    no_plots: bool,
    /// No progress on stderr (the summary line and errors still print).
    #[arg(long, short)]
    quiet: bool,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum Method {
    NelderMead,
    CmaEs,
}

fn non_negative(s: &str) -> Result<f64, String> {
    match crate::load::finite_f64(s)? {
        v if v >= 0.0 => Ok(v),
        v => Err(format!("expected a weight >= 0, got {v}")),
    }
}

fn parse_param(spec: &str) -> anyhow::Result<Param> {
    let usage = || format!("--param {spec}: expected KEY=LO..HI (e.g. controller.fuzzy.k2=0..60)");
    let (key, range) = spec.split_once('=').with_context(usage)?;
    let (lo, hi) = range.split_once("..").with_context(usage)?;
    let key = key.trim();
    if key.is_empty() || key.split('.').any(|k| k.trim().is_empty()) {
        bail!("--param {spec}: the key must be a dotted path such as controller.kp");
    }
    let num = |v: &str| {
        crate::load::finite_f64(v).map_err(|e| anyhow::anyhow!("--param {spec}: bound {e}"))
    };
    let (lo, hi) = (num(lo)?, num(hi)?);
    if lo >= hi {
        bail!("--param {spec}: expected LO < HI, got {lo}..{hi}");
    }
    Ok(Param {
        key: key.to_string(),
        lo,
        hi,
    })
}

/// The parameters and scenarios of a request, checked: keys once each, scenario names distinct
/// (each tuned scenario is written as `best/<name>.toml`).
fn request(args: &TuneArgs) -> anyhow::Result<(Vec<Param>, Vec<Template>)> {
    if args.iterations == 0 || args.iterations > MAX_ITERATIONS {
        bail!(
            "--iterations {}: expected 1 to {MAX_ITERATIONS}",
            args.iterations
        );
    }
    if args.evaluations == 0 || args.evaluations > MAX_EVALUATIONS {
        bail!(
            "--evaluations {}: expected 1 to {MAX_EVALUATIONS}",
            args.evaluations
        );
    }
    let params = args
        .params
        .iter()
        .map(|s| parse_param(s))
        .collect::<anyhow::Result<Vec<_>>>()?;
    for (i, p) in params.iter().enumerate() {
        if params[..i].iter().any(|q| q.key == p.key) {
            bail!("--param {}: given twice", p.key);
        }
    }
    let mut sources = args
        .scenarios
        .iter()
        .map(|p| Template::load(p))
        .collect::<anyhow::Result<Vec<_>>>()?;
    for spec in &args.set {
        let (key, value) = spec
            .split_once('=')
            .with_context(|| format!("--set {spec}: expected KEY=VALUE"))?;
        let value = crate::load::toml_value(value.trim());
        for s in &mut sources {
            s.set("--set", key.trim(), value.clone())?;
        }
    }
    for (i, s) in sources.iter().enumerate() {
        if let Some(t) = sources[..i].iter().find(|t| t.name == s.name) {
            bail!(
                "{} and {} are both named \"{}\"; give each scenario its own name",
                t.path.display(),
                s.path.display(),
                s.name
            );
        }
    }
    Ok((params, sources))
}

/// The CMA-ES search the arguments ask for.
fn cma_es(args: &TuneArgs) -> CmaEs {
    CmaEs {
        seed: args.seed,
        max_evaluations: args.evaluations,
        ..CmaEs::default()
    }
}

pub fn run(args: TuneArgs) -> anyhow::Result<()> {
    let (params, sources) = request(&args)?;
    let dest = args
        .out
        .clone()
        .unwrap_or_else(|| default_dest("tune", &sources[0].name));
    let out = OutputFolder::claim(&dest, "tune")?;
    // Start from the first scenario's own values; every scenario must accept every key.
    let first = case(&sources[0], (&[], ORIGIN), &[])?;
    let x0 = params
        .iter()
        .map(|p| start_value(&first, &p.key, ORIGIN))
        .collect::<anyhow::Result<Vec<_>>>()?;
    let bounds = Bounds::new(
        params.iter().map(|p| p.lo).collect(),
        params.iter().map(|p| p.hi).collect(),
    )
    .map_err(|e| anyhow::anyhow!("--param: {e}"))?;
    let mut x_start = x0.clone();
    bounds.clamp(&mut x_start);
    // Every scenario must accept every key: a build that fails here is a mistake in the command.
    let start_cases = sources
        .iter()
        .map(|s| case(s, (&params, ORIGIN), &x_start))
        .collect::<anyhow::Result<Vec<_>>>()?;
    let objective = Objective {
        cost: args.cost,
        effort: args.effort,
    };
    let start = score(start_cases.into_iter().map(Ok).collect(), &objective);
    // One tick per iteration or generation; a converged run ends early. CMA-ES evaluates the
    // start, then generations of λ points while they fit the budget (restarts double λ, so
    // they take fewer).
    let solver: Box<dyn Solver> = match args.method {
        Method::NelderMead => Box::new(NelderMead {
            max_iterations: args.iterations,
            ..NelderMead::default()
        }),
        Method::CmaEs => Box::new(cma_es(&args)),
    };
    let progress = Progress::new("tune", solver.planned_iterations(params.len()), args.quiet);
    let problem = Problem {
        sources: &sources,
        params: &params,
        origin: ORIGIN,
        objective: &objective,
    };
    let found = session::search(
        &problem,
        &bounds,
        (&x_start, start.cost),
        solver.as_ref(),
        &|what: &str| progress.tick(what),
    );
    progress.finish();
    let outcome = &found;
    if !outcome.value.is_finite() {
        let why = start
            .runs
            .iter()
            .find_map(|r| r.as_ref().err().cloned())
            .unwrap_or_default();
        bail!(
            "every point tried failed to run ({} evaluations); at the start: {why}",
            outcome.evaluations
        );
    }
    // The solver's best is the best point it evaluated; the start as evaluated above may still
    // be better if the solver never met it exactly.
    let evaluated;
    let (x_best, best): (&[f64], &Evaluation) = if start.cost <= outcome.value {
        (&x_start, &start)
    } else {
        evaluated = evaluate(&problem, &outcome.x);
        (&outcome.x, &evaluated)
    };
    let report = Report {
        sources: &sources,
        params: &params,
        objective,
        x0: &x0,
        x_start: &x_start,
        start: &start,
        x_best,
        best,
        found: &found,
        method: args.method,
    };
    out.commit(|dir| report.write(dir, !args.no_plots))?;
    say!("{} -> {}", report.summary_line(), dest.display());
    Ok(())
}

struct Report<'a> {
    sources: &'a [Template],
    params: &'a [Param],
    objective: Objective,
    x0: &'a [f64],
    x_start: &'a [f64],
    start: &'a Evaluation,
    x_best: &'a [f64],
    best: &'a Evaluation,
    found: &'a Search,
    method: Method,
}

impl Report<'_> {
    /// The line printed at the end: costs, how the search stopped, how many points failed.
    fn summary_line(&self) -> String {
        let (outcome, failed) = (self.found, self.found.failed);
        let shown: Vec<String> = self
            .params
            .iter()
            .zip(self.x_best)
            .map(|(p, v)| format!("{} = {v:.6}", p.key))
            .collect();
        format!(
            "tune: cost {:.6} -> {:.6} in {} iterations ({}; {} points tried, {failed} of them with a failed run{}) at {}",
            self.start.cost,
            self.best.cost,
            outcome.iterations,
            outcome.stop,
            outcome.evaluations,
            if 2 * failed > outcome.evaluations {
                ": most of the box fails to run, narrow the bounds"
            } else {
                ""
            },
            shown.join(", "),
        )
    }

    fn point(&self, x: &[f64], e: &Evaluation) -> Value {
        let values: serde_json::Map<String, Value> = self
            .params
            .iter()
            .zip(x)
            .map(|(p, v)| (p.key.clone(), json!(v)))
            .collect();
        let runs: Vec<Value> = self
            .sources
            .iter()
            .zip(&e.runs)
            .map(|(s, r)| match r {
                Ok((_, m)) => json!({"scenario": s.name, "metrics": m}),
                Err(err) => json!({"scenario": s.name, "error": err}),
            })
            .collect();
        // serde_json writes the infinite cost of a failed point as null.
        json!({"values": values, "cost": e.cost, "runs": runs})
    }

    fn write(&self, dir: &Path, plots: bool) -> anyhow::Result<()> {
        let mut summary = json!({
            "scenarios": self.sources.iter().map(|s| s.path.display().to_string()).collect::<Vec<_>>(),
            "params": self.params.iter().zip(self.x0).zip(self.x_best).map(|((p, x0), xb)| json!({
                "key": p.key, "lo": p.lo, "hi": p.hi, "scenario_value": x0, "best": xb,
            })).collect::<Vec<_>>(),
            "cost": {
                "per_run": self.objective.cost.description(),
                "effort_weight": self.objective.effort,
                "combined": Objective::COMBINED,
            },
            "start": self.point(self.x_start, self.start),
            "best": self.point(self.x_best, self.best),
            "method": match self.method { Method::NelderMead => "nelder-mead", Method::CmaEs => "cma-es" },
            "stop": self.found.stop,
            "iterations": self.found.iterations,
            "evaluations": self.found.evaluations,
            "evaluations_with_a_failed_run": self.found.failed,
        });
        if let Some(r) = self.found.restarts {
            summary["restarts"] = json!(r);
        }
        write_json(&dir.join("tune.json"), &summary)?;

        let mut header: Vec<String> = ["iteration", "evaluations", "cost"]
            .map(String::from)
            .into();
        header.extend(self.params.iter().map(|p| p.key.clone()));
        let rows = self.found.history.iter().map(|(it, ev, v, x)| {
            let mut row = vec![it.to_string(), ev.to_string(), number(*v)];
            row.extend(x.iter().map(|v| number(*v)));
            row
        });
        write_table(&dir.join("history.csv"), &header, rows)?;

        // The tuned scenarios, resolved: `spacearm simulate` on one reproduces its row.
        let best_dir = dir.join("best");
        std::fs::create_dir_all(&best_dir).context("cannot create best/")?;
        // The best cost is finite, so every run of the best point succeeded.
        for (case, _) in self.best.runs.iter().flatten() {
            write_scenario(
                &best_dir.join(format!("{}.toml", case.name)),
                &case.resolved,
            )?;
        }

        if plots {
            let x: Vec<f64> = self.found.history.iter().map(|h| h.0 as f64).collect();
            let mut panels = vec![charts::SeriesPanel {
                y_label: "cost".into(),
                lines: vec![(
                    "best so far".into(),
                    self.found.history.iter().map(|h| h.2).collect(),
                )],
            }];
            for (i, p) in self.params.iter().enumerate() {
                panels.push(charts::SeriesPanel {
                    y_label: p.key.clone(),
                    lines: vec![(
                        "best vertex".into(),
                        self.found.history.iter().map(|h| h.3[i]).collect(),
                    )],
                });
            }
            charts::series_chart(
                dir,
                "convergence",
                &format!("Tuning: {}", self.objective.cost.description()),
                "iteration",
                &x,
                &panels,
            )?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn params_parse_bounds_and_refuse_nonsense() {
        assert_eq!(
            parse_param("controller.fuzzy.k2 = 0..60").unwrap(),
            Param {
                key: "controller.fuzzy.k2".into(),
                lo: 0.0,
                hi: 60.0
            }
        );
        assert_eq!(parse_param("controller.kp=-5..1e3").unwrap().lo, -5.0);
        for bad in [
            "controller.kp",
            "controller.kp=1",
            "controller.kp=3..1",
            "controller.kp=a..1",
            "controller.kp=0..inf",
            "=0..1",
            "a..b=0..1",
        ] {
            assert!(parse_param(bad).is_err(), "{bad}");
        }
    }
}
