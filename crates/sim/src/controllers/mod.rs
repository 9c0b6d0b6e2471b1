//! The controllers a scenario can name, as a registry: one module per controller, each with
//! its control law and state (`law.rs`, free of scenario, serde and I/O types) beside its spec
//! (`mod.rs`: the `[controller]` keys of its kind, defaults derived from the plant, validation,
//! and the build of the law).
//!
//! A spec is a [`Kind`]: a serde struct with `deny_unknown_fields` and a `KIND` name. The
//! scenario's `[controller]` table is read by its `kind` key into the registered spec of that
//! name, so a key of another kind is a parse error naming the key, and adding a controller is
//! two files and one [`register`] call — from inside this crate (the `builtin` list) or from outside
//! it. See ARCHITECTURE.md for the recipe.
//!
//! | kind | law | spec |
//! | --- | --- | --- |
//! | `pid`, `pid-gravity` | [`pid::law::Pid`] | [`pid::PidSpec`], [`pid::PidGravitySpec`] |
//! | `fuzzy-pid` | [`fuzzy_pid::law::FuzzyPid`] | [`fuzzy_pid::FuzzyPidSpec`] |
//! | `pid-adaptive-gravity` | [`adaptive::law::AdaptiveGravityPid`] | [`adaptive::AdaptiveGravitySpec`] |
//! | `adrc` | [`adrc::law::Adrc`] | [`adrc::AdrcSpec`] |
//! | `tde` | [`tde::law::Tde`] | [`tde::TdeSpec`] |
//! | `computed-torque` | [`computed_torque::law::ComputedTorque`] | [`computed_torque::ComputedTorqueSpec`] |

pub mod adaptive;
pub mod adrc;
pub mod computed_torque;
pub mod fuzzy_pid;
pub mod gravity;
pub mod pid;
mod section;
pub mod tde;

use std::any::Any;
use std::collections::BTreeMap;
use std::fmt::Debug;
use std::sync::{LazyLock, RwLock};

use serde::Serialize;
use serde::de::DeserializeOwned;

use crate::controller::DynController;
use crate::error::SimError;
use crate::plant::Robot;

pub use section::ControllerSection;

/// What a controller is built from: the arm it is designed for and the loop around it.
#[derive(Clone, Copy)]
pub struct BuildContext<'a> {
    /// The arm as designed (the nominal model: a perturbed plant is simulated, not this).
    pub plant: &'a dyn Robot,
    /// Joint angles at the start, rad: defaults that depend on the inertia are taken there.
    pub q_start: &'a [f64],
    /// Control period, s.
    pub dt: f64,
    /// Largest |τ| per joint, N·m, when the actuators saturate.
    pub torque_limit: Option<&'a [f64]>,
    /// Texts of the files the spec named ([`Kind::files`]), by the spec's key.
    pub files: &'a BTreeMap<String, String>,
}

impl BuildContext<'_> {
    /// Joints of the arm.
    pub fn joints(&self) -> usize {
        self.plant.sizes().joints
    }
}

/// A controller built from its spec: the law, and the spec with every default written out.
#[derive(Debug)]
pub struct Built<K> {
    pub controller: Box<dyn DynController>,
    pub resolved: K,
}

/// A controller's `[controller]` section: the serde struct of one `kind`.
pub trait Kind:
    Serialize + DeserializeOwned + Clone + PartialEq + Debug + Send + Sync + 'static
{
    /// The `kind` it is written under (`kind = "pid"`).
    const KIND: &'static str;
    /// One line for listings and reports.
    const DESCRIPTION: &'static str;

    /// The law for `cx`, and this spec resolved.
    fn build(&self, cx: &BuildContext) -> Result<Built<Self>, SimError>;

    /// Files the spec names, to be loaded relative to the scenario: (key, path) pairs.
    fn files(&self) -> Vec<(&'static str, &str)> {
        Vec::new()
    }

    /// Write where the file of `key` was found (an absolute path), for the resolved scenario.
    fn set_file(&mut self, _key: &str, _path: String) {}

    /// The gravity of the controller's ground model, m/s², when it has one.
    fn gravity_model_g(&self) -> Option<f64> {
        None
    }
}

