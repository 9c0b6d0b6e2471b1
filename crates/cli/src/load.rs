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

/// A clap value parser for finite numbers: NaN and infinities are bad input, not values.
pub fn finite_f64(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        Ok(_) => Err(format!("expected a finite number, got {s}")),
        Err(_) => Err(format!("expected a number, got {s:?}")),
    }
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
