//! Output folders that never lose a result.
//!
//! A command owns exactly the folder it writes. [`OutputFolder::claim`] checks the destination
//! and takes an advisory lock on it *before* any work is done; [`OutputFolder::commit`] builds
//! the new results in a hidden sibling (`.NAME.partial-PID`) and swaps it into place in one
//! atomic step (Linux `renameat2(RENAME_EXCHANGE)`; elsewhere, or where the file system refuses,
//! two renames whose interruption the next run repairs). The rules:
//!
//! - a folder is replaced only by the command that wrote it (its `.spacearm-output` marker names
//!   the command; `spacearm reproduce` and `spacearm.reproduce` in Python are one command,
//!   `reproduce`); a non-empty folder without a marker, or with another command's marker, is
//!   refused, and so is a destination inside another command's folder (that command would
//!   delete it on its next run);
//! - a destination that is a symbolic link is followed: its target is replaced and the link
//!   stays; a link to nothing (dangling, or a loop) is refused before any work;
//! - while one run holds the lock (`.NAME.lock` beside the folder, removed when the run ends),
//!   a second run into the same folder is refused at once with a clear message;
//! - SIGINT, SIGTERM and SIGHUP remove the partial folder of the run before it exits (in a
//!   program that calls [`install_signal_cleanup`]: the binary does, the Python package leaves
//!   the interpreter's signals alone); after a SIGKILL the next run into the same folder removes
//!   what was left, and restores the previous result if the kill fell between the two renames
//!   of the fallback.

use std::fs::File;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use crate::error::{IoContext, OutputError, chain_text};

/// What the folder functions return.
type Result<T, E = OutputError> = std::result::Result<T, E>;

/// Marker file in every folder spacearm writes; its first line names the command.
pub const MARKER: &str = ".spacearm-output";

/// What the signal handler removes: partial folders being filled and lock files held by this
/// process. The swap holds this mutex so a signal never lands between the two renames of the
/// fallback.
static IN_PROGRESS: Mutex<InProgress> = Mutex::new(InProgress {
    partials: Vec::new(),
    locks: Vec::new(),
});

struct InProgress {
    partials: Vec<PathBuf>,
    locks: Vec<PathBuf>,
}

/// Who wrote a folder, read from its marker.
#[derive(Debug, PartialEq, Eq)]
enum Owner {
    /// `spacearm <command>`.
    Command(String),
    /// A marker of spacearm 0.1 (no command named): never replaced, owns nothing below it.
    Legacy,
}

fn read_owner(dir: &Path) -> Option<Owner> {
    let text = std::fs::read_to_string(dir.join(MARKER)).ok()?;
    let first = text.lines().next().unwrap_or("");
    Some(match first.strip_prefix("spacearm ") {
        Some(cmd) if !cmd.is_empty() && !cmd.contains(' ') => Owner::Command(cmd.to_string()),
        _ => Owner::Legacy,
    })
}

/// A destination folder claimed for one command: checked, locked, with stale leftovers of
/// earlier killed runs cleaned. Dropping it without [`commit`](Self::commit) leaves the
/// destination as it was.
pub struct OutputFolder {
    dest: PathBuf,
    parent: PathBuf,
    name: String,
    command: &'static str,
    lock_path: PathBuf,
    lock: Option<File>,
    /// Folders this claim created (outermost first), removed again if left empty.
    created: Vec<PathBuf>,
}

