//! Nothing is lost: a command writes only its own folder, never outside it, never over
//! another command's results, and a failed, refused or killed run leaves earlier results as
//! they were.

use crate::common;

use std::path::Path;

use common::{repo, spacearm_in, tree};

/// A scratch folder with the repository's examples and presets beside it, as in a checkout.
fn workspace() -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    // The URDF examples name the shipped models relative to themselves.
    for sub in ["examples", "presets", "crates/spatial/models"] {
        let dest = dir.path().join(sub);
        std::fs::create_dir_all(&dest).unwrap();
        for e in std::fs::read_dir(repo().join(sub)).unwrap().flatten() {
            std::fs::copy(e.path(), dest.join(e.file_name())).unwrap();
        }
    }
    dir
}

fn scenario_named(dir: &Path, file: &str, name: &str) -> String {
    let text = std::fs::read_to_string(repo().join("examples/pid-ground.toml")).unwrap();
    let text = format!(
        "name = {name:?}\n{}",
        text.replace("name = \"pid-ground\"\n", "")
    );
    std::fs::write(dir.join(file), text).unwrap();
    file.to_string()
}

#[test]
fn a_scenario_name_is_a_label_never_a_path() {
    let ws = workspace();
    let dir = ws.path();
    let victim = dir.join("victim.csv");
    std::fs::write(&victim, "precious").unwrap();
    let before = tree(dir);
    for name in [
        dir.join("victim").display().to_string(),
        "../evil".into(),
        "moon/test1".into(),
        String::new(),
        ".hidden".into(),
        "a".repeat(65),
    ] {
        let file = scenario_named(dir, "named.toml", &name);
        for args in [
            vec!["simulate", file.as_str(), "--no-plots"],
            vec![
                "sweep",
                file.as_str(),
                "--vary",
                "plant.g=1,2",
                "--no-plots",
            ],
            vec![
                "tune",
                file.as_str(),
                "--param",
                "controller.kp=1..9",
                "--iterations",
                "1",
            ],
        ] {
            let (code, _, err) = spacearm_in(dir, &args);
            assert_eq!(code, 2, "{name:?} {args:?}: {err}");
            assert!(err.contains("name"), "{name:?}: {err}");
            assert_eq!(err.trim().lines().count(), 1, "{err}");
        }
    }
    std::fs::remove_file(dir.join("named.toml")).unwrap();
    assert_eq!(tree(dir), before, "nothing written anywhere");
    assert_eq!(std::fs::read_to_string(&victim).unwrap(), "precious");
    assert!(!dir.join("../evil.csv").exists());
}

/// The `spacearm` commands of the README's shell blocks, continuation lines joined, comments
/// and pipelines left out, long tuning runs shortened. No quoted word holds a space.
fn readme_commands() -> Vec<Vec<String>> {
    let text = std::fs::read_to_string(repo().join("README.md")).unwrap();
    let mut commands = Vec::new();
    let mut in_sh = false;
    let mut pending = String::new();
    for line in text.lines() {
        if line.starts_with("```") {
            in_sh = line == "```sh";
            continue;
        }
        if !in_sh {
            continue;
        }
        pending.push_str(line.trim_end_matches('\\'));
        pending.push(' ');
        if line.ends_with('\\') {
            continue;
        }
        let command = std::mem::take(&mut pending);
        let command = command.split(" #").next().unwrap().trim().to_string();
        let command = command
            .strip_prefix("cargo run --release -- ")
            .map(|c| format!("spacearm {c}"))
            .unwrap_or(command);
        if !command.starts_with("spacearm ") || command.contains('|') {
            continue;
        }
        // Words split at spaces; quotes around one word (for the shell's globbing of `[1]`)
        // dropped, as the shell would.
        let mut words: Vec<String> = command
            .split_whitespace()
            .skip(1)
            .map(|w| w.trim_matches('\'').to_string())
            .collect();
        if let Some(i) = words.iter().position(|w| w == "--iterations") {
            words[i + 1] = "2".into();
        }
        commands.push(words);
    }
    commands
}

