//! A tuning session over scenario files: a point of the search is the scenarios with the
//! tuned keys set to its values, run (in parallel) and scored by an [`Objective`]; the search
//! (any [`Solver`]) records its history from the start point on. The binary parses the request
//! and writes what [`search`] returns.

use rayon::prelude::*;

use super::objective::Objective;
use super::{Bounds, Progress, Solver};
use spacearm_scenario::Case;
use spacearm_scenario::load::{Template, get_key, run_case, set_key};
use spacearm_sim::Metrics;

/// One tuned key and its bounds.
#[derive(Debug, Clone, PartialEq)]
pub struct Param {
    /// The dotted scenario key (`controller.kp`, `controller.kp[1]`); a list key is set to
    /// the one value for every entry.
    pub key: String,
    /// Lower bound, in the key's unit.
    pub lo: f64,
    /// Upper bound, in the key's unit.
    pub hi: f64,
}

/// The case of `source` with `x` written into the parameters' keys; `origin` names where the
/// parameters came from in errors (the command-line option, say).
///
/// # Errors
///
/// A key the scenario cannot hold, or a value its validation refuses, blamed on `origin` and
/// the key.
pub fn case(
    source: &Template,
    (params, origin): (&[Param], &str),
    x: &[f64],
) -> anyhow::Result<Case> {
    let values = params
        .iter()
        .zip(x)
        .map(|(p, v)| (p.key.as_str(), toml::Value::Float(*v)));
    source.case(origin, values)
}

/// The parameter's value in a resolved scenario: a number, or a list of equal numbers (one
/// per joint); `origin` names where the key came from in errors.
///
/// # Errors
///
/// The resolved scenario has no such key, holds a list of different values (tuning sets one
/// value for all joints), or holds something that is not a number.
pub fn start_value(case: &Case, key: &str, origin: &str) -> anyhow::Result<f64> {
    let table = toml::Table::try_from(&case.resolved)
        .map_err(|e| anyhow::anyhow!("serialising the scenario: {e}"))?;
    let Some(v) = get_key(&table, key) else {
        // set_key says which part is missing (a list too short, a value that is not a list).
        set_key(&mut table.clone(), key, toml::Value::Float(0.0))
            .map_err(|e| anyhow::anyhow!("{origin} {e}"))?;
        anyhow::bail!("{origin} {key}: the scenario has no such key");
    };
    let num = |v: &toml::Value| v.as_float().or_else(|| v.as_integer().map(|i| i as f64));
    match v {
        toml::Value::Array(a) if !a.is_empty() => {
            let first = num(&a[0]);
            if a.iter().all(|x| num(x).is_some() && num(x) == first) {
                Ok(first.unwrap_or(0.0))
            } else {
                anyhow::bail!(
                    "{origin} {key}: the scenario holds {v}; tuning sets one value for all joints"
                )
            }
        }
        other => {
            num(other).ok_or_else(|| anyhow::anyhow!("{origin} {key}: {other} is not a number"))
        }
    }
}

/// One evaluated point: per scenario the case run and its metrics (or why it failed), and
/// the combined cost.
pub struct Evaluation {
    /// One entry per scenario, in the order of the sources: the case and its metrics, or the
    /// error (building or running) in words.
    pub runs: Vec<Result<(Case, Metrics), String>>,
    /// The point's cost ([`Objective::point_cost`]): `+∞` when any run failed.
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
pub fn evaluate(problem: &Problem, x: &[f64]) -> Evaluation {
    let built = problem
        .sources
        .iter()
        .map(|s| case(s, (problem.params, problem.origin), x))
        .collect();
    score(built, problem.objective)
}

/// One row of `history.csv`: iteration, evaluations so far, best cost, best point.
pub type HistoryRow = (usize, usize, f64, Vec<f64>);

/// What the search found: the best point evaluated, why the search stopped, its history (row 0
/// the start point) and how many evaluated points had a failed run.
pub struct Search {
    /// The best point evaluated, one value per parameter.
    pub x: Vec<f64>,
    /// Its cost.
    pub value: f64,
    /// For the summary line and tune.json.
    pub stop: &'static str,
    /// Nelder–Mead iterations or CMA-ES generations.
    pub iterations: usize,
    /// Points evaluated (each point runs every scenario).
    pub evaluations: usize,
    /// Row 0 the start point as given, then one row per iteration reported by the solver.
    pub history: Vec<HistoryRow>,
    /// Evaluated points of which at least one run failed.
    pub failed: usize,
    /// CMA-ES only: how many times a run converged and the search began again.
    pub restarts: Option<usize>,
}

/// What is tuned: the scenarios, the parameters (and where they came from, for errors), the
/// objective.
#[derive(Clone, Copy)]
pub struct Problem<'a> {
    /// The scenarios every point is run on; its cost is the worst of theirs.
    pub sources: &'a [Template],
    /// The tuned keys, in the order of a point's coordinates.
    pub params: &'a [Param],
    /// Names the parameters' origin in errors (`--param` for the command line).
    pub origin: &'a str,
    /// How the runs are scored.
    pub objective: &'a Objective,
}

/// Search `bounds` from `start` (the point and its cost) with `solver`; `tick` hears of every
/// iteration (a progress line).
pub fn search(
    problem: &Problem,
    bounds: &Bounds,
    start: (&[f64], f64),
    solver: &dyn Solver,
    tick: &dyn Fn(&str),
) -> Search {
    // Row 0 is the start point as given (the first best may be another point).
    let mut history: Vec<HistoryRow> = vec![(0, 0, start.1, start.0.to_vec())];
    let failed = std::sync::atomic::AtomicUsize::new(0);
    let f = |x: &[f64]| {
        let e = evaluate(problem, x);
        if e.runs.iter().any(|r| r.is_err()) {
            failed.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        }
        e.cost
    };
    let found = solver.minimize(&f, bounds, start.0, &mut |p: &Progress| {
        history.push((p.iteration, p.evaluations, p.best_value, p.best.to_vec()));
        tick(&format!("best cost {:.6}", p.best_value));
    });
    Search {
        x: found.x,
        value: found.value,
        stop: found.stop,
        iterations: found.iterations,
        evaluations: found.evaluations,
        history,
        failed: failed.into_inner(),
        restarts: found.restarts,
    }
}