/// A law of any kind and its resolved spec.
pub type BuiltAny = (Box<dyn DynController>, Box<dyn ControllerSpec>);

/// A spec of any kind: what a scenario holds ([`Kind`] made object-safe).
pub trait ControllerSpec: Debug + Send + Sync + Any {
    /// [`Kind::KIND`].
    fn kind(&self) -> &'static str;
    /// [`Kind::DESCRIPTION`].
    fn description(&self) -> &'static str;
    /// [`Kind::build`], the resolved spec boxed.
    fn build(&self, cx: &BuildContext) -> Result<BuiltAny, SimError>;
    /// [`Kind::files`].
    fn files(&self) -> Vec<(&'static str, &str)>;
    /// [`Kind::set_file`].
    fn set_file(&mut self, key: &str, path: String);
    /// [`Kind::gravity_model_g`].
    fn gravity_model_g(&self) -> Option<f64>;
    /// The keys of the section, without `kind`.
    fn to_table(&self) -> Result<toml::Table, SimError>;
    fn clone_box(&self) -> Box<dyn ControllerSpec>;
    fn eq_box(&self, other: &dyn ControllerSpec) -> bool;
    fn as_any(&self) -> &dyn Any;
    fn as_any_mut(&mut self) -> &mut dyn Any;
}

impl<K: Kind> ControllerSpec for K {
    fn kind(&self) -> &'static str {
        K::KIND
    }
    fn description(&self) -> &'static str {
        K::DESCRIPTION
    }
    fn build(&self, cx: &BuildContext) -> Result<BuiltAny, SimError> {
        let built = Kind::build(self, cx)?;
        Ok((built.controller, Box::new(built.resolved)))
    }
    fn files(&self) -> Vec<(&'static str, &str)> {
        Kind::files(self)
    }
    fn set_file(&mut self, key: &str, path: String) {
        Kind::set_file(self, key, path);
    }
    fn gravity_model_g(&self) -> Option<f64> {
        Kind::gravity_model_g(self)
    }
    fn to_table(&self) -> Result<toml::Table, SimError> {
        toml::Table::try_from(self).map_err(|e| SimError::Invalid {
            key: "controller".into(),
            reason: e.to_string(),
        })
    }
    fn clone_box(&self) -> Box<dyn ControllerSpec> {
        Box::new(self.clone())
    }
    fn eq_box(&self, other: &dyn ControllerSpec) -> bool {
        other.as_any().downcast_ref::<K>() == Some(self)
    }
    fn as_any(&self) -> &dyn Any {
        self
    }
    fn as_any_mut(&mut self) -> &mut dyn Any {
        self
    }
}

/// Reads the keys of one kind (without `kind`) into its spec; the error names the key.
type Reader = fn(toml::Table) -> Result<Box<dyn ControllerSpec>, ReadError>;

/// Why a `[controller]` section could not be read: the key (below `controller`) and what was
/// wrong.
#[derive(Debug, Clone, PartialEq)]
pub struct ReadError {
    /// Dotted path below `controller` (empty for the section itself).
    pub key: String,
    pub reason: String,
}

struct Entry {
    kind: &'static str,
    description: &'static str,
    read: Reader,
}

fn read<K: Kind>(table: toml::Table) -> Result<Box<dyn ControllerSpec>, ReadError> {
    let value = toml::Value::Table(table);
    serde_path_to_error::deserialize::<_, K>(value)
        .map(|k| Box::new(k) as Box<dyn ControllerSpec>)
        .map_err(|e| {
            let path = e.path().to_string();
            let reason = e.into_inner().message().trim().replace('\n', " ");
            let key = if path == "." { String::new() } else { path };
            ReadError { key, reason }
        })
}

fn entry<K: Kind>() -> Entry {
    Entry {
        kind: K::KIND,
        description: K::DESCRIPTION,
        read: read::<K>,
    }
}

/// The controllers shipped with spacearm, in the order listings show them.
fn builtin() -> Vec<Entry> {
    vec![
        entry::<pid::PidSpec>(),
        entry::<pid::PidGravitySpec>(),
        entry::<fuzzy_pid::FuzzyPidSpec>(),
        entry::<adaptive::AdaptiveGravitySpec>(),
        entry::<adrc::AdrcSpec>(),
        entry::<tde::TdeSpec>(),
        entry::<computed_torque::ComputedTorqueSpec>(),
    ]
}

