//! Scenarios from TOML text and the files they name, with errors that say where:
//! `FILE:LINE:COL: key …: what was expected`. The one module of the library that reads files,
//! and only through a [`Files`] source, so a caller can serve them from memory (the Python
//! package ships a scenario's files to remote workers this way). The CLI and the Python package
//! share everything here, so both report the same messages.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use anyhow::{Context, anyhow, bail};
use serde::de::DeserializeOwned;

use crate::{Case, Resources, Scenario, TrajectorySpec, check_name};
use spacearm_sim::Record;
use spacearm_sim::SimError;
use spacearm_sim::trajectory::Samples;

/// Where the files a scenario names come from.
pub trait Files: Send + Sync {
    /// The whole text of `path`, refused when larger than `limit`; the error names the file.
    fn read(&self, path: &Path, limit: ReadLimit) -> anyhow::Result<String>;
}

/// The file system.
#[derive(Debug, Clone, Copy, Default)]
pub struct Disk;

impl Files for Disk {
    fn read(&self, path: &Path, limit: ReadLimit) -> anyhow::Result<String> {
        read_text(path, limit)
    }
}

/// The most bytes read for one kind of input file, and what that kind is called (in the
/// error refusing one). Each bound is far above any real file of its kind and far below what
/// would exhaust the memory of the machine reading it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ReadLimit {
    /// The most bytes accepted.
    pub max_bytes: usize,
    /// The kind of file, as the refusal names it (`"a TOML file"`).
    pub what: &'static str,
}

impl ReadLimit {
    /// A scenario or a planar arm (TOML): the shipped ones are under 3 KB, and the TOML parser
    /// holds about 7 bytes per byte of text, so 4 MiB stays under 30 MB.
    pub const TOML: ReadLimit = ReadLimit {
        max_bytes: 4 << 20,
        what: "a TOML file",
    };
    /// A URDF: the spatial crate's own bound, beyond which its parser refuses the text.
    pub const URDF: ReadLimit = ReadLimit {
        max_bytes: spacearm_spatial::limits::MAX_BYTES,
        what: "a URDF",
    };
    /// A fuzzy system (.fis, .fll, .fcl): the shipped ones are under 6 KB; 32 MiB holds the
    /// 2^20 rules the FLL and FCL readers accept at 32 bytes a rule.
    pub const FUZZY_SYSTEM: ReadLimit = ReadLimit {
        max_bytes: 32 << 20,
        what: "a fuzzy system",
    };
    /// A CSV path or joint waypoints: 64 MiB holds a million rows (the most samples a run
    /// takes) of three numbers at full precision.
    pub const TABLE: ReadLimit = ReadLimit {
        max_bytes: 64 << 20,
        what: "a CSV table",
    };

    /// An error unless `bytes` fit; `name` names the input.
    pub fn check(&self, name: &str, bytes: u64) -> anyhow::Result<()> {
        if bytes > self.max_bytes as u64 {
            bail!(
                "{name}: {bytes} bytes, more than the {} accepted for {}",
                self.max_bytes,
                self.what
            );
        }
        Ok(())
    }
}

/// The text of the file at `path`, naming it in errors. Its size is checked before anything is
/// read, and no more than `limit` allows plus one byte is ever read (the file may grow, or be a
/// pipe, whose size is not known): what does not fit is refused, as are devices (`/dev/zero`)
/// and directories. Every file the CLI and the Python package read comes through here.
pub fn read_text(path: &Path, limit: ReadLimit) -> anyhow::Result<String> {
    let name = path.display().to_string();
    let cannot = || format!("cannot read {name}");
    // Looked at before opening: opening a device may already do something.
    check_kind(&name, &std::fs::metadata(path).with_context(cannot)?)?;
    let file = std::fs::File::open(path).with_context(cannot)?;
    let meta = file.metadata().with_context(cannot)?;
    check_kind(&name, &meta)?;
    limit.check(&name, meta.len())?;
    // Room for what the file holds now (a pipe says 0), and the byte that tells it grew.
    read_bounded(file, &name, limit, meta.len() as usize + 1)
}

/// Regular files and pipes are read; anything else is refused.
fn check_kind(name: &str, meta: &std::fs::Metadata) -> anyhow::Result<()> {
    let kind = meta.file_type();
    #[cfg(unix)]
    let pipe = {
        use std::os::unix::fs::FileTypeExt;
        kind.is_fifo() || kind.is_socket()
    };
    #[cfg(not(unix))]
    let pipe = false;
    if kind.is_dir() {
        bail!("{name}: a directory, expected a file");
    }
    if !(kind.is_file() || pipe) {
        bail!("{name}: not a regular file or a pipe (a device?), expected a file");
    }
    Ok(())
}

