//! The serialisable description of an arm (a model file, or a scenario's `[plant]` links),
//! turned into a validated [`Arm`] with errors that name the offending key.

use serde::{Deserialize, Serialize};
use spacearm_model::{Arm, BaseBody, Link, ModelError, Mount};

use crate::error::SimError;

/// One link as written in a file: `a`, `b` in m, `mass` in kg, `inertia` in kg·m².
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LinkSpec {
    pub a: f64,
    pub b: f64,
    pub mass: f64,
    pub inertia: f64,
}

/// The base body as written in a file; `b` runs from the base centroid to joint 1.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BaseSpec {
    pub mass: f64,
    pub inertia: f64,
    pub b: f64,
}

/// An arm: a base body (needed on a free-floating mount only) and at least one link.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ArmSpec {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub base: Option<BaseSpec>,
    pub links: Vec<LinkSpec>,
}

impl ArmSpec {
    /// The paper's Table 4.
    pub fn paper_table4() -> Self {
        ArmSpec::from_arm(&Arm::paper_table4())
    }

    pub fn from_arm(arm: &Arm) -> Self {
        ArmSpec {
            base: Some(BaseSpec {
                mass: arm.base.mass,
                inertia: arm.base.inertia,
                b: arm.base.b,
            }),
            links: arm
                .links
                .iter()
                .map(|l| LinkSpec {
                    a: l.a,
                    b: l.b,
                    mass: l.mass,
                    inertia: l.inertia,
                })
                .collect(),
        }
    }

    /// Validate against a mount. `prefix` is the key path of this table in its file (e.g.
    /// `plant.` in a scenario, empty in a model file), so errors read `plant.links[1].mass = -1: …`.
    pub fn to_model(&self, mount: Mount, prefix: &str) -> Result<spacearm_model::Model, SimError> {
        let base = match (self.base, mount) {
            (Some(b), _) => BaseBody {
                mass: b.mass,
                inertia: b.inertia,
                b: b.b,
            },
            (None, Mount::FreeFloating) => {
                return Err(SimError::Invalid {
                    key: format!("{prefix}base"),
                    reason: "missing; a free-floating base needs a [base] table with mass, inertia and b".into(),
                });
            }
            // Unused on a fixed mount; any valid placeholder will do.
            (None, Mount::Fixed { .. }) => BaseBody {
                mass: 1.0,
                inertia: 1.0,
                b: 0.0,
            },
        };
        let arm = Arm {
            base,
            links: self
                .links
                .iter()
                .map(|l| Link {
                    a: l.a,
                    b: l.b,
                    mass: l.mass,
                    inertia: l.inertia,
                })
                .collect(),
        };
        spacearm_model::Model::new(arm, mount).map_err(|e| model_error_key(e, prefix))
    }
}

/// Attach the key path of the offending value to a model validation error.
pub(crate) fn model_error_key(e: ModelError, prefix: &str) -> SimError {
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