static REGISTRY: LazyLock<RwLock<Vec<Entry>>> = LazyLock::new(|| RwLock::new(builtin()));

/// Add controller `K` to the kinds every scenario can name (`kind = K::KIND`), from any crate.
/// An error when the kind is taken.
pub fn register<K: Kind>() -> Result<(), SimError> {
    let mut entries = REGISTRY.write().unwrap_or_else(|e| e.into_inner());
    if entries.iter().any(|e| e.kind == K::KIND) {
        return Err(SimError::Invalid {
            key: "controller.kind".into(),
            reason: format!("\"{}\" is registered already", K::KIND),
        });
    }
    entries.push(entry::<K>());
    Ok(())
}

/// Every kind a scenario can name, with its one-line description.
pub fn kinds() -> Vec<(&'static str, &'static str)> {
    let entries = REGISTRY.read().unwrap_or_else(|e| e.into_inner());
    entries.iter().map(|e| (e.kind, e.description)).collect()
}

/// Read a `[controller]` table of kind `kind` (its other keys in `table`).
pub fn read_section(kind: &str, table: toml::Table) -> Result<Box<dyn ControllerSpec>, ReadError> {
    let entries = REGISTRY.read().unwrap_or_else(|e| e.into_inner());
    match entries.iter().find(|e| e.kind == kind) {
        Some(e) => (e.read)(table.clone()).map_err(|mut err| {
            // A key of another kind: say which kinds take it.
            let top = err.key.split(['.', '[']).next().unwrap_or_default();
            if let Some(value) = table
                .get(top)
                .filter(|_| err.reason.starts_with("unknown field"))
            {
                let takers = kinds_taking(&entries, top, value);
                if !takers.is_empty() {
                    err.reason = format!(
                        "{} for kind = \"{kind}\"; {} take it",
                        err.reason,
                        takers.join(", ")
                    );
                }
            }
            err
        }),
        None => Err(ReadError {
            key: "kind".into(),
            reason: format!(
                "unknown controller \"{}\", expected one of {}",
                kind.escape_debug(),
                entries
                    .iter()
                    .map(|e| format!("\"{}\"", e.kind))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        }),
    }
}

/// The kinds (written `kind = "…"`) whose section has key `key`: those that read `{key = value}`
/// without calling `key` unknown.
fn kinds_taking(entries: &[Entry], key: &str, value: &toml::Value) -> Vec<String> {
    entries
        .iter()
        .filter(|e| {
            let mut t = toml::Table::new();
            t.insert(key.to_string(), value.clone());
            !matches!((e.read)(t), Err(r) if r.key == key && r.reason.starts_with("unknown field"))
        })
        .map(|e| format!("kind = \"{}\"", e.kind))
        .collect()
}

/// The PID gains of a spec: one number or one per joint, resolved per joint with `default`
/// where not given; the key names them in errors.
pub fn per_joint(
    key: &str,
    given: Option<&crate::values::Gains>,
    default: f64,
    joints: usize,
) -> Result<Vec<f64>, SimError> {
    given
        .unwrap_or(&crate::values::Gains::All(default))
        .resolve(key, joints)
}

/// The inertia each joint feels at `q` with the others held: the diagonal of the ground
/// model's mass matrix (the arm bolted down, whatever its mount now).
pub fn nominal_inertia(plant: &dyn Robot, q: &[f64]) -> Result<Vec<f64>, SimError> {
    plant
        .on_base(spacearm_spatial::Base::Fixed { g: 0.0 })?
        .inertia_diagonal(q)
}

/// One positive value per joint, `default` per joint when not given.
pub fn per_joint_positive(
    key: &str,
    given: &Option<crate::values::Gains>,
    default: Vec<f64>,
) -> Result<Vec<f64>, SimError> {
    let v = match given {
        Some(g) => g.resolve(key, default.len())?,
        None => default,
    };
    for (j, x) in v.iter().enumerate() {
        crate::values::positive(&format!("{key}[{j}]"), *x)?;
    }
    Ok(v)
}
