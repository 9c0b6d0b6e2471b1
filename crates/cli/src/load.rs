//! Reading input files with errors that say where: `FILE:LINE:COL: key …: what was expected`.

use std::path::Path;

use anyhow::{Context, anyhow};
use serde::de::DeserializeOwned;

/// Read a whole text file, naming it in the error.
pub fn read_text(path: &Path) -> anyhow::Result<String> {
    std::fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))
}

/// 1-based line and column of a byte offset.
pub fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let offset = offset.min(text.len());
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let col = before.rfind('\n').map_or(offset, |nl| offset - nl - 1) + 1;
    (line, col)
}

/// Deserialize TOML, reporting the file, line, column and key path of the first problem.
pub fn parse_toml<T: DeserializeOwned>(path: &Path, text: &str) -> anyhow::Result<T> {
    let place = |span: Option<std::ops::Range<usize>>| match span {
        Some(s) => {
            let (l, c) = line_col(text, s.start);
            format!("{}:{l}:{c}", path.display())
        }
        None => path.display().to_string(),
    };
    let de = toml::Deserializer::parse(text)
        .map_err(|e| anyhow!("{}: {}", place(e.span()), e.message().trim()))?;
    serde_path_to_error::deserialize(de).map_err(|e| {
        let key = e.path().to_string();
        let inner = e.into_inner();
        let key = if key == "." || key.is_empty() {
            String::new()
        } else {
            format!("key {key}: ")
        };
        anyhow!(
            "{}: {key}{}",
            place(inner.span()),
            inner.message().trim().replace('\n', " ")
        )
    })
}

/// Byte span, in `text`, of the value at `key` (a path such as `trajectory.center[1]` or
/// `plant.arm.links[0].m`), or of the nearest table or array above it that the text holds.
pub fn key_span(text: &str, key: &str) -> Option<std::ops::Range<usize>> {
    use toml::de::{DeTable, DeValue};
    let root = DeTable::parse(text).ok()?;
    let mut span = None;
    let mut value: Option<&DeValue<'_>>;
    let mut table = Some(root.get_ref());
    for segment in key.split('.') {
        let (name, indices) = match segment.find('[') {
            Some(i) => (&segment[..i], &segment[i..]),
            None => (segment, ""),
        };
        let Some((_, v)) = table?.iter().find(|(k, _)| k.get_ref().as_ref() == name) else {
            break;
        };
        span = Some(v.span());
        value = Some(v.get_ref());
        for index in indices
            .split(['[', ']'])
            .filter(|s| !s.is_empty())
            .map(str::parse::<usize>)
        {
            let Some(DeValue::Array(items)) = value else {
                return span;
            };
            let Some(item) = index.ok().and_then(|i| items.get(i)) else {
                return span;
            };
            span = Some(item.span());
            value = Some(item.get_ref());
        }
        table = match value {
            Some(DeValue::Table(t)) => Some(t),
            _ => None,
        };
    }
    span
}

/// Put the file, line and column of a scenario key in front of a validation error
/// (`bad.toml:7:6: key simulation.dt: got -0.01, expected a positive number`).
pub fn locate(path: &Path, text: &str, err: anyhow::Error) -> anyhow::Error {
    match err.root_cause().downcast_ref::<spacearm_sim::SimError>() {
        Some(spacearm_sim::SimError::Invalid { key, reason }) => match key_span(text, key) {
            Some(span) => {
                let (l, c) = line_col(text, span.start);
                anyhow!("{}:{l}:{c}: key {key}: {reason}", path.display())
            }
            None => err,
        },
        _ => err,
    }
}

/// A clap value parser for finite numbers: NaN and infinities are bad input, not values.
pub fn finite_f64(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        Ok(_) => Err(format!("expected a finite number, got {s}")),
        Err(_) => Err(format!("expected a number, got {s:?}")),
    }
}

/// A value given on the command line: a TOML value (`1.5`, `[60.0, 20.0]`, `"x"`), or else a
/// bare word taken as a string (`as-printed`).
pub fn toml_value(text: &str) -> toml::Value {
    toml::from_str::<toml::Table>(&format!("v = {text}"))
        .ok()
        .and_then(|mut t| t.remove("v"))
        .unwrap_or_else(|| toml::Value::String(text.to_string()))
}

/// Set `key` (dotted, e.g. `controller.fuzzy.k2`) in a scenario table, creating intermediate
/// tables; the scenario's own validation then judges the value.
pub fn set_key(table: &mut toml::Table, key: &str, value: toml::Value) -> anyhow::Result<()> {
    let mut parts: Vec<&str> = key.split('.').map(str::trim).collect();
    let last = parts.pop().expect("a key has at least one part");
    let mut t = table;
    for (i, p) in parts.iter().enumerate() {
        let entry = t
            .entry(p.to_string())
            .or_insert_with(|| toml::Value::Table(toml::Table::new()));
        t = entry
            .as_table_mut()
            .with_context(|| format!("{} is not a table in the scenario", parts[..=i].join(".")))?;
    }
    t.insert(last.to_string(), value);
    Ok(())
}

/// The value at dotted `key` of a table, if every part exists.
pub fn get_key<'a>(table: &'a toml::Table, key: &str) -> Option<&'a toml::Value> {
    let mut parts = key.split('.').map(str::trim);
    let mut v = table.get(parts.next()?)?;
    for p in parts {
        v = v.as_table()?.get(p)?;
    }
    Some(v)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn set_creates_tables_and_refuses_to_descend_into_values() {
        let mut t: toml::Table = toml::from_str("[plant]\nbase = \"fixed\"\n").unwrap();
        set_key(&mut t, "controller.fuzzy.k2", toml::Value::Float(10.0)).unwrap();
        assert_eq!(t["controller"]["fuzzy"]["k2"].as_float(), Some(10.0));
        assert!(set_key(&mut t, "plant.base.x", toml::Value::Integer(1)).is_err());
    }

    #[test]
    fn spans_point_at_the_key_inside_tables_and_arrays() {
        let text = "name = \"x\"\n[trajectory]\nkind = \"circle\"\ncenter = [0.8, 0.1]\n\n[[plant.arm.links]]\nm = 4.0\n[[plant.arm.links]]\nm = 3.0\n";
        let at = |key: &str| key_span(text, key).map(|s| line_col(text, s.start));
        assert_eq!(at("name"), Some((1, 8)));
        assert_eq!(at("trajectory.center[1]"), Some((4, 16)));
        assert_eq!(at("plant.arm.links[1].m"), Some((9, 5)));
        // A key the file does not hold: the nearest table that does.
        assert_eq!(at("trajectory.radius").map(|p| p.0), Some(2));
        assert_eq!(at("simulation.dt"), None);
    }

    #[test]
    fn get_finds_what_set_wrote() {
        let mut t = toml::Table::new();
        set_key(&mut t, "controller.fuzzy.k2", toml::Value::Float(10.0)).unwrap();
        assert_eq!(
            get_key(&t, "controller.fuzzy.k2"),
            Some(&toml::Value::Float(10.0))
        );
        assert_eq!(get_key(&t, "controller.fuzzy.k3"), None);
        assert_eq!(get_key(&t, "controller.fuzzy.k2.x"), None);
    }
}
