//! Results of `spacearm dynamics` checked finite as they are added to its JSON object, group
//! by group, so that an overflow names the input that caused it (planar arms and URDF trees).

use anyhow::{anyhow, bail};
use serde_json::{Map, Value};

/// Whether a JSON value holds a number that was not finite (serde_json writes those as null).
fn has_null(v: &Value) -> bool {
    match v {
        Value::Null => true,
        Value::Array(a) => a.iter().any(has_null),
        Value::Object(o) => o.values().any(has_null),
        _ => false,
    }
}

/// One JSON key, what it is (for errors), its value.
pub(crate) type Field = (&'static str, &'static str, Value);

/// Results that the input named by `input` is the last to feed: added to `out` when all are
/// finite, else an error naming that input and the first result that overflowed.
pub(crate) fn add_checked<E: std::fmt::Display>(
    out: &mut Map<String, Value>,
    input: &str,
    expected: &str,
    fields: Result<Vec<Field>, E>,
) -> anyhow::Result<()> {
    let fields = fields.map_err(|e| anyhow!("{input}: {e}"))?;
    if let Some((_, what, _)) = fields.iter().find(|(_, _, v)| has_null(v)) {
        bail!("{input}: overflow in {what} (not finite); expected {expected}");
    }
    out.extend(fields.into_iter().map(|(k, _, v)| (k.to_string(), v)));
    Ok(())
}
