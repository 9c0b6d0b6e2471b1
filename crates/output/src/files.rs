//! Writing results: CSV time series, resolved scenarios, summary entries.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use crate::error::{IoContext, OutputError};
use serde_json::{Value, json};
use spacearm_sim::scenario::{Case, Scenario};
use spacearm_sim::{Metrics, Record};

/// A CSV file: the csv crate quotes a field that needs it (a key holding a comma, an error
/// message) and nothing else.
pub fn csv_file(path: &Path) -> Result<csv::Writer<std::fs::File>, OutputError> {
    csv::Writer::from_path(path).map_err(|source| OutputError::Table {
        what: format!("cannot create {}", path.display()),
        source,
    })
}

/// A field that the csv crate could not write into `path`.
fn table_error(path: &Path) -> impl Fn(csv::Error) -> OutputError + '_ {
    move |source| OutputError::Table {
        what: format!("cannot write {}", path.display()),
        source,
    }
}

/// Numbers in the shortest form that reads back to the same f64 (`{:?}`: 0.1, 1e-7, 250.0).
pub fn number(v: f64) -> String {
    format!("{v:?}")
}

/// Write `rows` (each already in fields) under `header` into `path`.
pub fn write_table<R, F>(path: &Path, header: &[String], rows: R) -> Result<(), OutputError>
where
    R: IntoIterator<Item = Vec<F>>,
    F: AsRef<[u8]>,
{
    let mut w = csv_file(path)?;
    let fail = table_error(path);
    w.write_record(header).map_err(&fail)?;
    for row in rows {
        w.write_record(&row).map_err(&fail)?;
    }
    w.flush()
        .or_io(|| format!("cannot write {}", path.display()))
}

/// The time series as CSV: a header of [`Record::columns`], one row per sample.
pub fn write_csv(path: &Path, rec: &Record) -> Result<(), OutputError> {
    let mut w = csv_file(path)?;
    let fail = table_error(path);
    w.write_record(rec.columns()).map_err(&fail)?;
    let (mut row, mut field) = (Vec::new(), String::new());
    for k in 0..rec.len() {
        rec.row(k, &mut row);
        for v in &row {
            field.clear();
            let _ = write!(field, "{v:?}");
            w.write_field(&field).map_err(&fail)?;
        }
        w.write_record(None::<&[u8]>).map_err(&fail)?;
    }
    w.flush()
        .or_io(|| format!("cannot write {}", path.display()))
}

/// The resolved scenario as TOML.
pub fn write_scenario(path: &Path, scenario: &Scenario) -> Result<(), OutputError> {
    let text = toml::to_string(scenario).map_err(OutputError::Scenario)?;
    let header = "# Fully resolved scenario: every default filled in. `spacearm simulate` on this file\n\
                  # reproduces the results beside it.\n";
    std::fs::write(path, format!("{header}{text}"))
        .or_io(|| format!("cannot write {}", path.display()))
}

/// One entry of `summary.json` `cases`.
pub fn case_summary(case: &Case, metrics: &Metrics, csv: &str) -> Value {
    let r = &case.resolved;
    let c = &r.controller;
    json!({
        "name": case.name,
        "description": r.description,
        "base": if case.plant.is_free() { "free" } else { "fixed" },
        "g": case.plant.gravity(),
        "controller": c.kind(),
        "gravity_model_g": c.spec().gravity_model_g(),
        "elbow": r.ik.elbow.name(),
        "ik": r.ik.mode.name(),
        "release_at": r.release.map(|rel| rel.at),
        "metrics": metrics,
        "csv": csv,
    })
}

/// Write pretty JSON with a trailing newline.
pub fn write_json(path: &Path, v: &Value) -> Result<(), OutputError> {
    let mut text = serde_json::to_string_pretty(v)?;
    text.push('\n');
    write_text(path, text)
}

/// Create the folder `path` (its parent exists).
pub fn create_dir(path: &Path) -> Result<(), OutputError> {
    std::fs::create_dir(path).or_io(|| format!("cannot create {}", path.display()))
}

/// Write `text` (or bytes) into a new file at `path`.
pub fn write_text(path: &Path, text: impl AsRef<[u8]>) -> Result<(), OutputError> {
    std::fs::write(path, text).or_io(|| format!("cannot write {}", path.display()))
}