/// The text of `source` (standard input, a pipe, an opened file), `name` naming it: at most
/// `limit` bytes are accepted, and one byte more is all that is read to find out.
pub fn read_at_most(
    source: impl std::io::Read,
    name: &str,
    limit: ReadLimit,
) -> anyhow::Result<String> {
    read_bounded(source, name, limit, 0)
}

/// [`read_at_most`] into a buffer made with room for `capacity` bytes.
fn read_bounded(
    source: impl std::io::Read,
    name: &str,
    limit: ReadLimit,
    capacity: usize,
) -> anyhow::Result<String> {
    use std::io::Read;
    let mut bytes = Vec::with_capacity(capacity);
    source
        .take(limit.max_bytes as u64 + 1)
        .read_to_end(&mut bytes)
        .with_context(|| format!("cannot read {name}"))?;
    if bytes.len() > limit.max_bytes {
        bail!(
            "{name}: more than the {} bytes accepted for {}",
            limit.max_bytes,
            limit.what
        );
    }
    String::from_utf8(bytes).map_err(|e| {
        let valid = &e.as_bytes()[..e.utf8_error().valid_up_to()];
        // The bytes before the first bad one are text.
        let before = std::str::from_utf8(valid).unwrap_or_default();
        let (line, col) = line_col(before, before.len());
        anyhow!("{name}:{line}:{col}: not UTF-8 text")
    })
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
    // Text from anywhere (a file, a Python string or dict) is bounded before it is parsed.
    ReadLimit::TOML.check(&path.display().to_string(), text.len() as u64)?;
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
        let message = inner.message().trim().replace('\n', " ");
        // A section read by its own rules (`[controller]` by its kind) names the key inside
        // it: placed at that key's line.
        if let Some((nested, reason)) = message
            .strip_prefix("key ")
            .and_then(|m| m.split_once(": "))
            .filter(|(nested, _)| nested.starts_with(&format!("{key}.")))
        {
            let span = key_span(text, nested).or(inner.span());
            return anyhow!("{}: key {nested}: {reason}", place(span));
        }
        let top = key == "." || key.is_empty();
        let key = if top {
            String::new()
        } else {
            format!("key {key}: ")
        };
        // A top-level key missing (as in a file cut short) is at no one line of the text, whose
        // whole span the error carries: its first line would mislead.
        let span = inner.span().filter(|s| !(top && s.start == 0));
        anyhow!("{}: {key}{message}", place(span))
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
    match err.root_cause().downcast_ref::<SimError>() {
        Some(SimError::Invalid { key, reason }) => match key_span(text, key) {
            Some(span) => {
                let (l, c) = line_col(text, span.start);
                anyhow!("{}:{l}:{c}: key {key}: {reason}", path.display())
            }
            None => err,
        },
        _ => err,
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

/// A TOML value as a user would type it: strings bare (`as-printed`), others as TOML.
pub fn show_value(v: &toml::Value) -> String {
    match v {
        toml::Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

/// Most array indices one key part may carry (`a[0][1]` has two).
const MAX_INDICES: usize = 4;

/// One part of a dotted key: its name and the array indices after it (`kp[2]` is `kp` and
/// `[2]`, 0-based as in the error messages' key paths).
fn key_part(part: &str) -> anyhow::Result<(&str, Vec<usize>)> {
    let (name, mut rest) = part.split_at(part.find('[').unwrap_or(part.len()));
    let mut indices = Vec::new();
    while !rest.is_empty() {
        let close = rest
            .find(']')
            .filter(|_| rest.starts_with('[') && indices.len() < MAX_INDICES)
            .with_context(|| {
                format!("{part}: expected NAME or NAME[INDEX] (at most {MAX_INDICES} indices)")
            })?;
        let i = rest[1..close]
            .trim()
            .parse::<usize>()
            .with_context(|| format!("{part}: an index is a whole number from 0"))?;
        indices.push(i);
        rest = &rest[close + 1..];
    }
    let name = name.trim_end();
    if name.is_empty() {
        bail!("{part}: a key part needs a name");
    }
    Ok((name, indices))
}

/// `key` written the one way [`set_key`] reads it: parts trimmed, indices as `[i]` (` plant. g`
/// is `plant.g`, `kp [ 1 ]` is `kp[1]`). Two spellings of one key have one normal form, which is
/// how a sweep tells that a key is given twice.
pub fn normal_key(key: &str) -> anyhow::Result<String> {
    let mut parts = Vec::new();
    for p in key.split('.').map(str::trim) {
        if p.is_empty() {
            bail!("expected a dotted path such as controller.kp (a part is empty)");
        }
        let (name, indices) = key_part(p)?;
        let indices: String = indices.iter().map(|i| format!("[{i}]")).collect();
        parts.push(format!("{name}{indices}"));
    }
    Ok(parts.join("."))
}

/// Entry `indices` of `v`, an array (of arrays); `key` names it in errors.
fn index_mut<'a>(
    mut v: &'a mut toml::Value,
    indices: &[usize],
    key: &str,
) -> anyhow::Result<&'a mut toml::Value> {
    for &i in indices {
        v = match v {
            toml::Value::Array(a) => {
                let n = a.len();
                a.get_mut(i).with_context(|| {
                    format!("{key}: index {i} is past the end (the scenario's list has {n} entries, 0 to {})", n.saturating_sub(1))
                })?
            }
            other => bail!(
                "{key}: the scenario writes {} here, not a list; write it per joint ([…]) to set one entry",
                show_value(other)
            ),
        };
    }
    Ok(v)
}

/// Set `key` (dotted, e.g. `controller.fuzzy.k2`, or one entry of a list the scenario writes:
/// `controller.kp[1]`, 0-based) in a scenario table, creating intermediate tables; the
/// scenario's own validation then judges the value.
pub fn set_key(table: &mut toml::Table, key: &str, value: toml::Value) -> anyhow::Result<()> {
    let mut parts = Vec::new();
    for p in key.split('.').map(str::trim) {
        parts.push(key_part(p)?);
    }
    let (last, last_indices) = parts.pop().expect("a key has at least one part");
    let mut t = table;
    for (i, (p, indices)) in parts.iter().enumerate() {
        let shown = || key.split('.').take(i + 1).collect::<Vec<_>>().join(".");
        let entry = if indices.is_empty() {
            t.entry(p.to_string())
                .or_insert_with(|| toml::Value::Table(toml::Table::new()))
        } else {
            let v = t.get_mut(*p).with_context(|| {
                format!(
                    "{}: the scenario does not write {p}; write the list out to set one entry",
                    shown()
                )
            })?;
            index_mut(v, indices, &shown())?
        };
        t = entry
            .as_table_mut()
            .with_context(|| format!("{} is not a table in the scenario", shown()))?;
    }
    if last_indices.is_empty() {
        t.insert(last.to_string(), value);
        return Ok(());
    }
    let v = t.get_mut(last).with_context(|| {
        format!(
            "{key}: the scenario does not write {last}; write it per joint ([…]) to set one entry"
        )
    })?;
    *index_mut(v, &last_indices, key)? = value;
    Ok(())
}

/// The value at dotted `key` of a table (parts may index lists: `controller.kp[1]`), if every
/// part exists.
pub fn get_key<'a>(table: &'a toml::Table, key: &str) -> Option<&'a toml::Value> {
    let mut v: Option<&toml::Value> = None;
    for p in key.split('.').map(str::trim) {
        let (name, indices) = key_part(p).ok()?;
        let mut here = match v {
            None => table.get(name)?,
            Some(x) => x.as_table()?.get(name)?,
        };
        for i in indices {
            here = here.as_array()?.get(i)?;
        }
        v = Some(here);
    }
    v
}

