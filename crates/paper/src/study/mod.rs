//! The paper's own question, answered side by side: which controller tracks the circle on the
//! ground, in orbit and through the release, within one actuator budget? Every contender is
//! tuned by the same CMA-ES on the same cost ([`tune`], run by `spacearm study`), the results
//! are shipped as presets, and [`evaluate`] re-runs them in the three environments and under
//! the perturbations of [`Variant`] (run by `spacearm reproduce`).

mod contender;
mod environment;
pub mod report;
mod score;
mod tuning;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

pub use contender::{Contender, Knob, kind_of, with_knobs};
pub use environment::{ANGLE_NOISE, Environment, Variant, scenario};
pub use score::{Budget, EFFORT_PRICE, Score, TORQUE_LIMIT, chattering};
pub use tuning::{Tuned, at, at_bounds, cost, resolved_start, run, tune};

use spacearm_sim::error::SimError;
use spacearm_sim::record::Record;

/// The tuned controllers shipped with spacearm (written by `spacearm study`).
pub const SHIPPED: &str = include_str!("../../../../presets/study.toml");

/// What `spacearm study` writes and `reproduce` reads: how the tuning was run and its results.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Presets {
    /// The command that wrote them.
    pub command: String,
    /// Seed of every contender's CMA-ES search.
    pub seed: u64,
    /// Evaluation budget of each contender's search.
    pub max_evaluations: usize,
    /// The actuator limits and the effort price the contenders were tuned under.
    pub budget: Budget,
    /// One tuned controller per contender, in the order they were tuned.
    pub tuned: Vec<Tuned>,
}

impl Presets {
    /// Read presets from TOML text.
    ///
    /// # Errors
    ///
    /// [`SimError::Invalid`] at `study presets` when the text is not TOML or not this schema
    /// (unknown keys are refused).
    pub fn parse(text: &str) -> Result<Presets, SimError> {
        toml::from_str(text).map_err(|e| SimError::Invalid {
            key: "study presets".into(),
            reason: e.to_string(),
        })
    }

    /// The shipped presets.
    pub fn shipped() -> Result<Presets, SimError> {
        Presets::parse(SHIPPED)
    }

    /// The presets as TOML text, as `spacearm study` writes `presets/study.toml`.
    pub fn to_toml(&self) -> String {
        toml::to_string(self).expect("presets are plain data")
    }

    /// The tuned controller of `c`.
    pub fn get(&self, c: Contender) -> Option<&Tuned> {
        self.tuned.iter().find(|t| t.contender == c.name())
    }
}

/// One re-run of a tuned contender.
#[derive(Debug, Clone, Serialize)]
pub struct Row {
    /// The controller.
    pub contender: Contender,
    /// Where it ran.
    pub environment: Environment,
    /// What was changed from the tuning conditions.
    pub variant: Variant,
    /// The score, or why the run failed.
    pub score: Result<Score, String>,
}

/// Every tuned contender re-run in every environment under every variant.
#[derive(Debug, Clone)]
pub struct Evaluation {
    /// The contenders evaluated, in the presets' order.
    pub contenders: Vec<Contender>,
    /// The budget the runs were made under (the presets').
    pub budget: Budget,
    /// One row per contender, environment and variant.
    pub rows: Vec<Row>,
    /// The nominal release runs, in the contenders' order (those that ran).
    pub releases: Vec<(Contender, Record)>,
    /// Largest |G(q_d)| per joint along the ground reference with the payload, N·m: what
    /// merely holding it costs.
    pub payload_holding_torque: Vec<f64>,
}

/// Largest |G(q_d)| per joint of the arm changed by `variant`, on the ground along the circle.
pub fn holding_torque(variant: Variant) -> Result<Vec<f64>, SimError> {
    let c = Contender::Pid;
    let s = scenario(
        c.name(),
        &c.start(),
        &TORQUE_LIMIT,
        Environment::Ground,
        variant,
    );
    crate::gravity_load(&s.build(c.name(), &spacearm_scenario::Resources::default())?)
}

/// A contender's verdict: tracks well in every environment (nominal), and under which
/// perturbations it still does.
#[derive(Debug, Clone, Serialize)]
pub struct Verdict {
    /// The controller judged.
    pub contender: Contender,
    /// Whether it needs no model of the arm ([`Contender::model_free`]).
    pub model_free: bool,
    /// Whether it tracks well in all three environments, nominal.
    pub tracks_everywhere: bool,
    /// Environments where it does not track well (nominal).
    pub fails_in: Vec<Environment>,
    /// Perturbations under which it no longer tracks well somewhere it could (see
    /// [`Evaluation::feasible`]).
    pub fragile_under: Vec<Variant>,
}