impl OutputFolder {
    /// Check that `command` may write `dest`, lock it, and clean what killed runs left there.
    ///
    /// A `dest` that is a symbolic link stands for the folder it leads to: that folder is
    /// checked, locked and replaced, and the link stays. A link that leads nowhere (dangling,
    /// or a loop) is refused here, before any work.
    pub fn claim(dest: &Path, command: &'static str) -> Result<Self> {
        let resolved = through_link(dest)?;
        let dest = resolved.as_path();
        let name = dest
            .file_name()
            .filter(|n| !n.is_empty())
            .ok_or_else(|| refused(format!("output folder {} has no name", dest.display())))?
            .to_string_lossy()
            .into_owned();
        if name == "." || name == ".." {
            return Err(refused(format!(
                "output folder {}: give a folder name, not {name}",
                dest.display()
            )));
        }
        let parent = match dest.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        check_ancestors(&parent, dest)?;
        check_destination(dest, command)?;
        let created = create_parents(&parent)?;
        let lock_path = parent.join(format!(".{name}.lock"));
        let mut claim = OutputFolder {
            dest: dest.to_path_buf(),
            parent,
            name,
            command,
            lock_path,
            lock: None,
            created,
        };
        {
            // Held while the lock file is made and locked: a signal handler waiting for this
            // list finds the file in it, never a file made and not yet listed.
            let mut list = lock_in_progress();
            claim.lock = Some(claim.take_lock()?);
            list.locks.push(claim.lock_path.clone());
        }
        claim.recover()?;
        // Checked again under the lock: a run that finished meanwhile may have written it.
        check_destination(dest, command)?;
        Ok(claim)
    }

    fn take_lock(&self) -> Result<File> {
        loop {
            let file = std::fs::OpenOptions::new()
                .create(true)
                .truncate(false)
                .read(true)
                .write(true)
                .open(&self.lock_path)
                .or_io(|| format!("cannot create {}", self.lock_path.display()))?;
            match file.try_lock() {
                Ok(()) => {}
                Err(std::fs::TryLockError::WouldBlock) => {
                    let pid = std::fs::read_to_string(&self.lock_path).unwrap_or_default();
                    let holder = match pid.trim() {
                        "" => String::new(),
                        p => format!(" (process {p})"),
                    };
                    return Err(OutputError::Busy {
                        dest: self.dest.display().to_string(),
                        holder,
                    });
                }
                Err(std::fs::TryLockError::Error(e)) => {
                    return Err(e).or_io(|| format!("cannot lock {}", self.lock_path.display()));
                }
            }
            // The previous holder removes the file when it ends: make sure we locked the file
            // that is still there, not one just unlinked.
            if same_file(&file, &self.lock_path) {
                use std::io::Write;
                let _ = file.set_len(0);
                let _ = write!(&file, "{}", std::process::id());
                return Ok(file);
            }
        }
    }

    /// Hidden leftovers of this destination: (partial folders, previous results).
    fn leftovers(&self) -> Result<(Vec<PathBuf>, Vec<PathBuf>)> {
        let (mut partial, mut previous) = (Vec::new(), Vec::new());
        let partial_prefix = format!(".{}.partial-", self.name);
        let previous_prefix = format!(".{}.previous-", self.name);
        let entries = std::fs::read_dir(&self.parent)
            .or_io(|| format!("cannot read {}", self.parent.display()))?;
        for entry in entries.flatten() {
            let file_name = entry.file_name();
            let Some(n) = file_name.to_str() else {
                continue;
            };
            let pid_suffix = |prefix: &str| {
                n.strip_prefix(prefix)
                    .is_some_and(|p| !p.is_empty() && p.bytes().all(|b| b.is_ascii_digit()))
            };
            if pid_suffix(&partial_prefix) {
                partial.push(entry.path());
            } else if pid_suffix(&previous_prefix) {
                previous.push(entry.path());
            }
        }
        Ok((partial, previous))
    }

    /// Under the lock every leftover belongs to a run that is gone: remove it, first putting a
    /// previous result back if a kill left the destination missing.
    fn recover(&self) -> Result<()> {
        let (partial, mut previous) = self.leftovers()?;
        if !self.dest.exists() && !previous.is_empty() {
            previous.sort_by_key(|p| std::fs::metadata(p).and_then(|m| m.modified()).ok());
            if let Some(newest) = previous.pop() {
                std::fs::rename(&newest, &self.dest).or_io(|| {
                    format!(
                        "cannot restore the previous results of {} left by an interrupted run",
                        self.dest.display()
                    )
                })?;
            }
        }
        for p in partial.iter().chain(&previous) {
            std::fs::remove_dir_all(p)
                .or_io(|| format!("cannot remove {}, left by an interrupted run", p.display()))?;
        }
        Ok(())
    }