/// Read `t, x, y` rows (comma or whitespace separated, optional header) from a CSV trajectory.
pub fn read_samples(files: &dyn Files, path: &Path) -> anyhow::Result<Samples> {
    let text = files.read(path, ReadLimit::TABLE)?;
    Samples::parse(&text, &path.display().to_string()).map_err(anyhow::Error::from)
}

/// Read `t, q1 … qn` rows (as [`read_samples`] reads `t, x, y`) from a joint-space CSV.
pub fn read_joint_waypoints(
    files: &dyn Files,
    path: &Path,
) -> anyhow::Result<spacearm_sim::joint_trajectory::Waypoints> {
    let text = files.read(path, ReadLimit::TABLE)?;
    spacearm_sim::joint_trajectory::Waypoints::parse(&text, &path.display().to_string())
        .map_err(anyhow::Error::from)
}

/// Parse a scenario file, load the files it names (relative to it) and build the case.
pub fn load_case(path: &Path) -> anyhow::Result<Case> {
    let text = read_text(path, ReadLimit::TOML)?;
    case_from_text(&Disk, path, &text)
}

/// [`load_case`] for a scenario's `text`, as if read from `path` (which names it in errors and
/// is where the files it names are looked for, relative to it).
pub fn case_from_text(files: &dyn Files, path: &Path, text: &str) -> anyhow::Result<Case> {
    let scenario: Scenario = parse_toml(path, text)?;
    build_case_from(files, path, scenario).map_err(|e| locate(path, text, e))
}

