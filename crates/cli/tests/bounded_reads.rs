//! Every input file of every command is read through one bounded reader: a 1 GiB file (sparse,
//! so made in no time) is refused from its size before it is read, `/dev/zero` is refused as a
//! device, and a pipe or standard input fed without end is read only to its kind's bound.
//! Each refusal is one line naming the file and the bound, exit code 2.

use crate::common;

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use common::{repo, spacearm};

fn sparse(dir: &Path, name: &str) -> String {
    let path = dir.join(name);
    std::fs::File::create(&path)
        .unwrap()
        .set_len(1 << 30)
        .unwrap();
    path.display().to_string()
}

/// `spacearm args` (with `FILE` replaced by `file`) fails with one line holding `says` and
/// the file's name.
fn refused(args: &[&str], file: &str, says: &str) {
    let args: Vec<String> = args.iter().map(|a| a.replace("FILE", file)).collect();
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let (code, out, err) = spacearm(&args);
    assert_eq!(code, 2, "{args:?}: {out}{err}");
    assert_eq!(err.lines().count(), 1, "{args:?}: {err}");
    assert!(err.contains(file) && err.contains(says), "{args:?}: {err}");
}

/// Every command's own input files: size and device refused for each.
#[test]
fn every_input_file_is_refused_by_its_size_or_as_a_device() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out").display().to_string();
    let fis = repo().join("presets/fuzzy_pid.fis").display().to_string();
    let fuzzy = "more than the 33554432 accepted for a fuzzy system";
    let toml = "more than the 4194304 accepted for a TOML file";
    let cases: Vec<(&str, Vec<&str>, &str)> = vec![
        (
            "big.urdf",
            vec![
                "dynamics", "--base", "fixed", "--model", "FILE", "--q", "--qd",
            ],
            "more than the 16777216 accepted for a URDF",
        ),
        (
            "big.toml",
            vec![
                "dynamics", "--base", "fixed", "--model", "FILE", "--q", "0", "--qd", "0",
            ],
            toml,
        ),
        ("big.toml", vec!["simulate", "FILE", "--out", &out], toml),
        (
            "big.toml",
            vec!["sweep", "FILE", "--vary", "plant.g=1,2", "--out", &out],
            toml,
        ),
        (
            "big.toml",
            vec![
                "tune",
                "FILE",
                "--param",
                "controller.kp=1..2",
                "--out",
                &out,
            ],
            toml,
        ),
        (
            "big.fis",
            vec!["fuzzy", "eval", "FILE", "--format", "fis"],
            fuzzy,
        ),
        (
            "big.fis",
            vec!["fuzzy", "plot", "FILE", "--format", "fis", "--out", &out],
            fuzzy,
        ),
        (
            "big.fis",
            vec![
                "fuzzy", "convert", "FILE", &out, "--from", "fis", "--to", "fll",
            ],
            fuzzy,
        ),
        (
            "rows.csv",
            vec!["fuzzy", "eval", &fis, "--inputs", "FILE"],
            "more than the 268435456 accepted for input rows",
        ),
    ];
    for (name, args, says) in &cases {
        let big = sparse(dir.path(), name);
        refused(args, &big, says);
        refused(args, "/dev/zero", "not a regular file or a pipe");
    }
    assert!(!Path::new(&out).exists(), "a refused read wrote results");
}

/// The files a scenario names, through `simulate`: the error names the key too.
#[test]
fn the_files_a_scenario_names_are_bounded_through_the_command() {
    let dir = tempfile::tempdir().unwrap();
    let big = sparse(dir.path(), "big.urdf");
    for (model, says) in [
        (big.as_str(), "more than the 16777216 accepted for a URDF"),
        ("/dev/zero", "not a regular file or a pipe"),
    ] {
        let scenario = dir.path().join("s.toml");
        std::fs::write(
            &scenario,
            format!(
                "[plant]\nmodel = \"{model}\"\nbase = \"fixed\"\n[controller]\nkind = \"pid\"\n"
            ),
        )
        .unwrap();
        let (code, _, err) = spacearm(&[
            "simulate",
            scenario.to_str().unwrap(),
            "--out",
            dir.path().join("out").to_str().unwrap(),
        ]);
        assert_eq!(code, 2, "{err}");
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(
            err.contains("key plant.model") && err.contains(model) && err.contains(says),
            "{err}"
        );
    }
}

