//! `[controller]` as a scenario holds it: the spec of whichever registered kind its `kind` key
//! names, read and written with serde like any other section.

use serde::de::Error as _;
use serde::ser::Error as _;
use serde::ser::SerializeMap;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

use super::{ControllerSpec, Kind, ReadError, read_section};

/// The `[controller]` section: a spec of any registered [`Kind`].
#[derive(Debug)]
pub struct ControllerSection(pub Box<dyn ControllerSpec>);

impl ControllerSection {
    /// The section of spec `k`.
    pub fn new<K: Kind>(k: K) -> Self {
        ControllerSection(Box::new(k))
    }

    /// The `kind` written.
    pub fn kind(&self) -> &'static str {
        self.0.kind()
    }

    /// The spec, if it is of kind `K`.
    pub fn get<K: Kind>(&self) -> Option<&K> {
        self.0.as_any().downcast_ref()
    }

    /// The spec, if it is of kind `K`, to change.
    pub fn get_mut<K: Kind>(&mut self) -> Option<&mut K> {
        self.0.as_any_mut().downcast_mut()
    }

    /// The spec as a trait object.
    pub fn spec(&self) -> &dyn ControllerSpec {
        self.0.as_ref()
    }

    /// The spec as a trait object, to change.
    pub fn spec_mut(&mut self) -> &mut dyn ControllerSpec {
        self.0.as_mut()
    }
}

impl Clone for ControllerSection {
    fn clone(&self) -> Self {
        ControllerSection(self.0.clone_box())
    }
}

impl PartialEq for ControllerSection {
    fn eq(&self, other: &Self) -> bool {
        self.0.eq_box(other.0.as_ref())
    }
}

/// `kind` first, then the spec's own keys in its order (a table keeps the order of its keys).
impl Serialize for ControllerSection {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let table = self.0.to_table().map_err(S::Error::custom)?;
        let mut map = s.serialize_map(Some(table.len() + 1))?;
        map.serialize_entry("kind", self.kind())?;
        for (k, v) in &table {
            map.serialize_entry(k, v)?;
        }
        map.end()
    }
}

/// An error inside the section names its key below `controller` in a form the TOML loader
/// places on the key's line: `key controller.fuzzy.k2: …`.
pub fn keyed_message(e: &ReadError) -> String {
    if e.key.is_empty() {
        e.reason.clone()
    } else {
        format!("key controller.{}: {}", e.key, e.reason)
    }
}

impl<'de> Deserialize<'de> for ControllerSection {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let mut table = toml::Table::deserialize(d)?;
        let kind = match table.remove("kind") {
            Some(toml::Value::String(k)) => k,
            Some(other) => {
                return Err(D::Error::custom(format!(
                    "key controller.kind: got {other}, expected the name of a controller"
                )));
            }
            None => return Err(D::Error::missing_field("kind")),
        };
        read_section(&kind, table)
            .map(ControllerSection)
            .map_err(|e| D::Error::custom(keyed_message(&e)))
    }
}