/// Load the files `scenario` names (relative to `path`, the file it came from) and build it.
pub fn build_case(path: &Path, scenario: Scenario) -> anyhow::Result<Case> {
    build_case_from(&Disk, path, scenario)
}

/// [`build_case`] with the files read from `files`.
pub fn build_case_from(
    files: &dyn Files,
    path: &Path,
    mut scenario: Scenario,
) -> anyhow::Result<Case> {
    let dir = path.parent().unwrap_or(Path::new("."));
    let mut res = Resources::default();
    let named: Vec<(&str, String)> = scenario
        .controller_files()
        .into_iter()
        .map(|(key, file)| (key, file.to_string()))
        .collect();
    for (key, file) in named {
        let file_path = dir.join(&file);
        let text = files
            .read(&file_path, ReadLimit::FUZZY_SYSTEM)
            .map_err(|e| SimError::Invalid {
                key: key.into(),
                reason: format!("{e:#}"),
            })?;
        res.files.insert(key.to_string(), text);
        // The resolved scenario must work from wherever it is written.
        let abs = std::path::absolute(&file_path).unwrap_or(file_path);
        scenario
            .controller
            .spec_mut()
            .set_file(key, abs.display().to_string());
    }
    if let Some(csv) = scenario.csv_file().map(str::to_string) {
        let csv_path = dir.join(&csv);
        // Blamed on the scenario's key, so the message also says where the file was named.
        let blame = |e: anyhow::Error| SimError::Invalid {
            key: "trajectory.file".into(),
            reason: format!("{e:#}"),
        };
        if scenario.trajectory.is_joint_space() {
            res.joint_waypoints = Some(read_joint_waypoints(files, &csv_path).map_err(blame)?);
        } else {
            res.samples = Some(read_samples(files, &csv_path).map_err(blame)?);
        }
        let abs = std::path::absolute(&csv_path).unwrap_or(csv_path);
        if let TrajectorySpec::Csv { file, .. } | TrajectorySpec::JointCsv { file } =
            &mut scenario.trajectory
        {
            *file = abs.display().to_string();
        }
    }
    if let Some(urdf) = scenario.urdf_file().map(str::to_string) {
        let urdf_path = dir.join(&urdf);
        let text = files
            .read(&urdf_path, ReadLimit::URDF)
            .map_err(|e| SimError::Invalid {
                key: "plant.model".into(),
                reason: format!("{e:#}"),
            })?;
        // URDF errors name the file as the scenario gave it, relative to the scenario.
        res.urdf = Some((text, urdf_path.display().to_string()));
        let abs = std::path::absolute(&urdf_path).unwrap_or(urdf_path);
        scenario.plant.model = Some(abs.display().to_string());
    }
    scenario
        .build(&file_stem(path), &res)
        .with_context(|| path.display().to_string())
}

/// A scenario's fallback name: its file's stem.
fn file_stem(path: &Path) -> String {
    path.file_stem()
        .map_or_else(|| "scenario".into(), |s| s.to_string_lossy().into_owned())
}

/// A scenario file kept as a TOML table too, so that sweeps and tuning can set keys in it
/// before each build.
#[derive(Clone)]
pub struct Template {
    /// The scenario file: errors name it, and the files it names are read relative to it.
    pub path: PathBuf,
    /// The scenario's `name`, else its file's stem.
    pub name: String,
    text: String,
    table: toml::Table,
    files: Arc<dyn Files>,
}

impl Template {
    /// Read and parse the scenario file at `path` (its named files are read from disk when a
    /// case is built).
    ///
    /// # Errors
    ///
    /// The file cannot be read or exceeds [`ReadLimit::TOML`]; the TOML or the schema is wrong
    /// (file, line, column and key); the `name` is not a valid name.
    pub fn load(path: &Path) -> anyhow::Result<Self> {
        let text = read_text(path, ReadLimit::TOML)?;
        Self::from_text(path, text, Arc::new(Disk))
    }

    /// A template of scenario `text`, as if read from `path`, whose files come from `files`.
    pub fn from_text(path: &Path, text: String, files: Arc<dyn Files>) -> anyhow::Result<Self> {
        // Parsed once as a scenario for the file's own errors (with lines), once as a table.
        let scenario: Scenario = parse_toml(path, &text)?;
        let table = toml::from_str(&text).with_context(|| path.display().to_string())?;
        // The name picks the output folder, which is claimed before any case is built.
        if let Some(name) = &scenario.name {
            check_name(name).with_context(|| path.display().to_string())?;
        }
        Ok(Template {
            path: path.to_path_buf(),
            name: scenario.name_or(&file_stem(path)),
            text,
            table,
            files,
        })
    }

