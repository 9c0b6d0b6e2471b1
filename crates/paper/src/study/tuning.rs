//! Tuning one contender: CMA-ES over the logarithms of its knobs, each point costing the worst
//! of its three environments under the shared budget.

use serde::{Deserialize, Serialize};

use super::contender::{Contender, Knob, with_knobs};
use super::environment::{Environment, Variant, scenario};
use super::score::{Budget, Score};
use spacearm_scenario::Resources;
use spacearm_sim::controllers::ControllerSection;
use spacearm_sim::error::SimError;
use spacearm_sim::metrics::Metrics;
use spacearm_sim::record::Record;
use spacearm_tune::{Bounds, CmaEs, Generation};

/// Run `controller` in `env` changed by `variant`: its record and score.
pub fn run(
    contender: Contender,
    controller: &ControllerSection,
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
pub fn cost(contender: Contender, controller: &ControllerSection, budget: &Budget) -> f64 {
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
    /// Cost at the start (the paper's gains or the documented defaults), rad (see [`cost`]).
    pub start_cost: f64,
    /// Cost as tuned, rad: the best the search evaluated, its start (the knobs of the start,
    /// through their logarithms and clamped into the box) included.
    pub cost: f64,
    /// Cost evaluations the search made (each runs the three environments).
    pub evaluations: usize,
    /// How many times CMA-ES restarted (a run converged before the evaluations were spent);
    /// absent in presets written before it was recorded.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub restarts: Option<usize>,
    /// The tuned `[controller]` section, every default written out.
    pub controller: ControllerSection,
}

/// The contender's starting controller with every default written out (ADRC's b₀ and TDE's
/// M̄ come from the arm), so its knobs can be read, and the arm's joints.
pub fn resolved_start(
    contender: Contender,
    budget: &Budget,
) -> Result<(ControllerSection, usize), SimError> {
    let s = scenario(
        contender.name(),
        &contender.start(),
        &budget.torque_limit,
        Environment::Ground,
        Variant::Nominal,
    );
    let case = s.build(contender.name(), &Resources::default())?;
    Ok((case.resolved.controller, case.plant.sizes().joints))
}

/// The controller at the point `x` (log10 of each knob); a point the spec refuses is infinitely
/// costly, not an abort.
pub fn at(
    start: &ControllerSection,
    knobs: &[Knob],
    x: &[f64],
) -> Result<ControllerSection, SimError> {
    let set: Vec<(&Knob, f64)> = knobs
        .iter()
        .zip(x)
        .map(|(k, v)| (k, 10f64.powf(*v)))
        .collect();
    with_knobs(start, &set)
}

/// Tune `contender` with `search`, calling `observe` after every generation.
pub fn tune(
    contender: Contender,
    budget: &Budget,
    search: &CmaEs,
    observe: impl FnMut(&Generation),
) -> Result<Tuned, SimError> {
    let (start, joints) = resolved_start(contender, budget)?;
    let knobs = contender.knobs(joints);
    let (lo, hi): (Vec<f64>, Vec<f64>) = knobs
        .iter()
        .map(|k| {
            let (l, h) = k.bounds;
            (l.log10(), h.log10())
        })
        .unzip();
    let bounds = Bounds::new(lo, hi).map_err(|reason| SimError::Invalid {
        key: format!("study.{}", contender.name()),
        reason,
    })?;
    let x0: Vec<f64> = knobs
        .iter()
        .map(|k| k.get(&start).unwrap_or(k.bounds.0).log10())
        .collect();
    let f = |x: &[f64]| match at(&start, &knobs, x) {
        Ok(c) => cost(contender, &c, budget),
        Err(_) => f64::INFINITY,
    };
    let outcome = search.minimize(f, &bounds, &x0, observe);
    Ok(Tuned {
        contender: contender.name().to_string(),
        start_cost: cost(contender, &start, budget),
        cost: outcome.value,
        evaluations: outcome.evaluations,
        restarts: Some(outcome.runs.saturating_sub(1)),
        controller: at(&start, &knobs, &outcome.x)?,
    })
}

/// The knobs of a tuned controller that ended within 1 % (on the log scale) of an edge of the
/// search box: where the box, not the cost, stopped the search.
pub fn at_bounds(contender: Contender, controller: &ControllerSection, joints: usize) -> Vec<Knob> {
    contender
        .knobs(joints)
        .into_iter()
        .filter(|k| {
            let (lo, hi) = k.bounds;
            let (lo, hi) = (lo.log10(), hi.log10());
            k.get(controller).is_some_and(|v| {
                let x = v.log10();
                x <= lo + 0.01 * (hi - lo) || x >= hi - 0.01 * (hi - lo)
            })
        })
        .collect()
}