    /// Fill a new folder with `fill`, then swap it into place. On error the destination is left
    /// as it was, and messages name the destination, never the hidden partial folder (a
    /// failure of `fill` is an [`OutputError::Fill`] holding its message and causes).
    pub fn commit<E>(mut self, fill: impl FnOnce(&Path) -> Result<(), E>) -> Result<()>
    where
        E: Into<Box<dyn std::error::Error + Send + Sync>>,
    {
        let pid = std::process::id();
        let tmp = self.parent.join(format!(".{}.partial-{pid}", self.name));
        let _ = std::fs::remove_dir_all(&tmp);
        {
            // Made and listed under the list's lock, as the lock file is (see `claim`).
            let mut list = lock_in_progress();
            std::fs::create_dir(&tmp)
                .or_io(|| format!("cannot create a folder beside {}", self.dest.display()))?;
            list.partials.push(tmp.clone());
        }
        let unwinding = RemovedOnPanic(&tmp);
        let filled = fill(&tmp)
            .map_err(|e| OutputError::Fill(chain_text(&*e.into())))
            .and_then(|()| {
                std::fs::write(
                    tmp.join(MARKER),
                    format!(
                        "spacearm {0}\nWritten by `spacearm {0}`; the next `spacearm {0}` into this folder replaces it whole.\n",
                        self.command
                    ),
                )
                .or_io(|| "cannot write the output marker".into())
            });
        std::mem::forget(unwinding);
        let result = filled.and_then(|()| self.swap_in(&tmp));
        let mut list = lock_in_progress();
        list.partials.retain(|p| p != &tmp);
        let _ = std::fs::remove_dir_all(&tmp);
        drop(list);
        if result.is_ok() {
            self.created.clear();
        }
        result.map_err(|e| {
            let (tmp, dest) = (tmp.display().to_string(), self.dest.display().to_string());
            match e {
                OutputError::Fill(text) => OutputError::Fill(text.replace(&tmp, &dest)),
                OutputError::Io { what, source } => OutputError::Io {
                    what: what.replace(&tmp, &dest),
                    source,
                },
                other => other,
            }
        })
    }

    /// Put `tmp` at the destination; afterwards `tmp` holds the previous results (or nothing).
    fn swap_in(&self, tmp: &Path) -> Result<()> {
        let _signals_wait = lock_in_progress();
        if !self.dest.is_dir() {
            return std::fs::rename(tmp, &self.dest)
                .or_io(|| format!("cannot move the new results into {}", self.dest.display()));
        }
        if exchange(tmp, &self.dest)? {
            return Ok(());
        }
        self.swap_by_renames(tmp)
    }

    /// Without an atomic exchange: two renames. A kill between them leaves the previous result
    /// as `.NAME.previous-PID`, which the next run's [`recover`](Self::recover) puts back.
    fn swap_by_renames(&self, tmp: &Path) -> Result<()> {
        let old = self
            .parent
            .join(format!(".{}.previous-{}", self.name, std::process::id()));
        std::fs::rename(&self.dest, &old)
            .or_io(|| format!("cannot move the previous {} aside", self.dest.display()))?;
        if let Err(e) = std::fs::rename(tmp, &self.dest) {
            let _ = std::fs::rename(&old, &self.dest);
            return Err(e)
                .or_io(|| format!("cannot move the new results into {}", self.dest.display()));
        }
        std::fs::rename(&old, tmp)
            .or_else(|_| std::fs::remove_dir_all(&old))
            .or_io(|| format!("cannot remove the previous {}", self.dest.display()))
    }
}

/// A partial folder whose filling panicked: removed while the panic unwinds (a panic is a
/// bug, but it must not leave a hidden folder behind as well).
struct RemovedOnPanic<'a>(&'a Path);

impl Drop for RemovedOnPanic<'_> {
    fn drop(&mut self) {
        let mut list = lock_in_progress();
        list.partials.retain(|p| p != self.0);
        let _ = std::fs::remove_dir_all(self.0);
    }
}

