//! A scenario over a grid of values of its keys: the grid's checks and its combinations, in a
//! fixed order (first axis slowest) so that a sweep's table is the same however it is run.

use crate::load::{Template, normal_key, run_case};
use spacearm_sim::error::SimError;

/// Most runs one sweep may ask for.
pub const MAX_RUNS: usize = 1_000_000;

/// One varied key (dotted, e.g. `controller.fuzzy.k2`) and the values it takes.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    /// The dotted scenario key (normal form once in a [`SweepGrid`]).
    pub key: String,
    /// The values tried, in order; each is judged by the scenario's own validation.
    pub values: Vec<toml::Value>,
}

/// The grid of a sweep, checked: no key twice or inside another varied key, at least one value
/// per key, at most [`MAX_RUNS`] combinations (counted without overflow).
#[derive(Debug, Clone, PartialEq)]
pub struct SweepGrid {
    axes: Vec<Axis>,
    runs: usize,
}

fn refuse(key: &str, reason: String) -> SimError {
    SimError::Invalid {
        key: key.to_string(),
        reason,
    }
}

/// The dotted keys of a sweep in their normal form ([`normal_key`]), refused when one is given
/// twice (in any spelling) or lies inside another (`plant` and `plant.g`, `kp` and `kp[1]`): a
/// run would set one over the other while the table showed both.
pub fn check_keys<'a>(keys: impl IntoIterator<Item = &'a str>) -> Result<Vec<String>, SimError> {
    let inside = |outer: &str, inner: &str| {
        inner
            .strip_prefix(outer)
            .is_some_and(|rest| rest.starts_with(['.', '[']))
    };
    let mut normal: Vec<(String, &str)> = Vec::new();
    for key in keys {
        let k = normal_key(key).map_err(|e| refuse(key.trim(), format!("{e:#}")))?;
        if let Some((b, given)) = normal
            .iter()
            .find(|(b, _)| *b == k || inside(b, &k) || inside(&k, b))
        {
            return Err(if *b == k && *given != key {
                refuse(
                    &k,
                    format!(
                        "given twice ({given:?} and {key:?} are one key); give all its values at once"
                    ),
                )
            } else if *b == k {
                refuse(&k, "given twice; give all its values at once".into())
            } else {
                refuse(&k, format!("one key lies inside the other ({b})"))
            });
        }
        normal.push((k, key));
    }
    Ok(normal.into_iter().map(|(k, _)| k).collect())
}

impl SweepGrid {
    /// The grid of `axes`, their keys in normal form (see [`check_keys`]).
    pub fn new(mut axes: Vec<Axis>) -> Result<Self, SimError> {
        if let Some(a) = axes.iter().find(|a| a.values.is_empty()) {
            return Err(refuse(&a.key, "no values to try".into()));
        }
        let keys = check_keys(axes.iter().map(|a| a.key.as_str()))?;
        for (a, k) in axes.iter_mut().zip(keys) {
            a.key = k;
        }
        let runs = axes
            .iter()
            .try_fold(1usize, |n, a| n.checked_mul(a.values.len()))
            .filter(|&n| n <= MAX_RUNS);
        let Some(runs) = runs else {
            let shown: Vec<String> = axes.iter().map(|a| a.values.len().to_string()).collect();
            return Err(refuse(
                "",
                format!(
                    "{} combinations, at most {MAX_RUNS} allowed",
                    shown.join(" × ")
                ),
            ));
        };
        Ok(SweepGrid { axes, runs })
    }

    /// The axes, keys in normal form, in the order given (the first varies slowest).
    pub fn axes(&self) -> &[Axis] {
        &self.axes
    }

    /// Number of combinations.
    pub fn runs(&self) -> usize {
        self.runs
    }

    /// Combination `k` (0 ≤ k < runs) as one (key, value) per axis; the first axis varies
    /// slowest.
    pub fn combination(&self, mut k: usize) -> Vec<(&str, &toml::Value)> {
        let mut picks = vec![0; self.axes.len()];
        for (i, a) in self.axes.iter().enumerate().rev() {
            picks[i] = k % a.values.len();
            k /= a.values.len();
        }
        self.axes
            .iter()
            .zip(picks)
            .map(|(a, p)| (a.key.as_str(), &a.values[p]))
            .collect()
    }
}

pub use crate::load::show_value;

/// Refuse a grid that is mistaken as a whole (see [`SweepGrid::new`]) or holds a value that
/// fails on its own, before any run: a typo must not cost the whole grid's time. `flag` names
/// the option the values came from in errors (`--vary` for `spacearm sweep`).
pub fn check_grid(template: &Template, flag: &str, axes: Vec<Axis>) -> anyhow::Result<SweepGrid> {
    let grid = SweepGrid::new(axes).map_err(|e| match e {
        SimError::Invalid { key, reason } if key.is_empty() => anyhow::anyhow!("{flag}: {reason}"),
        SimError::Invalid { key, reason } => anyhow::anyhow!("{flag} {key}: {reason}"),
        other => other.into(),
    })?;
    for a in grid.axes() {
        for v in &a.values {
            template.case(flag, [(a.key.as_str(), v.clone())])?;
        }
    }
    Ok(grid)
}

/// Run combination `k` of `grid`: the labels of its values (as [`show_value`] writes them) and
/// its metrics, or the message of why it failed. The same for every caller, so a sweep's table
/// does not depend on how its runs are spread over threads or machines.
pub fn run_combination(
    template: &Template,
    flag: &str,
    grid: &SweepGrid,
    k: usize,
) -> (Vec<String>, RunOutcome) {
    let combination = grid.combination(k);
    let values = combination.into_iter().map(|(key, v)| (key, v.clone()));
    run_values(template, flag, values)
}

/// Run `template` with `values` set at their dotted keys (one row of a Monte Carlo sample):
/// the labels of the values and the run's metrics or error, as [`run_combination`].
pub fn run_values<'a>(
    template: &Template,
    flag: &str,
    values: impl IntoIterator<Item = (&'a str, toml::Value)>,
) -> (Vec<String>, RunOutcome) {
    let values: Vec<(&str, toml::Value)> = values.into_iter().collect();
    let labels: Vec<String> = values.iter().map(|(_, v)| show_value(v)).collect();
    let outcome = template
        .case(flag, values)
        .and_then(|case| Ok(spacearm_sim::Metrics::of(&run_case(&case)?)))
        .map_err(|e| format!("{e:#}"));
    (labels, outcome)
}

/// The outcome of one run of a sweep: its metrics, or why it failed.
pub type RunOutcome = Result<spacearm_sim::Metrics, String>;