/// Folders holding a spacearm result, with the command their marker names.
fn results(dir: &Path) -> Vec<(String, String)> {
    let mut v: Vec<(String, String)> = tree(dir)
        .into_iter()
        .filter(|f| f.ends_with(".spacearm-output"))
        .map(|f| {
            let marker = std::fs::read_to_string(dir.join(&f)).unwrap();
            let folder = f.trim_end_matches(".spacearm-output").trim_end_matches('/');
            (
                folder.to_string(),
                marker.lines().next().unwrap().to_string(),
            )
        })
        .collect();
    v.sort();
    v
}

#[test]
fn the_readme_commands_in_sequence_keep_every_commands_results() {
    let ws = workspace();
    let dir = ws.path();
    let commands = readme_commands();
    let kinds: Vec<&str> = commands.iter().map(|c| c[0].as_str()).collect();
    for kind in [
        "reproduce",
        "simulate",
        "sweep",
        "tune",
        "fuzzy",
        "dynamics",
    ] {
        assert!(
            kinds.contains(&kind),
            "the README shows no {kind}: {kinds:?}"
        );
    }
    let mut seen: Vec<(String, String)> = Vec::new();
    // The README's sequence, then the reproduce again that used to delete everything else.
    let reproduce = commands
        .iter()
        .find(|c| c[0] == "reproduce")
        .unwrap()
        .clone();
    for words in commands.iter().chain([&reproduce]) {
        let args: Vec<&str> = words.iter().map(String::as_str).collect();
        let (code, _, err) = spacearm_in(dir, &args);
        assert_eq!(code, 0, "spacearm {}: {err}", words.join(" "));
        let now = results(dir);
        for r in &seen {
            assert!(
                now.contains(r),
                "spacearm {} removed {r:?}",
                words.join(" ")
            );
        }
        seen = now;
    }
    let owners: Vec<&str> = seen.iter().map(|(_, c)| c.as_str()).collect();
    for kind in ["reproduce", "simulate", "sweep", "tune", "fuzzy-plot"] {
        assert!(
            owners.contains(&format!("spacearm {kind}").as_str()),
            "{seen:?}"
        );
    }
    // Every result folder is a separate folder: none lies inside another.
    for (a, _) in &seen {
        for (b, _) in &seen {
            assert!(a == b || !a.starts_with(&format!("{b}/")), "{a} inside {b}");
        }
    }
    assert!(
        tree(&dir.join("out")).iter().all(|f| !f
            .split('/')
            .any(|p| p.contains(".partial-") || p.ends_with(".lock"))),
        "no hidden leftovers"
    );
}

#[test]
fn the_scenario_reproduce_writes_runs_again_with_simulate_to_the_same_bytes() {
    let dir = tempfile::tempdir().unwrap();
    let (code, _, err) = spacearm_in(dir.path(), &["reproduce", "--no-plots"]);
    assert_eq!(code, 0, "{err}");
    for case in [
        "fig09-pid-ground",
        "fig13-fuzzy-space",
        "beyond-release-adaptive",
    ] {
        let case_dir = dir.path().join("out/reproduce").join(case);
        let scenario = case_dir.join("scenario.toml");
        let (code, _, err) = spacearm_in(
            dir.path(),
            &["simulate", scenario.to_str().unwrap(), "--no-plots"],
        );
        assert_eq!(code, 0, "{case}: {err}");
        let csv = format!("{case}.csv");
        assert_eq!(
            std::fs::read(dir.path().join("out/simulate").join(case).join(&csv)).unwrap(),
            std::fs::read(case_dir.join(&csv)).unwrap(),
            "{case}: the resolved scenario reproduces the run"
        );
    }
}

