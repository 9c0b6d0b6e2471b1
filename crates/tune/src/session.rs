//! A tuning session over scenario files: a point of the search is the scenarios with the
//! tuned keys set to its values, run (in parallel) and scored by an [`Objective`]; the search
//! (Nelder–Mead or CMA-ES) records its history from the start point on. The binary parses the
//! request and writes what [`search`] returns.

use rayon::prelude::*;

use super::objective::Objective;
use super::{Bounds, CmaEs, CmaStop, Generation, NelderMead, Simplex, Stop};
use spacearm_scenario::Case;
use spacearm_scenario::load::{Template, get_key, run_case, set_key};
use spacearm_sim::Metrics;

/// One tuned key and its bounds.
#[derive(Debug, Clone, PartialEq)]
pub struct Param {
    pub key: String,
    pub lo: f64,
    pub hi: f64,
}

/// The search and its budget.
#[derive(Debug, Clone)]
pub enum Method {
    /// At most this many iterations.
    NelderMead {
        iterations: usize,
    },
    CmaEs(CmaEs),
}

/// The case of `source` with `x` written into the parameters' keys.
pub fn case(source: &Template, params: &[Param], x: &[f64]) -> anyhow::Result<Case> {
    let values = params
        .iter()
        .zip(x)
        .map(|(p, v)| (p.key.as_str(), toml::Value::Float(*v)));
    source.case("--param", values)
}

/// The parameter's value in a resolved scenario: a number, or a list of equal numbers (one
/// per joint).
pub fn start_value(case: &Case, key: &str) -> anyhow::Result<f64> {
    let table = toml::Table::try_from(&case.resolved)
        .map_err(|e| anyhow::anyhow!("serialising the scenario: {e}"))?;
    let Some(v) = get_key(&table, key) else {
        // set_key says which part is missing (a list too short, a value that is not a list).
        set_key(&mut table.clone(), key, toml::Value::Float(0.0))
            .map_err(|e| anyhow::anyhow!("--param {e}"))?;
        anyhow::bail!("--param {key}: the scenario has no such key");
    };
    let num = |v: &toml::Value| v.as_float().or_else(|| v.as_integer().map(|i| i as f64));
    match v {
        toml::Value::Array(a) if !a.is_empty() => {
            let first = num(&a[0]);
            if a.iter().all(|x| num(x).is_some() && num(x) == first) {
                Ok(first.unwrap_or(0.0))
            } else {
                anyhow::bail!(
                    "--param {key}: the scenario holds {v}; tuning sets one value for all joints"
                )
            }
        }
        other => {
            num(other).ok_or_else(|| anyhow::anyhow!("--param {key}: {other} is not a number"))
        }
    }
}

/// One evaluated point: per scenario the case run and its metrics (or why it failed), and
/// the combined cost.
pub struct Evaluation {
    pub runs: Vec<Result<(Case, Metrics), String>>,
    pub cost: f64,
}

/// Run the cases of one point (a failed build fails its run) and combine their costs.
pub fn score(built: Vec<anyhow::Result<Case>>, objective: &Objective) -> Evaluation {
    let runs: Vec<Result<(Case, Metrics), String>> = built
        .into_par_iter()
        .map(|case| {
            case.and_then(|case| {
                let metrics = Metrics::of(&run_case(&case)?);
                Ok((case, metrics))
            })
            .map_err(|e| format!("{e:#}"))
        })
        .collect();
    let cost = objective.point_cost(runs.iter().map(|r| r.as_ref().ok().map(|(_, m)| m)));
    Evaluation { runs, cost }
}

/// Build and score the point `x`.
pub fn evaluate(
    sources: &[Template],
    params: &[Param],
    x: &[f64],
    objective: &Objective,
) -> Evaluation {
    let built = sources.iter().map(|s| case(s, params, x)).collect();
    score(built, objective)
}

/// One row of `history.csv`: iteration, evaluations so far, best cost, best point.
pub type HistoryRow = (usize, usize, f64, Vec<f64>);

/// What the search found: the best point evaluated, why the search stopped, its history (row 0
/// the start point) and how many evaluated points had a failed run.
pub struct Search {
    pub x: Vec<f64>,
    pub value: f64,
    /// For the summary line and tune.json.
    pub stop: &'static str,
    /// Nelder–Mead iterations or CMA-ES generations.
    pub iterations: usize,
    pub evaluations: usize,
    pub history: Vec<HistoryRow>,
    pub failed: usize,
    /// CMA-ES only: how many times a run converged and the search began again.
    pub restarts: Option<usize>,
}

/// What is tuned: the scenarios, the parameters, the objective.
pub type Problem<'a> = (&'a [Template], &'a [Param], &'a Objective);

/// Search `bounds` from `start` (the point and its cost) by `method`; `tick` hears of every
/// iteration or generation (a progress line).
pub fn search(
    problem: Problem,
    bounds: &Bounds,
    start: (&[f64], f64),
    method: &Method,
    tick: &dyn Fn(&str),
) -> Search {
    let (sources, params, objective) = problem;
    // Row 0 is the start point as given (the first best may be another point).
    let mut history: Vec<HistoryRow> = vec![(0, 0, start.1, start.0.to_vec())];
    let failed = std::sync::atomic::AtomicUsize::new(0);
    let f = |x: &[f64]| {
        let e = evaluate(sources, params, x, objective);
        if e.runs.iter().any(|r| r.is_err()) {
            failed.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        }
        e.cost
    };
    let (x, value, stop, iterations, evaluations, restarts) = match method {
        Method::NelderMead { iterations } => {
            let solver = NelderMead {
                max_iterations: *iterations,
                ..NelderMead::default()
            };
            let o = solver.minimize(f, bounds, start.0, |s: &Simplex| {
                let (x, v) = s.best();
                history.push((s.iterations, s.evaluations, v, x.to_vec()));
                tick(&format!("best cost {v:.6}"));
            });
            let stop = match o.stop {
                Stop::Converged => "converged",
                Stop::MaxIterations => "iteration limit",
            };
            (o.x, o.value, stop, o.iterations, o.evaluations, None)
        }
        Method::CmaEs(solver) => {
            let mut generations = 0;
            let o = solver.minimize(f, bounds, start.0, |g: &Generation| {
                generations += 1;
                history.push((generations, g.evaluations, g.best_value, g.best.to_vec()));
                tick(&format!("best cost {:.6}", g.best_value));
            });
            let stop = match o.stop {
                CmaStop::Converged => "converged",
                CmaStop::MaxEvaluations => "evaluation limit",
            };
            let restarts = o.runs.saturating_sub(1);
            (
                o.x,
                o.value,
                stop,
                generations,
                o.evaluations,
                Some(restarts),
            )
        }
    };
    Search {
        x,
        value,
        stop,
        iterations,
        evaluations,
        history,
        failed: failed.into_inner(),
        restarts,
    }
}