impl Drop for OutputFolder {
    fn drop(&mut self) {
        if let Some(lock) = self.lock.take() {
            let mut list = lock_in_progress();
            list.locks.retain(|p| p != &self.lock_path);
            // Unlinked while still locked, so no later run can lock a file we are releasing.
            let _ = std::fs::remove_file(&self.lock_path);
            drop(lock);
            drop(list);
        }
        for dir in self.created.iter().rev() {
            let _ = std::fs::remove_dir(dir);
        }
    }
}

fn lock_in_progress() -> std::sync::MutexGuard<'static, InProgress> {
    IN_PROGRESS.lock().unwrap_or_else(|e| e.into_inner())
}

/// Remove the partial folders and lock files of this process: the signal handler's work.
fn remove_partials() {
    let list = lock_in_progress();
    for p in &list.locks {
        let _ = std::fs::remove_file(p);
    }
    for p in &list.partials {
        // Writer threads may still be adding files: retry a few times.
        for _ in 0..5 {
            if std::fs::remove_dir_all(p).is_ok() || !p.exists() {
                break;
            }
        }
    }
    // Keep the guard: the process exits with the list locked, so no swap can start.
    std::mem::forget(list);
}

/// Install the handler for SIGINT, SIGTERM and SIGHUP: remove partial folders, then exit with
/// 128 + the signal number, as a shell reports a killed command.
pub fn install_signal_cleanup() {
    #[cfg(unix)]
    {
        use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
        if let Ok(mut signals) = signal_hook::iterator::Signals::new([SIGINT, SIGTERM, SIGHUP]) {
            std::thread::spawn(move || {
                if let Some(sig) = signals.forever().next() {
                    remove_partials();
                    std::process::exit(128 + sig);
                }
            });
        }
    }
}

/// Markers a command replaces although they name another: what `spacearm.reproduce` in Python
/// wrote (`python-reproduce`) before it shared this library with the CLI.
const FORMER_NAMES: [(&str, &str); 1] = [("reproduce", "python-reproduce")];

/// `dest` itself, or, when it is a symbolic link, the path it leads to: results replace the
/// link's target, never the link (an exchange with the link would move the link away and
/// leave the results beside its target).
fn through_link(dest: &Path) -> Result<PathBuf> {
    // The last component as named, so that `link/` is seen as the link it is.
    let Some(name) = dest.file_name() else {
        return Ok(dest.to_path_buf());
    };
    let path = dest
        .parent()
        .map_or_else(|| PathBuf::from(name), |p| p.join(name));
    let is_link = std::fs::symlink_metadata(&path).is_ok_and(|m| m.file_type().is_symlink());
    if !is_link {
        return Ok(dest.to_path_buf());
    }
    std::fs::canonicalize(&path).map_err(|e| {
        let target = std::fs::read_link(&path)
            .map(|t| t.display().to_string())
            .unwrap_or_default();
        refused(if e.kind() == std::io::ErrorKind::NotFound {
            format!(
                "output folder {} is a symbolic link to {target}, which does not exist; create that folder or choose another output folder",
                dest.display()
            )
        } else {
            format!(
                "output folder {} is a symbolic link that leads nowhere ({e}); choose another output folder",
                dest.display()
            )
        })
    })
}

fn refused(message: String) -> OutputError {
    OutputError::Refused(message)
}

/// A result folder may be replaced only by the command that wrote it.
fn check_destination(dest: &Path, command: &str) -> Result<()> {
    if dest.exists() && !dest.is_dir() {
        return Err(refused(format!(
            "output {} exists and is not a folder",
            dest.display()
        )));
    }
    if !dest.is_dir() {
        return Ok(());
    }
    match read_owner(dest) {
        Some(Owner::Command(c))
            if c == command || FORMER_NAMES.contains(&(command, c.as_str())) =>
        {
            Ok(())
        }
        Some(Owner::Command(c)) => Err(refused(format!(
            "refusing to replace {}: it holds the results of `spacearm {c}`, and `spacearm {command}` replaces only its own; choose another output folder",
            dest.display()
        ))),
        Some(Owner::Legacy) => Err(refused(format!(
            "refusing to replace {}: it was written by an earlier spacearm version, which kept several commands' results in one folder; move it away or remove it",
            dest.display()
        ))),
        None => {
            let empty = std::fs::read_dir(dest)
                .or_io(|| format!("cannot read {}", dest.display()))?
                .next()
                .is_none();
            if empty {
                Ok(())
            } else {
                Err(refused(format!(
                    "refusing to replace {}: it is not empty and was not written by spacearm (no {MARKER} in it); choose another output folder",
                    dest.display()
                )))
            }
        }
    }
}