impl serde::Serialize for Contender {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

impl serde::Serialize for Environment {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

impl serde::Serialize for Variant {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

/// Runs of [`evaluate`] per contender: environments × variants.
pub fn runs_per_contender() -> usize {
    Environment::ALL.len() * Variant::ALL.len()
}

/// Re-run every contender of `presets` in every environment under every variant, in
/// parallel; `progress` is called after each run. A run that fails is a row with its error.
///
/// # Errors
///
/// A preset naming an unknown controller, or the payload's holding torque not computable.
pub fn evaluate(presets: &Presets, progress: &(dyn Fn() + Sync)) -> Result<Evaluation, SimError> {
    let mut jobs = Vec::new();
    let mut contenders = Vec::new();
    for tuned in &presets.tuned {
        let c = Contender::from_name(&tuned.contender).ok_or_else(|| SimError::Invalid {
            key: "study presets".into(),
            reason: format!(
                "unknown controller {:?}, expected one of {}",
                tuned.contender,
                Contender::ALL.map(|c| c.name()).join(", ")
            ),
        })?;
        contenders.push(c);
        for env in Environment::ALL {
            for v in Variant::ALL {
                jobs.push((c, &tuned.controller, env, v));
            }
        }
    }
    let done: Vec<(Row, Option<Record>)> = jobs
        .par_iter()
        .map(|&(c, controller, env, v)| {
            let result = run(c, controller, &presets.budget, env, v);
            progress();
            let keep = env == Environment::Release && v == Variant::Nominal;
            let (score, rec) = match result {
                Ok((rec, s)) => (Ok(s), keep.then_some(rec)),
                Err(e) => (Err(e.to_string()), None),
            };
            let row = Row {
                contender: c,
                environment: env,
                variant: v,
                score,
            };
            (row, rec)
        })
        .collect();
    let mut rows = Vec::with_capacity(done.len());
    let mut releases = Vec::new();
    for (row, rec) in done {
        if let Some(rec) = rec {
            releases.push((row.contender, rec));
        }
        rows.push(row);
    }
    Ok(Evaluation {
        payload_holding_torque: holding_torque(Variant::Payload)?,
        contenders,
        budget: presets.budget.clone(),
        rows,
        releases,
    })
}

impl Evaluation {
    /// The row of one run. Panics for a contender that is not in [`Evaluation::contenders`].
    pub fn row(&self, c: Contender, env: Environment, v: Variant) -> &Row {
        self.rows
            .iter()
            .find(|r| r.contender == c && r.environment == env && r.variant == v)
            .expect("evaluate runs every combination")
    }

    /// Whether any controller within the budget could track in `env` under `variant`: not
    /// when merely holding the payload on the ground takes more torque than the limits allow.
    pub fn feasible(&self, env: Environment, variant: Variant) -> bool {
        variant != Variant::Payload
            || env == Environment::Orbit
            || self
                .payload_holding_torque
                .iter()
                .zip(&self.budget.torque_limit)
                .all(|(g, l)| g <= l)
    }

    fn tracks(&self, c: Contender, env: Environment, v: Variant) -> bool {
        self.row(c, env, v)
            .score
            .as_ref()
            .is_ok_and(|s| s.tracks_well())
    }

    /// The verdict on each contender, in the presets' order.
    pub fn verdicts(&self) -> Vec<Verdict> {
        self.contenders
            .iter()
            .map(|&c| {
                let fails_in: Vec<Environment> = Environment::ALL
                    .into_iter()
                    .filter(|&e| !self.tracks(c, e, Variant::Nominal))
                    .collect();
                let fragile_under = Variant::ALL[1..]
                    .iter()
                    .copied()
                    .filter(|&v| {
                        Environment::ALL
                            .iter()
                            .any(|&e| self.feasible(e, v) && !self.tracks(c, e, v))
                    })
                    .collect();
                Verdict {
                    contender: c,
                    model_free: c.model_free(),
                    tracks_everywhere: fails_in.is_empty(),
                    fails_in,
                    fragile_under,
                }
            })
            .collect()
    }
}
