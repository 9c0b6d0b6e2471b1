//! `[plant]`: the arm and where it is.

use serde::{Deserialize, Serialize};
use spacearm_planar::{Arm, Model, ModelError, Mount};

use spacearm_sim::error::SimError;
use spacearm_sim::values::{Gains, bad, gravity};

/// `plant.base`: on the ground or in orbit. A scenario keyword: the domain's [`Mount`] also
/// carries g, which the file gives as its own key.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BaseKind {
    /// `"fixed"`: bolted to the ground under gravity.
    Fixed,
    /// `"free"`: a free-floating (planar) or free-flying (URDF) base in orbit, no gravity.
    Free,
}

spacearm_planar::keyword_serde!(BaseKind {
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
    /// `[plant.arm]`: the planar arm's base body and links written out (SI units, see
    /// [`Arm`]); the resolved scenario always holds it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub arm: Option<Arm>,
    /// Actuator limit |τ| ≤ limit, N·m: one number or one per joint; absent, unlimited (the
    /// paper gives none).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub torque_limit: Option<Gains>,
    /// The arm as it really is, when it differs from the arm above, which the controller was
    /// designed for (its models and defaults use the arm above).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub perturbation: Option<Perturbation>,
    /// A URDF file (relative to the scenario) instead of the planar arm: a spatial tree on the
    /// ground (`base = "fixed"`, gravity along −z) or on a free-flying spacecraft.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub model: Option<String>,
    /// The URDF link tracked as the end effector (default: the last link of the longest chain).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub frame: Option<String>,
}

/// `[plant.perturbation]`: how the simulated arm differs from the nominal one.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Perturbation {
    /// Every link's (and the base's) mass times this.
    pub mass_scale: f64,
    /// Every link's (and the base's) centroidal inertia times this: one number for every body,
    /// or one per body (see [`BodyScales`]).
    pub inertia_scale: BodyScales,
    /// A point mass at the end effector (the tip of the last link), kg.
    pub payload_mass: f64,
}

impl Default for Perturbation {
    fn default() -> Self {
        Perturbation {
            mass_scale: 1.0,
            inertia_scale: BodyScales::All(1.0),
            payload_mass: 0.0,
        }
    }
}

impl Perturbation {
    /// The arm as perturbed: masses and inertias scaled, then the payload merged into the last
    /// link (its centroid moves towards the tip, its inertia gains the parallel-axis terms).
    pub fn apply(&self, arm: &Arm) -> Result<Arm, SimError> {
        let key = |k: &str| format!("plant.perturbation.{k}");
        spacearm_sim::values::positive(&key("mass_scale"), self.mass_scale)?;
        let bodies = arm.links.len() + usize::from(arm.base.is_some());
        let inertia = self.inertia_scale.resolve(
            &key("inertia_scale"),
            bodies,
            "link, then the base if free",
        )?;
        spacearm_sim::values::non_negative(&key("payload_mass"), self.payload_mass)?;
        let mut arm = arm.clone();
        for (l, k) in arm.links.iter_mut().zip(&inertia) {
            l.mass *= self.mass_scale;
            l.inertia *= k;
        }
        if let Some(b) = arm.base.as_mut() {
            b.mass *= self.mass_scale;
            b.inertia *= inertia[bodies - 1];
        }
        if let Some(last) = arm.links.last_mut().filter(|_| self.payload_mass > 0.0) {
            let (m, mp, l) = (last.mass, self.payload_mass, last.length());
            let a = (m * last.a + mp * l) / (m + mp);
            last.inertia += m * (a - last.a).powi(2) + mp * (l - a).powi(2);
            last.mass = m + mp;
            (last.a, last.b) = (a, l - a);
        }
        Ok(arm)
    }
}

/// `plant.perturbation.inertia_scale`: one factor for every body, or one per body in a fixed
/// order (the planar arm: its links from the base outwards, then the base when it floats; a
/// URDF tree: its `<link>`s in the file's order, the root included).
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum BodyScales {
    /// One factor for every body.
    All(f64),
    /// One factor per body, in the order above.
    PerBody(Vec<f64>),
}

impl<'de> Deserialize<'de> for BodyScales {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        match Gains::deserialize(d)? {
            Gains::All(k) => Ok(BodyScales::All(k)),
            Gains::PerJoint(v) => Ok(BodyScales::PerBody(v)),
        }
    }
}

impl BodyScales {
    /// One positive finite factor per body (`bodies` of them, ordered as `order` says).
    pub(crate) fn resolve(
        &self,
        key: &str,
        bodies: usize,
        order: &str,
    ) -> Result<Vec<f64>, SimError> {
        let v = match self {
            BodyScales::All(k) => vec![*k; bodies],
            BodyScales::PerBody(v) if v.len() == bodies => v.clone(),
            BodyScales::PerBody(v) => {
                return Err(bad(
                    key,
                    format!(
                        "{} values, expected one number or {bodies} (one per {order})",
                        v.len()
                    ),
                ));
            }
        };
        for k in &v {
            spacearm_sim::values::positive(key, *k)?;
        }
        Ok(v)
    }
}

/// A built `[plant]`.
#[derive(Debug, Clone)]
pub struct Plant {
    /// The arm the controller was designed for.
    pub model: Model,
    /// The arm that is simulated: `model`, or its perturbation.
    pub simulated: Model,
    /// Actuator limits per joint, N·m.
    pub torque_limit: Option<Vec<f64>>,
}

impl PlantSpec {
    /// The model and actuator limits, and this section with every default filled in (the arm
    /// written out, g given on the ground).
    pub fn build(&self) -> Result<(Plant, PlantSpec), SimError> {
        if self.frame.is_some() {
            return Err(bad(
                "plant.frame",
                "applies to a URDF arm (plant.model) only; the planar arm's end effector is its tip",
            ));
        }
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
        let torque_limit = torque_limits(self.torque_limit.as_ref(), n)?;
        let simulated = match &self.perturbation {
            None => model.clone(),
            Some(p) => {
                let true_arm = p.apply(resolved.arm.as_ref().expect("resolved above"))?;
                arm_model(&true_arm, mount, "plant.perturbation: the perturbed arm's ")?
            }
        };
        Ok((
            Plant {
                model,
                simulated,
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
                spacearm_planar::MAX_GRAVITY
            ),
        ),
        other => (prefix.trim_end_matches('.').to_string(), other.to_string()),
    };
    SimError::Invalid { key, reason }
}

/// `plant.torque_limit` for `n` joints: one positive limit per joint, N·m, or none.
pub(crate) fn torque_limits(given: Option<&Gains>, n: usize) -> Result<Option<Vec<f64>>, SimError> {
    let Some(g) = given else {
        return Ok(None);
    };
    let v = g.resolve("plant.torque_limit", n)?;
    if let Some(x) = v.iter().find(|x| **x <= 0.0) {
        return Err(bad(
            "plant.torque_limit",
            format!("got {x:?}, expected a positive limit in N·m"),
        ));
    }
    Ok(Some(v))
}