#[test]
fn a_destination_that_must_be_refused_is_refused_before_any_work() {
    let dir = tempfile::tempdir().unwrap();
    let mine = dir.path().join("thesis");
    std::fs::create_dir(&mine).unwrap();
    std::fs::write(mine.join("chapter1.tex"), "precious").unwrap();
    let (code, _, err) = spacearm_in(dir.path(), &["reproduce", "--out", "thesis"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("refusing to replace"), "{err}");
    // Not one case ran: reproduce reports each finished case on stderr.
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    assert_eq!(tree(dir.path()), ["thesis/chapter1.tex"]);
    // The same for sweep and tune, into a folder another command wrote.
    let (code, _, err) = spacearm_in(dir.path(), &["reproduce", "--no-plots", "--out", "paper"]);
    assert_eq!(code, 0, "{err}");
    let before = tree(dir.path());
    let pid = repo().join("examples/pid-ground.toml");
    for args in [
        vec![
            "sweep",
            pid.to_str().unwrap(),
            "--vary",
            "plant.g=1,2",
            "--out",
            "paper",
        ],
        vec![
            "tune",
            pid.to_str().unwrap(),
            "--param",
            "controller.kp=1..9",
            "--out",
            "paper",
        ],
        vec![
            "simulate",
            pid.to_str().unwrap(),
            "--out",
            "paper/fig09-pid-ground",
        ],
    ] {
        let (code, _, err) = spacearm_in(dir.path(), &args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "{err}");
        assert!(err.contains("spacearm reproduce"), "{err}");
    }
    assert_eq!(tree(dir.path()), before);
}

/// Hidden entries (partial folders, lock files) in `dir`.
fn hidden(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with('.'))
        .collect()
}

/// Start `spacearm ARGS` in `dir`, interrupt it with `signal` at some point, and wait for it.
/// `when`: milliseconds after the start, or after its partial folder appears when `after_partial`.
#[cfg(unix)]
fn interrupt(dir: &Path, args: &[&str], signal: i32, when: u64, after_partial: bool) {
    use std::time::{Duration, Instant};
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_spacearm"))
        .current_dir(dir)
        .args(args)
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let partial = format!(".res.partial-{}", child.id());
    let start = Instant::now();
    if after_partial {
        while !dir.join(&partial).exists() && child.try_wait().unwrap().is_none() {
            assert!(
                start.elapsed() < Duration::from_secs(60),
                "no partial folder"
            );
            std::thread::sleep(Duration::from_millis(1));
        }
    }
    std::thread::sleep(Duration::from_millis(when));
    // SAFETY: signalling a child we started and have not reaped.
    unsafe { libc::kill(child.id() as i32, signal) };
    let status = child.wait().unwrap();
    if signal != libc::SIGKILL && status.code().is_some_and(|c| c != 0) {
        // The handler's exit: 128 + the signal (0 if the run finished first).
        assert_eq!(status.code(), Some(128 + signal), "{status:?}");
    }
}

/// Kill `spacearm ARGS --out res` at many points; `res` must always be a whole result, the
/// earlier one or the new one, and a later run must leave no hidden leftovers.
#[cfg(unix)]
fn survives_kills(first: &[&str], again: &[&str]) {
    let ws = workspace();
    let dir = ws.path();
    let run = |args: &[&str]| {
        let (code, _, err) = spacearm_in(dir, args);
        assert_eq!(code, 0, "{args:?}: {err}");
    };
    // The two complete results the destination may hold.
    run(&[again, &["--out", "whole"]].concat());
    let whole_new = tree(&dir.join("whole"));
    std::fs::remove_dir_all(dir.join("whole")).unwrap();
    run(&[first, &["--out", "res"]].concat());
    let whole_old = tree(&dir.join("res"));
    assert_ne!(whole_old, whole_new, "the two runs must be told apart");
    let args = [again, &["--out", "res"]].concat();
    // Kill points drawn at random (the seed is printed with any failure): the first half any
    // time from the start, the second half once the partial folder exists (during the writing
    // and the swap).
    let seed = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(1, |d| d.as_nanos() as u64)
        | 1;
    let mut state = seed;
    let mut draw = |below: u64| {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        state % below
    };
    for i in 0..9u64 {
        let signal = [libc::SIGKILL, libc::SIGINT, libc::SIGTERM][(i % 3) as usize];
        let after_partial = i >= 4;
        let when = if after_partial { draw(200) } else { draw(2000) };
        let before = hidden(dir);
        interrupt(dir, &args, signal, when, after_partial);
        let now = tree(&dir.join("res"));
        assert!(
            now == whole_old || now == whole_new,
            "kill {i} (signal {signal} after {when} ms, seed {seed}): res is neither result ({} files)",
            now.len()
        );
        let summary = std::fs::read_to_string(dir.join("res/summary.json")).unwrap();
        serde_json::from_str::<serde_json::Value>(&summary).unwrap();
        if signal != libc::SIGKILL {
            // The handler removes what its run made; what an earlier SIGKILL left may stay if
            // the signal came before this run claimed the destination (and cleaned it).
            let after = hidden(dir);
            assert!(
                after.iter().all(|h| before.contains(h)),
                "kill {i} (signal {signal} after {when} ms, seed {seed}): left {after:?}, before {before:?}"
            );
        }
    }
    run(&args);
    assert_eq!(tree(&dir.join("res")), whole_new);
    assert_eq!(
        hidden(dir),
        Vec::<String>::new(),
        "the next run removes leftovers"
    );
}

