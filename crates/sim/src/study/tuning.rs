//! Tuning one contender: CMA-ES over the logarithms of its knobs, each point costing the worst
//! of its three environments under the shared budget.

use serde::{Deserialize, Serialize};

use super::contender::{Contender, Knob};
use super::environment::{Environment, Variant, scenario};
use super::score::{Budget, Score};
use crate::error::SimError;
use crate::metrics::Metrics;
use crate::record::Record;
use crate::scenario::{ControllerSpec, Resources};
use crate::tune::{Bounds, CmaEs, Generation};

/// Run `controller` in `env` changed by `variant`: its record and score.
pub fn run(
    contender: Contender,
    controller: &ControllerSpec,
    budget: &Budget,
    env: Environment,
    variant: Variant,
) -> Result<(Record, Score), SimError> {
    let s = scenario(
        contender.name(),
        controller,
        &budget.torque_limit,
        env,
        variant,
    );
    let case = s.build(contender.name(), &Resources::default())?;
    let rec = case.run()?;
    let m = Metrics::of(&rec);
    let score = Score::of(&rec, &m);
    Ok((rec, score))
}

/// The cost of a controller: the worst over the three environments, infinite when a run fails.
pub fn cost(contender: Contender, controller: &ControllerSpec, budget: &Budget) -> f64 {
    let scores: Vec<Option<Score>> = Environment::ALL
        .iter()
        .map(|env| {
            run(contender, controller, budget, *env, Variant::Nominal)
                .ok()
                .map(|(_, s)| s)
        })
        .collect();
    budget.worst(scores.iter().map(Option::as_ref))
}

/// A tuned contender, as the presets keep it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Tuned {
    /// [`Contender::name`].
    pub contender: String,
    /// Cost at the start (the paper's gains or the documented defaults) and as tuned.
    pub start_cost: f64,
    pub cost: f64,
    pub evaluations: usize,
    /// How many times CMA-ES restarted (a run converged before the evaluations were spent);
    /// absent in presets written before it was recorded.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub restarts: Option<usize>,
    pub controller: ControllerSpec,
}

/// The contender's starting controller with every default written out (ADRC's b₀ and TDE's
/// M̄ come from the arm), so its knobs can be read.
pub fn resolved_start(contender: Contender, budget: &Budget) -> Result<ControllerSpec, SimError> {
    let s = scenario(
        contender.name(),
        &contender.start(),
        &budget.torque_limit,
        Environment::Ground,
        Variant::Nominal,
    );
    Ok(s.build(contender.name(), &Resources::default())?
        .resolved
        .controller)
}

/// The controller at the point `x` (log10 of each knob).
pub fn at(start: &ControllerSpec, knobs: &[Knob], x: &[f64]) -> ControllerSpec {
    let mut c = start.clone();
    for (k, v) in knobs.iter().zip(x) {
        k.set(&mut c, 10f64.powf(*v));
    }
    c
}

/// Tune `contender` with `search`, calling `observe` after every generation.
pub fn tune(
    contender: Contender,
    budget: &Budget,
    search: &CmaEs,
    observe: impl FnMut(&Generation),
) -> Result<Tuned, SimError> {
    let start = resolved_start(contender, budget)?;
    let knobs = contender.knobs();
    let (lo, hi): (Vec<f64>, Vec<f64>) = knobs
        .iter()
        .map(|k| {
            let (l, h) = k.bounds();
            (l.log10(), h.log10())
        })
        .unzip();
    let bounds = Bounds::new(lo, hi).map_err(|reason| SimError::Invalid {
        key: format!("study.{}", contender.name()),
        reason,
    })?;
    let x0: Vec<f64> = knobs
        .iter()
        .map(|k| k.get(&start).unwrap_or(k.bounds().0).log10())
        .collect();
    let f = |x: &[f64]| cost(contender, &at(&start, &knobs, x), budget);
    let outcome = search.minimize(f, &bounds, &x0, observe);
    Ok(Tuned {
        contender: contender.name().to_string(),
        start_cost: cost(contender, &start, budget),
        cost: outcome.value,
        evaluations: outcome.evaluations,
        restarts: Some(outcome.runs.saturating_sub(1)),
        controller: at(&start, &knobs, &outcome.x),
    })
}

/// The knobs of a tuned controller that ended within 1 % (on the log scale) of an edge of the
/// search box: where the box, not the cost, stopped the search.
pub fn at_bounds(contender: Contender, controller: &ControllerSpec) -> Vec<Knob> {
    contender
        .knobs()
        .into_iter()
        .filter(|k| {
            let (lo, hi) = k.bounds();
            let (lo, hi) = (lo.log10(), hi.log10());
            k.get(controller).is_some_and(|v| {
                let x = v.log10();
                x <= lo + 0.01 * (hi - lo) || x >= hi - 0.01 * (hi - lo)
            })
        })
        .collect()
}