/// A folder inside another run's results would be deleted when that run is repeated.
fn check_ancestors(parent: &Path, dest: &Path) -> Result<()> {
    let abs = std::path::absolute(parent).unwrap_or_else(|_| parent.to_path_buf());
    // Where the path really goes: a symbolic link in it may lead into another command's
    // results, which its lexical ancestors do not show.
    let real = abs.ancestors().find_map(|d| std::fs::canonicalize(d).ok());
    for dir in abs
        .ancestors()
        .chain(real.iter().flat_map(|r| r.ancestors()))
    {
        if let Some(Owner::Command(c)) = read_owner(dir) {
            return Err(refused(format!(
                "refusing to write {} inside {}, the results of `spacearm {c}`, which its next run replaces whole; choose an output folder outside it",
                dest.display(),
                dir.display()
            )));
        }
    }
    Ok(())
}

/// Create `dir` and its missing parents; returns those created, outermost first.
fn create_parents(dir: &Path) -> Result<Vec<PathBuf>> {
    let missing: Vec<PathBuf> = dir
        .ancestors()
        .take_while(|d| !d.as_os_str().is_empty() && !d.exists())
        .map(Path::to_path_buf)
        .collect();
    std::fs::create_dir_all(dir).or_io(|| format!("cannot create {}", dir.display()))?;
    Ok(missing.into_iter().rev().collect())
}

#[cfg(unix)]
fn same_file(file: &File, path: &Path) -> bool {
    use std::os::unix::fs::MetadataExt;
    match (file.metadata(), std::fs::metadata(path)) {
        (Ok(a), Ok(b)) => a.dev() == b.dev() && a.ino() == b.ino(),
        _ => false,
    }
}

#[cfg(not(unix))]
fn same_file(_: &File, path: &Path) -> bool {
    path.exists()
}

/// Atomically exchange two existing folders. `Ok(false)`: not supported here, use the fallback.
#[cfg(target_os = "linux")]
fn exchange(a: &Path, b: &Path) -> Result<bool> {
    use std::os::unix::ffi::OsStrExt;
    let c = |p: &Path| std::ffi::CString::new(p.as_os_str().as_bytes());
    let (Ok(ca), Ok(cb)) = (c(a), c(b)) else {
        return Ok(false);
    };
    // SAFETY: both are valid NUL-terminated paths, resolved relative to the working directory.
    let rc = unsafe {
        libc::renameat2(
            libc::AT_FDCWD,
            ca.as_ptr(),
            libc::AT_FDCWD,
            cb.as_ptr(),
            libc::RENAME_EXCHANGE,
        )
    };
    if rc == 0 {
        return Ok(true);
    }
    let err = std::io::Error::last_os_error();
    match err.raw_os_error() {
        Some(libc::EINVAL | libc::ENOSYS | libc::EOPNOTSUPP) => Ok(false),
        _ => Err(err).or_io(|| format!("cannot move the new results into {}", b.display())),
    }
}

#[cfg(not(target_os = "linux"))]
fn exchange(_: &Path, _: &Path) -> Result<bool> {
    Ok(false)
}