#[cfg(unix)]
#[test]
fn reproduce_killed_anywhere_leaves_the_earlier_result_or_the_new_one() {
    survives_kills(&["reproduce", "--no-plots"], &["reproduce"]);
}

#[cfg(unix)]
#[test]
fn sweep_killed_anywhere_leaves_the_earlier_result_or_the_new_one() {
    let kp = "controller.kp=100,120,140,160,180,200,220,240,260,280,300,320";
    let base = ["sweep", "examples/fuzzy-space.toml", "--vary", kp];
    survives_kills(&[&base[..], &["--no-plots"]].concat(), &base);
}

/// Two processes into one destination: while the first holds it, the second is refused at
/// once, naming the other run, and the first completes untouched.
#[cfg(unix)]
#[test]
fn a_second_process_into_a_destination_in_use_is_refused() {
    use std::time::{Duration, Instant};
    let ws = workspace();
    let dir = ws.path();
    let mut first = std::process::Command::new(env!("CARGO_BIN_EXE_spacearm"))
        .current_dir(dir)
        .args(["reproduce", "--out", "res"])
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let lock = dir.join(".res.lock");
    let start = Instant::now();
    // Its process id is written once the lock is held.
    let pid = first.id().to_string();
    while std::fs::read_to_string(&lock).unwrap_or_default() != pid
        && first.try_wait().unwrap().is_none()
    {
        assert!(start.elapsed() < Duration::from_secs(60), "no lock taken");
        std::thread::sleep(Duration::from_millis(1));
    }
    let (code, _, err) = spacearm_in(dir, &["reproduce", "--out", "res"]);
    let status = first.wait().unwrap();
    assert!(status.success(), "{status:?}");
    // The second run came while the first held the lock (the first takes over a second).
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("being written by another spacearm run"),
        "{err}"
    );
    assert!(err.contains(&first.id().to_string()), "{err}");
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    let summary = std::fs::read_to_string(dir.join("res/summary.json")).unwrap();
    serde_json::from_str::<serde_json::Value>(&summary).unwrap();
    assert_eq!(hidden(dir), Vec::<String>::new());
}

