//! Output folders that never lose a result.
//!
//! A command owns exactly the folder it writes. [`OutputFolder::claim`] checks the destination
//! and takes an advisory lock on it *before* any work is done; [`OutputFolder::commit`] builds
//! the new results in a hidden sibling (`.NAME.partial-PID`) and swaps it into place in one
//! atomic step (Linux `renameat2(RENAME_EXCHANGE)`; elsewhere, or where the file system refuses,
//! two renames whose interruption the next run repairs). The rules:
//!
//! - a folder is replaced only by the command that wrote it (its `.spacearm-output` marker names
//!   the command); a non-empty folder without a marker, or with another command's marker, is
//!   refused, and so is a destination inside another command's folder (that command would
//!   delete it on its next run);
//! - while one run holds the lock (`.NAME.lock` beside the folder, removed when the run ends),
//!   a second run into the same folder is refused at once with a clear message;
//! - SIGINT, SIGTERM and SIGHUP remove the partial folder of the run before it exits; after a
//!   SIGKILL the next run into the same folder removes what was left, and restores the previous
//!   result if the kill fell between the two renames of the fallback.

use std::fs::File;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use anyhow::{Context, bail};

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
    pub fn claim(dest: &Path, command: &'static str) -> anyhow::Result<Self> {
        let name = dest
            .file_name()
            .filter(|n| !n.is_empty())
            .with_context(|| format!("output folder {} has no name", dest.display()))?
            .to_string_lossy()
            .into_owned();
        if name == "." || name == ".." {
            bail!(
                "output folder {}: give a folder name, not {name}",
                dest.display()
            );
        }
        let parent = match dest.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        check_destination(dest, command)?;
        check_ancestors(&parent, dest)?;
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
        claim.lock = Some(claim.take_lock()?);
        lock_in_progress().locks.push(claim.lock_path.clone());
        claim.recover()?;
        // Checked again under the lock: a run that finished meanwhile may have written it.
        check_destination(dest, command)?;
        Ok(claim)
    }

    fn take_lock(&self) -> anyhow::Result<File> {
        loop {
            let file = std::fs::OpenOptions::new()
                .create(true)
                .truncate(false)
                .read(true)
                .write(true)
                .open(&self.lock_path)
                .with_context(|| format!("cannot create {}", self.lock_path.display()))?;
            match file.try_lock() {
                Ok(()) => {}
                Err(std::fs::TryLockError::WouldBlock) => {
                    let pid = std::fs::read_to_string(&self.lock_path).unwrap_or_default();
                    let who = match pid.trim() {
                        "" => String::new(),
                        p => format!(" (process {p})"),
                    };
                    bail!(
                        "{} is being written by another spacearm run{who}; wait for it to finish or choose another output folder",
                        self.dest.display()
                    );
                }
                Err(std::fs::TryLockError::Error(e)) => {
                    return Err(e)
                        .with_context(|| format!("cannot lock {}", self.lock_path.display()));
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
    fn leftovers(&self) -> anyhow::Result<(Vec<PathBuf>, Vec<PathBuf>)> {
        let (mut partial, mut previous) = (Vec::new(), Vec::new());
        let partial_prefix = format!(".{}.partial-", self.name);
        let previous_prefix = format!(".{}.previous-", self.name);
        let entries = std::fs::read_dir(&self.parent)
            .with_context(|| format!("cannot read {}", self.parent.display()))?;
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
    fn recover(&self) -> anyhow::Result<()> {
        let (partial, mut previous) = self.leftovers()?;
        if !self.dest.exists() && !previous.is_empty() {
            previous.sort_by_key(|p| std::fs::metadata(p).and_then(|m| m.modified()).ok());
            if let Some(newest) = previous.pop() {
                std::fs::rename(&newest, &self.dest).with_context(|| {
                    format!(
                        "cannot restore the previous results of {} left by an interrupted run",
                        self.dest.display()
                    )
                })?;
            }
        }
        for p in partial.iter().chain(&previous) {
            std::fs::remove_dir_all(p).with_context(|| {
                format!("cannot remove {}, left by an interrupted run", p.display())
            })?;
        }
        Ok(())
    }

    /// Fill a new folder with `fill`, then swap it into place. On error the destination is left
    /// as it was, and messages name the destination, never the hidden partial folder.
    pub fn commit(mut self, fill: impl FnOnce(&Path) -> anyhow::Result<()>) -> anyhow::Result<()> {
        let pid = std::process::id();
        let tmp = self.parent.join(format!(".{}.partial-{pid}", self.name));
        let _ = std::fs::remove_dir_all(&tmp);
        std::fs::create_dir(&tmp)
            .with_context(|| format!("cannot create a folder beside {}", self.dest.display()))?;
        lock_in_progress().partials.push(tmp.clone());
        let filled = fill(&tmp).and_then(|()| {
            std::fs::write(
                tmp.join(MARKER),
                format!(
                    "spacearm {0}\nWritten by `spacearm {0}`; the next `spacearm {0}` into this folder replaces it whole.\n",
                    self.command
                ),
            )
            .context("cannot write the output marker")
        });
        let result = filled.and_then(|()| self.swap_in(&tmp));
        let mut list = lock_in_progress();
        list.partials.retain(|p| p != &tmp);
        let _ = std::fs::remove_dir_all(&tmp);
        drop(list);
        if result.is_ok() {
            self.created.clear();
        }
        result.map_err(|e| {
            let text = format!("{e:#}");
            anyhow::anyhow!(
                "{}",
                text.replace(&tmp.display().to_string(), &self.dest.display().to_string())
            )
        })
    }

    /// Put `tmp` at the destination; afterwards `tmp` holds the previous results (or nothing).
    fn swap_in(&self, tmp: &Path) -> anyhow::Result<()> {
        let _signals_wait = lock_in_progress();
        if self.dest.is_dir() {
            if exchange(tmp, &self.dest)? {
                return Ok(());
            }
            // No atomic exchange here: two renames; a kill between them is repaired by `recover`.
            let old = self
                .parent
                .join(format!(".{}.previous-{}", self.name, std::process::id()));
            std::fs::rename(&self.dest, &old).with_context(|| {
                format!("cannot move the previous {} aside", self.dest.display())
            })?;
            if let Err(e) = std::fs::rename(tmp, &self.dest) {
                let _ = std::fs::rename(&old, &self.dest);
                return Err(e).with_context(|| {
                    format!("cannot move the new results into {}", self.dest.display())
                });
            }
            std::fs::rename(&old, tmp).or_else(|_| std::fs::remove_dir_all(&old))?;
            return Ok(());
        }
        std::fs::rename(tmp, &self.dest)
            .with_context(|| format!("cannot move the new results into {}", self.dest.display()))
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

/// A result folder may be replaced only by the command that wrote it.
fn check_destination(dest: &Path, command: &str) -> anyhow::Result<()> {
    if dest.exists() && !dest.is_dir() {
        bail!("output {} exists and is not a folder", dest.display());
    }
    if !dest.is_dir() {
        return Ok(());
    }
    match read_owner(dest) {
        Some(Owner::Command(c)) if c == command => Ok(()),
        Some(Owner::Command(c)) => bail!(
            "refusing to replace {}: it holds the results of `spacearm {c}`, and `spacearm {command}` replaces only its own; choose another output folder",
            dest.display()
        ),
        Some(Owner::Legacy) => bail!(
            "refusing to replace {}: it was written by an earlier spacearm version, which kept several commands' results in one folder; move it away or remove it",
            dest.display()
        ),
        None => {
            let empty = std::fs::read_dir(dest)
                .with_context(|| format!("cannot read {}", dest.display()))?
                .next()
                .is_none();
            if empty {
                Ok(())
            } else {
                bail!(
                    "refusing to replace {}: it is not empty and was not written by spacearm (no {MARKER} in it); choose another output folder",
                    dest.display()
                )
            }
        }
    }
}

/// A folder inside another run's results would be deleted when that run is repeated.
fn check_ancestors(parent: &Path, dest: &Path) -> anyhow::Result<()> {
    let abs = std::path::absolute(parent).unwrap_or_else(|_| parent.to_path_buf());
    for dir in abs.ancestors() {
        if let Some(Owner::Command(c)) = read_owner(dir) {
            bail!(
                "refusing to write {} inside {}, the results of `spacearm {c}`, which its next run replaces whole; choose an output folder outside it",
                dest.display(),
                dir.display()
            );
        }
    }
    Ok(())
}

/// Create `dir` and its missing parents; returns those created, outermost first.
fn create_parents(dir: &Path) -> anyhow::Result<Vec<PathBuf>> {
    let missing: Vec<PathBuf> = dir
        .ancestors()
        .take_while(|d| !d.as_os_str().is_empty() && !d.exists())
        .map(Path::to_path_buf)
        .collect();
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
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
fn exchange(a: &Path, b: &Path) -> anyhow::Result<bool> {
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
        _ => Err(err).with_context(|| format!("cannot move the new results into {}", b.display())),
    }
}

#[cfg(not(target_os = "linux"))]
fn exchange(_: &Path, _: &Path) -> anyhow::Result<bool> {
    Ok(false)
}

/// Where a command writes by default: `out/<command>/<name>`, so that no command's results
/// sit inside another's.
pub fn default_dest(command: &str, name: &str) -> PathBuf {
    PathBuf::from("out").join(command).join(name)
}