/// The file [`replace_file`] writes for `path`, checked: `path` itself when it is missing or a
/// regular file; when it is a symbolic link, the regular file it leads to (the target is
/// replaced and the link stays). Anything else — a folder, a device such as `/dev/null`, a FIFO,
/// a socket, a link to nothing — is refused, and so is a file that is one of `inputs` (compared
/// as the same device and inode, so through links and hard links too).
pub fn file_to_replace(path: &Path, inputs: &[&Path]) -> Result<PathBuf, OutputError> {
    let refuse = |why: String| {
        OutputError::Refused(format!(
            "refusing to write {}: {why}; nothing was written",
            path.display()
        ))
    };
    let target = match std::fs::symlink_metadata(path) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(path.to_path_buf()),
        Err(e) => return Err(e).or_io(|| format!("cannot read {}", path.display())),
        Ok(m) if m.file_type().is_symlink() => match std::fs::canonicalize(path) {
            Ok(t) => t,
            Err(e) => {
                let to = std::fs::read_link(path).unwrap_or_default();
                return Err(refuse(if e.kind() == std::io::ErrorKind::NotFound {
                    format!(
                        "it is a symbolic link to {}, which does not exist",
                        to.display()
                    )
                } else {
                    format!("it is a symbolic link that leads nowhere ({e})")
                }));
            }
        },
        Ok(_) => path.to_path_buf(),
    };
    let meta = std::fs::metadata(&target).or_io(|| format!("cannot read {}", target.display()))?;
    if !meta.is_file() {
        return Err(refuse(format!(
            "it is {}, not a regular file",
            kind_of(&meta)
        )));
    }
    for input in inputs {
        if same_file(input, &target, &meta) {
            return Err(refuse(format!(
                "it is the input {} (the same file)",
                input.display()
            )));
        }
    }
    Ok(target)
}

/// What a path that is not a regular file is, for a message.
fn kind_of(meta: &std::fs::Metadata) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        let t = meta.file_type();
        if t.is_char_device() {
            return "a character device";
        }
        if t.is_block_device() {
            return "a block device";
        }
        if t.is_fifo() {
            return "a FIFO";
        }
        if t.is_socket() {
            return "a socket";
        }
    }
    if meta.is_dir() {
        "a folder"
    } else {
        "a special file"
    }
}

/// Whether `input` is the file `target` (whose metadata is `meta`): the same device and inode.
#[cfg(unix)]
fn same_file(input: &Path, _target: &Path, meta: &std::fs::Metadata) -> bool {
    use std::os::unix::fs::MetadataExt;
    std::fs::metadata(input).is_ok_and(|m| m.dev() == meta.dev() && m.ino() == meta.ino())
}

/// Whether `input` is the file `target`: the same canonical path (no inodes here).
#[cfg(not(unix))]
fn same_file(input: &Path, target: &Path, _meta: &std::fs::Metadata) -> bool {
    match (std::fs::canonicalize(input), std::fs::canonicalize(target)) {
        (Ok(a), Ok(b)) => a == b,
        _ => false,
    }
}

/// Write `bytes` to the file at `path` whole or not at all: into a new hidden file beside it,
/// then renamed over it, so that a failed or killed run leaves the earlier file as it was.
/// Only a missing path or a regular file is written (through a symbolic link, its target;
/// see [`file_to_replace`], which also keeps the inputs); the file keeps its permissions.
pub fn replace_file(path: &Path, bytes: &[u8], inputs: &[&Path]) -> Result<(), OutputError> {
    use std::io::Write as _;
    let target = file_to_replace(path, inputs)?;
    let name = target
        .file_name()
        .ok_or_else(|| OutputError::Refused(format!("{}: not a file name", path.display())))?;
    let tmp = target.with_file_name(format!(
        ".{}.partial-{}",
        name.to_string_lossy(),
        std::process::id()
    ));
    // A new file, never one found at that name (a link planted there would be followed).
    let create = || {
        std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&tmp)
    };
    let file = create().or_else(|e| {
        if e.kind() != std::io::ErrorKind::AlreadyExists {
            return Err(e);
        }
        // Left by an earlier run of this process id, killed before its rename.
        std::fs::remove_file(&tmp)?;
        create()
    });
    let written = file.and_then(|mut f| {
        if let Ok(old) = std::fs::metadata(&target) {
            f.set_permissions(old.permissions())?;
        }
        f.write_all(bytes)?;
        f.sync_all()?;
        drop(f);
        std::fs::rename(&tmp, &target)
    });
    if let Err(e) = written {
        let _ = std::fs::remove_file(&tmp);
        return Err(e).or_io(|| format!("writing {}", path.display()));
    }
    Ok(())
}

#[cfg(test)]
mod tests {