    /// The scenario's text as given.
    pub fn text(&self) -> &str {
        &self.text
    }

    /// Set `key` for every case made from now on; `flag` names the option, for errors.
    pub fn set(&mut self, flag: &str, key: &str, value: toml::Value) -> anyhow::Result<()> {
        set_key(&mut self.table, key, value.clone()).with_context(|| format!("{flag} {key}"))?;
        // Judged at once, so that a mistake is the option's, before any run; the name follows
        // (`--set name="x"` renames every case made from now on, and their output files).
        self.name = self.case(flag, [(key, value)])?.name;
        Ok(())
    }

    /// The case with `values` set at their dotted keys; `flag` names the command-line option
    /// they came from, for errors.
    pub fn case<'a>(
        &self,
        flag: &str,
        values: impl IntoIterator<Item = (&'a str, toml::Value)>,
    ) -> anyhow::Result<Case> {
        let values: Vec<(&str, toml::Value)> = values.into_iter().collect();
        let mut t = self.table.clone();
        for (key, value) in &values {
            set_key(&mut t, key, value.clone()).with_context(|| format!("{flag} {key}"))?;
        }
        // An error at or under a key set here is that option's fault, not the file's.
        let blame = |path: &str| {
            values
                .iter()
                .find(|(k, _)| {
                    path == *k
                        || path
                            .strip_prefix(*k)
                            .is_some_and(|r| r.starts_with(['.', '[']))
                })
                .map(|(k, v)| (*k, format!("{flag} {k}={}", show_value(v))))
        };
        let scenario: Scenario =
            serde_path_to_error::deserialize(toml::Value::Table(t)).map_err(|e| {
                let path = e.path().to_string();
                let message = e.inner().message().trim().replace('\n', " ");
                match blame(&path) {
                    Some((_, who)) => anyhow!("{who}: {message}"),
                    None => anyhow!("{}: key {path}: {message}", self.path.display()),
                }
            })?;
        build_case_from(self.files.as_ref(), &self.path, scenario).map_err(|e| {
            match e.root_cause().downcast_ref::<SimError>() {
                Some(SimError::Invalid { key, reason }) => match blame(key) {
                    Some((k, who)) if k == key => anyhow!("{who}: {reason}"),
                    Some((_, who)) => anyhow!("{who}: {key}: {reason}"),
                    None => locate(&self.path, &self.text, e),
                },
                _ => e,
            }
        })
    }
}

/// Run a case, naming it in any error.
pub fn run_case(case: &Case) -> anyhow::Result<Record> {
    case.run().with_context(|| format!("case {}", case.name))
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
    fn list_entries_are_set_and_read_by_index() {
        let mut t: toml::Table = toml::from_str(
            "[controller]\nkp = [1.0, 2.0, 3.0]\nki = 4.0\n[[plant.arm.links]]\nm = 4.0\n",
        )
        .unwrap();
        set_key(&mut t, "controller.kp[1]", toml::Value::Float(20.0)).unwrap();
        assert_eq!(
            get_key(&t, "controller.kp[1]"),
            Some(&toml::Value::Float(20.0))
        );
        assert_eq!(
            get_key(&t, "controller.kp[0]"),
            Some(&toml::Value::Float(1.0))
        );
        set_key(&mut t, "plant.arm.links[0].m", toml::Value::Float(5.0)).unwrap();
        assert_eq!(
            get_key(&t, "plant.arm.links[0].m"),
            Some(&toml::Value::Float(5.0))
        );
        let err = |key: &str| {
            set_key(&mut t.clone(), key, toml::Value::Float(1.0))
                .unwrap_err()
                .to_string()
        };
        assert!(
            err("controller.kp[3]").contains("3 entries, 0 to 2"),
            "{}",
            err("controller.kp[3]")
        );
        assert!(
            err("controller.ki[0]").contains("not a list"),
            "{}",
            err("controller.ki[0]")
        );
        assert!(
            err("controller.kd[0]").contains("does not write kd"),
            "{}",
            err("controller.kd[0]")
        );
        for bad in [
            "controller.kp[x]",
            "controller.kp[1",
            "controller.[1]",
            "controller.kp[-1]",
        ] {
            assert!(
                err(bad).contains(bad.rsplit('.').next().unwrap()),
                "{bad}: {}",
                err(bad)
            );
        }
        assert_eq!(get_key(&t, "controller.kp[7]"), None);
        assert_eq!(get_key(&t, "controller.ki[0]"), None);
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