/// The writing end of `fifo`, once a reader has opened it, or `None` when `gone` says the
/// reader will not come (opened without blocking, so a reader that failed first cannot hang
/// the test).
#[cfg(unix)]
fn writer_of(fifo: &Path, gone: &AtomicBool) -> Option<std::fs::File> {
    use std::os::fd::AsRawFd;
    use std::os::unix::fs::OpenOptionsExt;
    loop {
        let opened = std::fs::OpenOptions::new()
            .write(true)
            .custom_flags(libc::O_NONBLOCK)
            .open(fifo);
        if let Ok(f) = opened {
            // Blocking writes from now on: a full pipe waits for the reader.
            // SAFETY: fcntl on a descriptor this function owns, with flags it read from it.
            unsafe {
                let flags = libc::fcntl(f.as_raw_fd(), libc::F_GETFL);
                libc::fcntl(f.as_raw_fd(), libc::F_SETFL, flags & !libc::O_NONBLOCK);
            }
            return Some(f);
        }
        if gone.load(Ordering::Relaxed) {
            return None;
        }
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
}

/// Run `spacearm args` with spaces written without end to its standard input, or to `fifo`,
/// until it closes its end: exit code and standard error.
#[cfg(unix)]
fn fed_without_end(args: &[&str], fifo: Option<&Path>) -> (i32, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_spacearm"))
        .args(args)
        .stdin(if fifo.is_some() {
            Stdio::null()
        } else {
            Stdio::piped()
        })
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let gone = Arc::new(AtomicBool::new(false));
    let stdin = child.stdin.take();
    let (fifo, flag) = (fifo.map(Path::to_path_buf), gone.clone());
    let writer = std::thread::spawn(move || {
        let sink: Option<Box<dyn Write>> = match (stdin, fifo) {
            (Some(s), _) => Some(Box::new(s)),
            (None, Some(f)) => writer_of(&f, &flag).map(|w| Box::new(w) as Box<dyn Write>),
            (None, None) => None,
        };
        let block = vec![b' '; 1 << 16];
        if let Some(mut sink) = sink {
            // Ends when the reader closes its end (a broken pipe).
            while sink.write_all(&block).is_ok() {}
        }
    });
    let out = child.wait_with_output().unwrap();
    gone.store(true, Ordering::Relaxed);
    writer.join().unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// Standard input (`--inputs -`) and a named pipe as the model: read to the bound plus one
/// byte, then refused, however much more the writer has.
#[cfg(unix)]
#[test]
fn standard_input_and_pipes_are_read_only_to_their_bound() {
    let fis = repo().join("presets/fuzzy_pid.fis");
    let (code, err) = fed_without_end(
        &["fuzzy", "eval", fis.to_str().unwrap(), "--inputs", "-"],
        None,
    );
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("<stdin>: more than the 268435456 bytes accepted for input rows"),
        "{err}"
    );
    let dir = tempfile::tempdir().unwrap();
    let fifo: PathBuf = dir.path().join("model.urdf");
    assert!(
        Command::new("mkfifo")
            .arg(&fifo)
            .status()
            .unwrap()
            .success()
    );
    let (code, err) = fed_without_end(
        &[
            "dynamics",
            "--base",
            "fixed",
            "--model",
            fifo.to_str().unwrap(),
            "--q",
            "--qd",
        ],
        Some(&fifo),
    );
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("more than the 16777216 bytes accepted for a URDF"),
        "{err}"
    );
}