    #[test]
    fn a_file_is_replaced_whole_or_left_as_it_was() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("pid.fll");
        std::fs::write(&path, "before").unwrap();
        replace_file(&path, b"after", &[]).unwrap();
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "after");
        // A rename that cannot happen (a folder in the way) leaves no partial file behind.
        let blocked = dir.path().join("taken");
        std::fs::create_dir(&blocked).unwrap();
        std::fs::write(blocked.join("inside"), "kept").unwrap();
        assert!(replace_file(&blocked, b"x", &[]).is_err());
        assert_eq!(
            std::fs::read_to_string(blocked.join("inside")).unwrap(),
            "kept"
        );
        let mut names: Vec<String> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        assert_eq!(names, ["pid.fll", "taken"]);
    }

    use super::*;

    #[test]
    fn only_a_regular_file_or_a_missing_path_is_replaced() {
        // Checked only, never written: a regression here must not replace the system's file.
        let err = file_to_replace(Path::new("/dev/null"), &[])
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("a character device, not a regular file"),
            "{err}"
        );
        let dir = tempfile::tempdir().unwrap();
        let folder = dir.path().join("sub");
        std::fs::create_dir(&folder).unwrap();
        let err = file_to_replace(&folder, &[]).unwrap_err().to_string();
        assert!(err.contains("a folder, not a regular file"), "{err}");
        let missing = dir.path().join("new.fll");
        assert_eq!(file_to_replace(&missing, &[]).unwrap(), missing);
    }

    #[cfg(unix)]
    #[test]
    fn a_fifo_stays_a_fifo_and_a_link_writes_through_to_its_regular_file() {
        use std::os::unix::fs::{FileTypeExt, PermissionsExt, symlink};
        let dir = tempfile::tempdir().unwrap();
        let fifo = dir.path().join("pipe.fll");
        let c = std::ffi::CString::new(fifo.to_str().unwrap()).unwrap();
        // SAFETY: a valid NUL-terminated path.
        assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o644) }, 0);
        let err = replace_file(&fifo, b"x", &[]).unwrap_err().to_string();
        assert!(err.contains("a FIFO, not a regular file"), "{err}");
        assert!(
            std::fs::symlink_metadata(&fifo)
                .unwrap()
                .file_type()
                .is_fifo()
        );
        // Through a link: the regular file it names is replaced, keeping its mode; the link
        // stays.
        let real = dir.path().join("real.fll");
        std::fs::write(&real, "old").unwrap();
        std::fs::set_permissions(&real, std::fs::Permissions::from_mode(0o600)).unwrap();
        let link = dir.path().join("link.fll");
        symlink("real.fll", &link).unwrap();
        replace_file(&link, b"new", &[]).unwrap();
        assert!(
            std::fs::symlink_metadata(&link)
                .unwrap()
                .file_type()
                .is_symlink()
        );
        assert_eq!(std::fs::read_to_string(&real).unwrap(), "new");
        let mode = std::fs::metadata(&real).unwrap().permissions().mode();
        assert_eq!(mode & 0o777, 0o600);
        // A link to the FIFO, or to nothing, is refused.
        let to_fifo = dir.path().join("to-pipe.fll");
        symlink(&fifo, &to_fifo).unwrap();
        assert!(replace_file(&to_fifo, b"x", &[]).is_err());
        let dangling = dir.path().join("dangling.fll");
        symlink("gone.fll", &dangling).unwrap();
        let err = replace_file(&dangling, b"x", &[]).unwrap_err().to_string();
        assert!(
            err.contains("a symbolic link to gone.fll, which does not exist"),
            "{err}"
        );
        let mut names: Vec<String> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        assert_eq!(
            names,
            [
                "dangling.fll",
                "link.fll",
                "pipe.fll",
                "real.fll",
                "to-pipe.fll"
            ]
        );
    }

    #[cfg(unix)]
    #[test]
    fn the_input_is_never_replaced_by_name_link_or_hard_link() {
        let dir = tempfile::tempdir().unwrap();
        let input = dir.path().join("pid.fis");
        std::fs::write(&input, "input").unwrap();
        let link = dir.path().join("soft.fis");
        std::os::unix::fs::symlink(&input, &link).unwrap();
        let hard = dir.path().join("hard.fis");
        std::fs::hard_link(&input, &hard).unwrap();
        let dotted = dir.path().join(".").join("pid.fis");
        for out in [&input, &link, &hard, &dotted] {
            let err = replace_file(out, b"x", &[&input]).unwrap_err().to_string();
            assert!(err.contains("is the input"), "{}: {err}", out.display());
        }
        assert_eq!(std::fs::read_to_string(&input).unwrap(), "input");
    }

    #[test]
    fn tables_quote_what_needs_quoting_and_read_back_unchanged() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("t.csv");
        let header: Vec<String> = ["controller.kp", "error"].map(String::from).into();
        let rows = vec![
            vec![
                "[250, 200]".to_string(),
                "case x: said \"no\", twice\nthen stopped".into(),
            ],
            vec!["250.0".to_string(), String::new()],
        ];
        write_table(&path, &header, rows.clone()).unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        assert!(
            text.starts_with(
                "controller.kp,error\n\"[250, 200]\",\"case x: said \"\"no\"\", twice"
            ),
            "{text}"
        );
        assert!(text.ends_with("\n250.0,\n"), "{text}");
        let mut r = csv::Reader::from_path(&path).unwrap();
        assert_eq!(r.headers().unwrap(), &csv::StringRecord::from(header));
        let back: Vec<Vec<String>> = r
            .records()
            .map(|r| r.unwrap().iter().map(String::from).collect())
            .collect();
        assert_eq!(back, rows);
    }

    #[test]
    fn numbers_read_back_to_the_same_bits() {
        for v in [0.1, 1e-7, 250.0, -0.0, 1e300, f64::MIN_POSITIVE, 1.0 / 3.0] {
            assert_eq!(number(v).parse::<f64>().unwrap().to_bits(), v.to_bits());
        }
    }
}
