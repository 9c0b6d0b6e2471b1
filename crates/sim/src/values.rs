//! Checks shared by the sections of a scenario: each names the key it judges.

use serde::de::{self, Deserializer, SeqAccess, Visitor};
use serde::{Deserialize, Serialize};
use spacearm_planar::MAX_GRAVITY;

use crate::error::SimError;

/// [`SimError::Invalid`] at `key` for `reason`.
pub fn bad(key: impl Into<String>, reason: impl Into<String>) -> SimError {
    SimError::Invalid {
        key: key.into(),
        reason: reason.into(),
    }
}

/// `v` if finite, else an error at `key`.
pub fn finite(key: &str, v: f64) -> Result<f64, SimError> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(bad(key, format!("got {v:?}, expected a finite number")))
    }
}

/// `v` if finite and > 0, else an error at `key`.
pub fn positive(key: &str, v: f64) -> Result<f64, SimError> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(bad(key, format!("got {v:?}, expected a positive number")))
    }
}

/// A finite value ≥ 0.
pub fn non_negative(key: &str, v: f64) -> Result<f64, SimError> {
    if v.is_finite() && v >= 0.0 {
        Ok(v)
    } else {
        Err(bad(key, format!("got {v:?}, expected a finite value >= 0")))
    }
}

/// Gravity in [0, [`MAX_GRAVITY`]] m/s².
pub fn gravity(key: &str, g: f64) -> Result<f64, SimError> {
    if (0.0..=MAX_GRAVITY).contains(&g) {
        Ok(g)
    } else {
        Err(bad(
            key,
            format!("got {g:?}, expected 0 <= g <= {MAX_GRAVITY} m/s² (along -y)"),
        ))
    }
}

/// A finite value with |v| ≤ `max` (in `unit`).
pub fn bounded(key: &str, v: f64, max: f64, unit: &str) -> Result<f64, SimError> {
    if v.abs() <= max {
        Ok(v)
    } else {
        Err(bad(
            key,
            format!("got {v:?}, expected a value within ±{max} {unit}"),
        ))
    }
}

/// One gain for every joint, or one per joint.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum Gains {
    /// One value for every joint.
    All(f64),
    /// One value per joint, joint 1 first.
    PerJoint(Vec<f64>),
}

impl<'de> Deserialize<'de> for Gains {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = Gains;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a number, or a list with one number per joint")
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<Gains, E> {
                Ok(Gains::All(v))
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<Gains, E> {
                Ok(Gains::All(v as f64))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<Gains, E> {
                Ok(Gains::All(v as f64))
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Gains, A::Error> {
                let mut v = Vec::new();
                while let Some(x) = seq.next_element::<f64>()? {
                    v.push(x);
                }
                Ok(Gains::PerJoint(v))
            }
        }
        d.deserialize_any(V)
    }
}

impl Gains {
    /// One finite value per joint.
    pub fn resolve(&self, key: &str, joints: usize) -> Result<Vec<f64>, SimError> {
        let v = match self {
            Gains::All(g) => vec![*g; joints],
            Gains::PerJoint(v) if v.len() == joints => v.clone(),
            Gains::PerJoint(v) => {
                return Err(bad(
                    key,
                    format!(
                        "{} values, expected one number or {joints} (one per joint)",
                        v.len()
                    ),
                ));
            }
        };
        if let Some(x) = v.iter().find(|x| !x.is_finite()) {
            return Err(bad(key, format!("got {x:?}, expected finite gains")));
        }
        Ok(v)
    }
}