/// `fuzzy convert IN OUT` writes only a regular file (or a new one): a FIFO, a device, a
/// folder and the input itself are refused before anything is written; a link to a regular
/// file has that file replaced and stays a link.
#[cfg(unix)]
#[test]
fn convert_writes_only_a_regular_file_and_never_its_input() {
    use std::os::unix::fs::{FileTypeExt, symlink};
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let input = d.join("pid.fis");
    std::fs::copy(repo().join("presets/fuzzy_pid.fis"), &input).unwrap();
    let original = std::fs::read(&input).unwrap();
    let fifo = d.join("pipe.fll");
    let c = std::ffi::CString::new(fifo.to_str().unwrap()).unwrap();
    // SAFETY: a valid NUL-terminated path.
    assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o644) }, 0);
    symlink("pid.fis", d.join("soft.fis")).unwrap();
    std::fs::hard_link(&input, d.join("hard.fis")).unwrap();
    symlink("missing.fll", d.join("dangling.fll")).unwrap();
    std::fs::create_dir(d.join("folder.fll")).unwrap();
    for (out, why) in [
        ("pipe.fll", "a FIFO, not a regular file"),
        ("pid.fis", "is the input"),
        ("./pid.fis", "is the input"),
        ("soft.fis", "is the input"),
        ("hard.fis", "is the input"),
        (
            "dangling.fll",
            "symbolic link to missing.fll, which does not exist",
        ),
        ("folder.fll", "a folder, not a regular file"),
    ] {
        let (code, _, err) = spacearm_in(d, &["fuzzy", "convert", "pid.fis", out]);
        assert_eq!(code, 2, "{out}: {err}");
        assert!(
            err.contains(why) && err.contains("refusing to write"),
            "{out}: {err}"
        );
        assert_eq!(err.trim().lines().count(), 1, "{err}");
    }
    assert!(
        std::fs::symlink_metadata(&fifo)
            .unwrap()
            .file_type()
            .is_fifo()
    );
    assert_eq!(std::fs::read(&input).unwrap(), original);
    assert!(!d.join("missing.fll").exists());
    // A link to an earlier conversion: the file it names is replaced, the link stays.
    std::fs::write(d.join("old.fll"), "earlier conversion").unwrap();
    symlink("old.fll", d.join("latest.fll")).unwrap();
    let (code, _, err) = spacearm_in(d, &["fuzzy", "convert", "pid.fis", "latest.fll"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        std::fs::symlink_metadata(d.join("latest.fll"))
            .unwrap()
            .file_type()
            .is_symlink()
    );
    let text = std::fs::read_to_string(d.join("old.fll")).unwrap();
    assert!(text.starts_with("Engine:"), "{text}");
    assert_eq!(hidden(d), Vec::<String>::new(), "no partial file left");
}

/// `--out` naming a symbolic link: the folder it leads to is replaced and the link stays; a
/// link to nothing is refused before the run.
#[cfg(unix)]
#[test]
fn an_out_link_has_its_target_replaced_and_a_dangling_one_is_refused_first() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let pid = repo().join("examples/pid-ground.toml");
    let pid = pid.to_str().unwrap();
    let run = |out: &str| spacearm_in(d, &["simulate", pid, "--no-plots", "--out", out]);
    let (code, _, err) = run("run-1");
    assert_eq!(code, 0, "{err}");
    // A file of the earlier run that the next one does not write: gone when its folder is
    // replaced whole.
    std::fs::write(d.join("run-1/stale.txt"), "from before").unwrap();
    std::os::unix::fs::symlink("run-1", d.join("latest")).unwrap();
    let (code, _, err) = run("latest");
    assert_eq!(code, 0, "{err}");
    let link = std::fs::symlink_metadata(d.join("latest")).unwrap();
    assert!(link.file_type().is_symlink(), "the link is still a link");
    assert!(
        !d.join("run-1/stale.txt").exists(),
        "the link's target was replaced"
    );
    assert!(d.join("run-1/pid-ground.csv").exists());
    assert_eq!(hidden(d), Vec::<String>::new());
    // Dangling, and a loop: refused at once, naming the link, nothing created.
    std::os::unix::fs::symlink("nowhere", d.join("dangling")).unwrap();
    std::os::unix::fs::symlink("loop-b", d.join("loop-a")).unwrap();
    std::os::unix::fs::symlink("loop-a", d.join("loop-b")).unwrap();
    let listing = tree(d);
    for (out, why) in [
        ("dangling", "symbolic link to nowhere, which does not exist"),
        ("loop-a", "symbolic link that leads nowhere"),
    ] {
        let (code, _, err) = run(out);
        assert_eq!(code, 2, "{err}");
        assert!(err.contains(why), "{err}");
        assert_eq!(err.trim().lines().count(), 1, "{err}");
    }
    assert_eq!(tree(d), listing);
    assert!(!d.join("nowhere").exists());
}