/// Where a command writes by default: `out/<command>/<name>`, so that no command's results
/// sit inside another's.
pub fn default_dest(command: &str, name: &str) -> PathBuf {
    PathBuf::from("out").join(command).join(name)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    fn write(dest: &Path, command: &'static str, text: &str) -> Result<()> {
        OutputFolder::claim(dest, command)?.commit(|d| std::fs::write(d.join("a.txt"), text))
    }

    #[test]
    fn a_failing_fill_keeps_the_previous_folder_and_leaves_nothing_behind() {
        let root = tempfile::tempdir().unwrap();
        let dest = root.path().join("results");
        write(&dest, "simulate", "first").unwrap();
        let err = OutputFolder::claim(&dest, "simulate")
            .unwrap()
            .commit(|d| {
                std::fs::write(d.join("a.txt"), "second").unwrap();
                Err(format!(
                    "cannot write {}: the run failed half-way",
                    d.display()
                ))
            })
            .unwrap_err()
            .to_string();
        assert!(err.contains("half-way"), "{err}");
        // The hidden partial folder is never named; the destination is.
        assert!(!err.contains(".partial-"), "{err}");
        assert!(err.contains(&dest.display().to_string()), "{err}");
        assert_eq!(
            std::fs::read_to_string(dest.join("a.txt")).unwrap(),
            "first"
        );
        assert_eq!(names(root.path()), ["results"], "no partial, no lock left");
        // A successful run replaces the folder whole: files of the old run do not linger.
        std::fs::write(dest.join("stale.txt"), "old").unwrap();
        write(&dest, "simulate", "third").unwrap();
        assert_eq!(
            std::fs::read_to_string(dest.join("a.txt")).unwrap(),
            "third"
        );
        assert!(!dest.join("stale.txt").exists());
        assert_eq!(names(root.path()), ["results"]);
        assert_eq!(names(&dest), [MARKER, "a.txt"]);
    }

    /// A panic while the folder is filled (a bug: `fuzzy plot` had some) unwinds through
    /// `commit`: the previous results stay and the hidden partial folder goes with the panic
    /// (it was left behind); the lock goes with the claim.
    #[test]
    fn a_panicking_fill_leaves_no_partial_folder() {
        let root = tempfile::tempdir().unwrap();
        let dest = root.path().join("results");
        write(&dest, "fuzzy-plot", "first").unwrap();
        let run = std::panic::catch_unwind(|| {
            OutputFolder::claim(&dest, "fuzzy-plot")
                .unwrap()
                .commit(|d| -> std::io::Result<()> {
                    std::fs::write(d.join("a.txt"), "second")?;
                    panic!("a bug half-way");
                })
        });
        assert!(run.is_err());
        assert_eq!(names(root.path()), ["results"], "no partial, no lock left");
        assert_eq!(
            std::fs::read_to_string(dest.join("a.txt")).unwrap(),
            "first"
        );
        assert!(lock_in_progress().partials.is_empty());
    }

    #[test]
    fn a_folder_spacearm_did_not_write_is_never_replaced() {
        let root = tempfile::tempdir().unwrap();
        let dest = root.path().join("thesis");
        std::fs::create_dir(&dest).unwrap();
        std::fs::write(dest.join("chapter1.tex"), "precious").unwrap();
        let err = write(&dest, "reproduce", "x").unwrap_err().to_string();
        assert!(err.contains("refusing to replace"), "{err}");
        assert_eq!(
            std::fs::read_to_string(dest.join("chapter1.tex")).unwrap(),
            "precious"
        );
        // An empty folder is fine to fill.
        let empty = root.path().join("empty");
        std::fs::create_dir(&empty).unwrap();
        write(&empty, "reproduce", "x").unwrap();
        assert!(empty.join(MARKER).exists());
    }

    #[test]
    fn one_command_never_replaces_another_commands_results() {
        let root = tempfile::tempdir().unwrap();
        let dest = root.path().join("shared");
        write(&dest, "sweep", "sweep results").unwrap();
        let err = write(&dest, "reproduce", "x").unwrap_err().to_string();
        assert!(err.contains("`spacearm sweep`"), "{err}");
        assert_eq!(
            std::fs::read_to_string(dest.join("a.txt")).unwrap(),
            "sweep results"
        );
        // A marker of the first release (no command named) is not replaced either.
        let legacy = root.path().join("legacy");
        std::fs::create_dir(&legacy).unwrap();
        std::fs::write(
            legacy.join(MARKER),
            "Written by spacearm; replaced whole by the next run into this folder.\n",
        )
        .unwrap();
        let err = write(&legacy, "reproduce", "x").unwrap_err().to_string();
        assert!(err.contains("earlier spacearm version"), "{err}");
    }

    #[test]
    fn nothing_is_written_inside_another_commands_results() {
        let root = tempfile::tempdir().unwrap();
        let owner = root.path().join("paper");
        write(&owner, "reproduce", "x").unwrap();
        let inner = owner.join("deep").join("mine");
        let err = write(&inner, "simulate", "y").unwrap_err().to_string();
        assert!(err.contains("inside"), "{err}");
        assert!(!owner.join("deep").exists(), "no folder created on refusal");
        // Inside a folder of the first release (which owned everything under it) is fine.
        let legacy = root.path().join("out");
        std::fs::create_dir(&legacy).unwrap();
        std::fs::write(legacy.join(MARKER), "Written by spacearm; old.\n").unwrap();
        write(&legacy.join("simulate").join("x"), "simulate", "z").unwrap();
    }

    #[cfg(unix)]
    #[test]
    fn a_symbolic_link_into_another_commands_results_is_followed_and_refused() {
        let root = tempfile::tempdir().unwrap();
        let owner = root.path().join("rep");
        write(&owner, "reproduce", "x").unwrap();
        std::fs::create_dir(owner.join("study")).unwrap();
        let link = root.path().join("st");
        std::os::unix::fs::symlink(owner.join("study"), &link).unwrap();
        let err = write(&link.join("x"), "simulate", "y")
            .unwrap_err()
            .to_string();
        assert!(err.contains("inside") && err.contains("reproduce"), "{err}");
        assert!(!owner.join("study").join("x").exists());
    }

    #[cfg(unix)]
    #[test]
    fn a_link_to_an_earlier_result_has_its_target_replaced_and_stays_a_link() {
        let root = tempfile::tempdir().unwrap();
        let target = root.path().join("run-1");
        write(&target, "simulate", "first").unwrap();
        let link = root.path().join("latest");
        std::os::unix::fs::symlink("run-1", &link).unwrap();
        write(&link, "simulate", "second").unwrap();
        assert!(
            std::fs::symlink_metadata(&link)
                .unwrap()
                .file_type()
                .is_symlink()
        );
        assert_eq!(std::fs::read_link(&link).unwrap(), Path::new("run-1"));
        assert_eq!(
            std::fs::read_to_string(target.join("a.txt")).unwrap(),
            "second"
        );
        assert_eq!(
            names(root.path()),
            ["latest", "run-1"],
            "nothing beside them"
        );
        // `latest/` (a trailing slash) is the same link.
        write(&root.path().join("latest/"), "simulate", "third").unwrap();
        assert_eq!(
            std::fs::read_to_string(target.join("a.txt")).unwrap(),
            "third"
        );
        assert_eq!(names(root.path()), ["latest", "run-1"]);
        // A link to another command's results is refused as that folder is.
        let other = root.path().join("sweep-run");
        write(&other, "sweep", "x").unwrap();
        let to_other = root.path().join("to-sweep");
        std::os::unix::fs::symlink(&other, &to_other).unwrap();
        let err = write(&to_other, "simulate", "y").unwrap_err().to_string();
        assert!(err.contains("`spacearm sweep`"), "{err}");
    }

    #[cfg(unix)]
    #[test]
    fn a_link_that_leads_nowhere_is_refused_at_the_claim() {
        let root = tempfile::tempdir().unwrap();
        let dangling = root.path().join("dangling");
        std::os::unix::fs::symlink("gone", &dangling).unwrap();
        let err = OutputFolder::claim(&dangling, "simulate")
            .err()
            .unwrap()
            .to_string();
        assert!(
            err.contains("symbolic link to gone, which does not exist"),
            "{err}"
        );
        let (a, b) = (root.path().join("a"), root.path().join("b"));
        std::os::unix::fs::symlink("b", &a).unwrap();
        std::os::unix::fs::symlink("a", &b).unwrap();
        let err = OutputFolder::claim(&a, "simulate")
            .err()
            .unwrap()
            .to_string();
        assert!(err.contains("symbolic link that leads nowhere"), "{err}");
        assert_eq!(
            names(root.path()),
            ["a", "b", "dangling"],
            "no lock, nothing created"
        );
    }

    #[test]
    fn reproduce_replaces_what_the_python_package_wrote_before_it_shared_this_library() {
        let root = tempfile::tempdir().unwrap();
        let dest = root.path().join("rep");
        write(&dest, "python-reproduce", "old python result").unwrap();
        write(&dest, "reproduce", "new").unwrap();
        let marker = std::fs::read_to_string(dest.join(MARKER)).unwrap();
        assert!(marker.starts_with("spacearm reproduce\n"), "{marker}");
        // ...and nothing else does.
        write(&dest, "python-reproduce", "x").unwrap_err();
    }

    #[test]
    fn a_second_run_into_the_same_folder_is_refused_while_the_first_holds_it() {
        let root = tempfile::tempdir().unwrap();
        let dest = root.path().join("busy");
        let first = OutputFolder::claim(&dest, "sweep").unwrap();
        let err = OutputFolder::claim(&dest, "sweep")
            .err()
            .unwrap()
            .to_string();
        assert!(
            err.contains("being written by another spacearm run"),
            "{err}"
        );
        assert!(err.contains(&std::process::id().to_string()), "{err}");
        // Another destination in the same parent is independent.
        write(&root.path().join("other"), "sweep", "x").unwrap();
        first
            .commit(|d| std::fs::write(d.join("a.txt"), "first"))
            .unwrap();
        // Released: the lock file is gone and the next run proceeds.
        assert_eq!(names(root.path()), ["busy", "other"]);
        write(&dest, "sweep", "second").unwrap();
        assert_eq!(
            std::fs::read_to_string(dest.join("a.txt")).unwrap(),
            "second"
        );
    }

    #[test]
    fn leftovers_of_killed_runs_are_removed_and_a_missing_result_restored() {
        let root = tempfile::tempdir().unwrap();
        let dest = root.path().join("res");
        write(&dest, "tune", "kept").unwrap();
        // A run killed while filling, and one killed between the two renames of the fallback
        // (its previous result moved aside, the destination missing).
        let partial = root.path().join(".res.partial-4242");
        std::fs::create_dir(&partial).unwrap();
        std::fs::write(partial.join("half.txt"), "half").unwrap();
        std::fs::rename(&dest, root.path().join(".res.previous-4243")).unwrap();
        // Names that merely start alike belong to other destinations and stay.
        let other = root.path().join(".res.partial-12.partial-13");
        std::fs::create_dir(&other).unwrap();
        let claim = OutputFolder::claim(&dest, "tune").unwrap();
        assert_eq!(std::fs::read_to_string(dest.join("a.txt")).unwrap(), "kept");
        drop(claim);
        assert_eq!(names(root.path()), [".res.partial-12.partial-13", "res"]);
    }

    #[test]
    fn the_fallback_swap_leaves_the_new_result_and_no_leftovers() {
        let root = tempfile::tempdir().unwrap();
        let dest = root.path().join("res");
        write(&dest, "tune", "old").unwrap();
        let claim = OutputFolder::claim(&dest, "tune").unwrap();
        let tmp = root.path().join(".res.partial-1");
        std::fs::create_dir(&tmp).unwrap();
        std::fs::write(tmp.join("a.txt"), "new").unwrap();
        claim.swap_by_renames(&tmp).unwrap();
        assert_eq!(std::fs::read_to_string(dest.join("a.txt")).unwrap(), "new");
        // The previous result went to tmp, for the caller to remove.
        assert_eq!(std::fs::read_to_string(tmp.join("a.txt")).unwrap(), "old");
    }

    #[cfg(target_os = "linux")]
    #[test]
    fn exchange_swaps_two_folders_atomically() {
        let root = tempfile::tempdir().unwrap();
        let (a, b) = (root.path().join("a"), root.path().join("b"));
        for (d, t) in [(&a, "A"), (&b, "B")] {
            std::fs::create_dir(d).unwrap();
            std::fs::write(d.join("x"), t).unwrap();
        }
        if exchange(&a, &b).unwrap() {
            assert_eq!(std::fs::read_to_string(a.join("x")).unwrap(), "B");
            assert_eq!(std::fs::read_to_string(b.join("x")).unwrap(), "A");
        }
    }
}
