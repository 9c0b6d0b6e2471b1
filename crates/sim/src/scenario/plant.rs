//! `[plant]`: the arm and where it is.

use serde::{Deserialize, Serialize};
use spacearm_model::{Arm, Model, ModelError, Mount};

use super::values::{Gains, bad, gravity};
use crate::error::SimError;

/// `plant.base`: on the ground or in orbit. A scenario keyword: the domain's [`Mount`] also
/// carries g, which the file gives as its own key.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BaseKind {
    Fixed,
    Free,
}

spacearm_model::keyword_serde!(BaseKind {
    Fixed = "fixed",
    Free = "free"
});

/// `[plant]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlantSpec {
    /// `fixed` (ground, gravity) or `free` (orbit, free-floating base).
    pub base: BaseKind,
    /// Gravity along −y, m/s² (fixed base only; default 9.8).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub g: Option<f64>,
    /// A named arm (`table4`, the default), or give `[plant.arm]` instead.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub preset: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub arm: Option<Arm>,
    /// Actuator limit |τ| ≤ limit, N·m: one number or one per joint; absent, unlimited (the
    /// paper gives none).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub torque_limit: Option<Gains>,
}

/// A built `[plant]`.
#[derive(Debug, Clone)]
pub struct Plant {
    pub model: Model,
    /// Actuator limits per joint, N·m.
    pub torque_limit: Option<Vec<f64>>,
}

impl PlantSpec {
    /// The model and actuator limits, and this section with every default filled in (the arm
    /// written out, g given on the ground).
    pub fn build(&self) -> Result<(Plant, PlantSpec), SimError> {
        let mut resolved = self.clone();
        let mount = match (self.base, self.g) {
            (BaseKind::Fixed, g) => {
                let g = gravity("plant.g", g.unwrap_or(9.8))?;
                resolved.g = Some(g);
                Mount::Fixed { g }
            }
            (BaseKind::Free, Some(g)) => {
                return Err(bad(
                    "plant.g",
                    format!("got {g:?}, but a free-floating base has no gravity; remove plant.g"),
                ));
            }
            (BaseKind::Free, None) => Mount::FreeFloating,
        };
        let arm = match (&self.preset, &self.arm) {
            (Some(_), Some(_)) => {
                return Err(bad(
                    "plant.arm",
                    "given together with plant.preset; use one",
                ));
            }
            (Some(p), None) if p == "table4" => Arm::paper_table4(),
            (Some(p), None) => {
                return Err(bad(
                    "plant.preset",
                    format!("\"{p}\" is unknown, expected \"table4\""),
                ));
            }
            (None, Some(a)) => a.clone(),
            (None, None) => Arm::paper_table4(),
        };
        let model = arm_model(&arm, mount, "plant.arm.")?;
        resolved.preset = None;
        resolved.arm = Some(arm);
        let n = model.n_joints();
        let torque_limit = match &self.torque_limit {
            None => None,
            Some(g) => {
                let v = g.resolve("plant.torque_limit", n)?;
                if let Some(x) = v.iter().find(|x| **x <= 0.0) {
                    return Err(bad(
                        "plant.torque_limit",
                        format!("got {x:?}, expected a positive limit in N·m"),
                    ));
                }
                Some(v)
            }
        };
        Ok((
            Plant {
                model,
                torque_limit,
            },
            resolved,
        ))
    }
}

/// Validate an arm on a mount. `prefix` is the key path of the arm's table in its file
/// (`plant.arm.` in a scenario, empty in a model file), so that errors read
/// `plant.arm.links[1].mass: got -1.0, expected …`.
pub fn arm_model(arm: &Arm, mount: Mount, prefix: &str) -> Result<Model, SimError> {
    Model::new(arm.clone(), mount).map_err(|e| model_error_key(e, prefix))
}

/// Attach the key path of the offending value to a model validation error.
fn model_error_key(e: ModelError, prefix: &str) -> SimError {
    let (key, reason) = match &e {
        ModelError::InvalidLink {
            index,
            field,
            value,
            expected,
        } => (
            format!("{prefix}links[{index}].{field}"),
            format!("got {value:?}, expected {expected}"),
        ),
        ModelError::InvalidBase {
            field,
            value,
            expected,
        } => (
            format!("{prefix}base.{field}"),
            format!("got {value:?}, expected {expected}"),
        ),
        ModelError::MissingBase => (
            format!("{prefix}base"),
            "missing; a free-floating base needs a [base] table with mass, inertia and b".into(),
        ),
        ModelError::NoLinks => (
            format!("{prefix}links"),
            "empty, expected at least one [[links]] entry".to_string(),
        ),
        ModelError::InvalidGravity { value } => (
            format!("{prefix}g"),
            format!(
                "got {value:?}, expected 0 <= g <= {} m/s² (along -y)",
                spacearm_model::MAX_GRAVITY
            ),
        ),
        other => (prefix.trim_end_matches('.').to_string(), other.to_string()),
    };
    SimError::Invalid { key, reason }
}
