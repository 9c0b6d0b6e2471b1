//! Bad input gets one line that says where and what was expected: file, line, column and key
//! for scenarios; the argument and its possible values for the command line.

use crate::common;

use common::spacearm;

fn simulate(text: &str) -> String {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bad.toml");
    std::fs::write(&path, text).unwrap();
    let (code, _, err) = spacearm(&["simulate", path.to_str().unwrap(), "--no-plots"]);
    assert_eq!(code, 2, "{err}");
    assert_eq!(err.trim().lines().count(), 1, "one line: {err}");
    assert!(!err.contains(".partial-"), "no internal names: {err}");
    err.replace(&dir.path().display().to_string(), "DIR")
}

const HEAD: &str = "[plant]\nbase = \"fixed\"\n[controller]\nkind = \"pid\"\n";

#[test]
fn a_bad_value_inside_a_table_is_blamed_on_its_own_key_and_line() {
    let err = simulate(&format!(
        "{HEAD}[trajectory]\nkind = \"circle\"\nradius = [0.3]\n"
    ));
    assert!(
        err.contains("bad.toml:7:10: key trajectory.radius"),
        "{err}"
    );
    let err = simulate(&format!(
        "{HEAD}[trajectory]\nkind = \"circle\"\nfrom = [0.3, 0]\n"
    ));
    assert!(
        err.contains("`from` does not apply to kind = \"circle\""),
        "{err}"
    );
    let err = simulate(&format!("{HEAD}[trajectory]\nkind = \"spiral\"\n"));
    assert!(err.contains("key trajectory.kind"), "{err}");
    assert!(
        err.contains("expected one of `circle`, `point-to-point`, `csv`"),
        "{err}"
    );
}

#[test]
fn a_value_out_of_its_domain_carries_line_and_column() {
    let err = simulate(&format!("{HEAD}[simulation]\ndt = -0.01\n"));
    assert!(
        err.contains("bad.toml:6:6: key simulation.dt: got -0.01"),
        "{err}"
    );
    let err = simulate(&format!("{HEAD}[initial]\nq = [0.1, 0.2, 0.3]\n"));
    assert!(err.contains("bad.toml:6:5: key initial.q"), "{err}");
}

#[test]
fn a_keyword_of_the_wrong_type_lists_the_keywords() {
    let err = simulate("[plant]\nbase = 1.0\n[controller]\nkind = \"pid\"\n");
    assert!(err.contains("bad.toml:2:8: key plant.base"), "{err}");
    assert!(err.contains("expected one of \"fixed\", \"free\""), "{err}");
}

#[test]
fn huge_numbers_and_long_fields_are_shortened() {
    let err = simulate(&format!("{HEAD}[simulation]\nduration = 1e300\n"));
    assert!(
        !err.as_bytes()
            .windows(20)
            .any(|w| w.iter().all(u8::is_ascii_digit)),
        "a number printed in full: {err}"
    );
    let dir = tempfile::tempdir().unwrap();
    let csv = format!("t,x,y\n0,0.5,0.5\n0.1,{}x,0.5\n", "9".repeat(100_000));
    std::fs::write(dir.path().join("path.csv"), csv).unwrap();
    let scenario = dir.path().join("s.toml");
    std::fs::write(
        &scenario,
        format!("{HEAD}[trajectory]\nkind = \"csv\"\nfile = \"path.csv\"\n"),
    )
    .unwrap();
    let (code, _, err) = spacearm(&["simulate", scenario.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(err.len() < 400, "{} bytes", err.len());
    assert!(err.contains("s.toml:7:8: key trajectory.file: "), "{err}");
    assert!(
        err.contains("path.csv:3: column 2: expected a number"),
        "{err}"
    );
}

#[test]
fn command_line_mistakes_say_what_would_be_right() {
    for (args, expect) in [
        (
            vec![
                "dynamics", "--base", "wobbly", "--q", "0", "0", "--qd", "0", "0",
            ],
            "[possible values: fixed, free]",
        ),
        (
            vec!["reprodcue"],
            "a similar subcommand exists: 'reproduce'",
        ),
        (
            vec!["reproduce", "--outt", "x"],
            "a similar argument exists: '--out'",
        ),
        (vec!["simulate"], "not provided: <SCENARIO>"),
    ] {
        let (code, _, err) = spacearm(&args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(err.contains(expect), "{args:?}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "{args:?}: {err}");
    }
}

#[test]
fn progress_goes_to_stderr_as_a_few_lines_and_quiet_silences_it() {
    let dir = tempfile::tempdir().unwrap();
    let pid = common::repo().join("examples/pid-ground.toml");
    let values = format!(
        "controller.kp={}",
        (1..=60)
            .map(|k| (10 * k).to_string())
            .collect::<Vec<_>>()
            .join(",")
    );
    let out = dir.path().join("s");
    let sweep = |quiet: bool| {
        let mut args = vec![
            "sweep",
            pid.to_str().unwrap(),
            "--vary",
            &values,
            "--no-plots",
        ];
        args.extend(["--out", out.to_str().unwrap()]);
        if quiet {
            args.push("--quiet");
        }
        let (code, stdout, err) = spacearm(&args);
        assert_eq!(code, 0, "{err}");
        assert!(stdout.is_empty());
        err
    };
    let err = sweep(false);
    let lines: Vec<&str> = err.lines().collect();
    // 60 runs: a line every third, not one per run; the last line is the summary.
    assert_eq!(lines.len(), 21, "{err}");
    assert!(lines[19].starts_with("sweep [60/60]"), "{err}");
    assert!(
        lines[20].starts_with("sweep pid-ground: 60 of 60 runs completed"),
        "{err}"
    );
    let err = sweep(true);
    assert_eq!(err.lines().count(), 1, "{err}");
}

/// A long single run (over 1e6 RK4 steps planned: 1000 periods × 1001) reports its progress in a few lines on a
/// log; a short one and `--quiet` print nothing but the summary.
#[test]
fn a_long_simulation_shows_its_progress_and_quiet_silences_it() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(common::repo().join("examples/pid-ground.toml")).unwrap()
        + "\n[simulation]\nsubsteps = 1001\n";
    let long = dir.path().join("long.toml");
    std::fs::write(&long, text).unwrap();
    let run = |scenario: &std::path::Path, quiet: bool| {
        let out = dir.path().join("o");
        let mut args = vec!["simulate", scenario.to_str().unwrap(), "--no-plots"];
        args.extend(["--out", out.to_str().unwrap()]);
        if quiet {
            args.push("--quiet");
        }
        let (code, _, err) = spacearm(&args);
        assert_eq!(code, 0, "{err}");
        err
    };
    let err = run(&long, false);
    let progress: Vec<&str> = err
        .lines()
        .filter(|l| l.starts_with("simulate ["))
        .collect();
    assert!((5..=21).contains(&progress.len()), "{err}");
    assert!(
        progress.last().unwrap().starts_with("simulate [1000/1000]"),
        "{err}"
    );
    assert_eq!(run(&long, true).lines().count(), 1);
    let short = common::repo().join("examples/pid-ground.toml");
    assert_eq!(run(&short, false).lines().count(), 1);
}

#[test]
fn a_huge_key_or_value_in_a_file_is_not_echoed_whole() {
    let long = "x".repeat(3000);
    for text in [
        format!("{HEAD}\"{long}\" = 1\n"),
        format!("[plant]\nbase = \"fixed\"\n[controller]\nkind = \"{long}\"\n"),
    ] {
        let err = simulate(&text);
        assert!(err.len() < 400, "{} bytes: {}", err.len(), &err[..200]);
        assert!(err.contains("xxxxxxxxxx…"), "{err}");
    }
}

/// Run `spacearm ARGS` (in the repository, `input` on stdin) with stdout and/or stderr on
/// `/dev/full`: exit code and stderr (empty when stderr is the full one).
#[cfg(target_os = "linux")]
fn into_a_full_disk(args: &[&str], input: &str, stdout: bool, stderr: bool) -> (i32, String) {
    use std::io::Write as _;
    use std::process::{Command, Stdio};
    let full = || {
        std::fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .unwrap()
    };
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_spacearm"));
    cmd.current_dir(common::repo())
        .args(args)
        .stdin(Stdio::piped())
        .stdout(if stdout { full().into() } else { Stdio::null() })
        .stderr(if stderr {
            full().into()
        } else {
            Stdio::piped()
        });
    let mut child = cmd.spawn().unwrap();
    let _ = child.stdin.take().unwrap().write_all(input.as_bytes());
    let out = child.wait_with_output().unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// Every command that prints to stdout, with stdout on a full disk: exit 2 and one line
/// saying so, never the panic of a failed `println!` (exit 101).
#[cfg(target_os = "linux")]
#[test]
fn output_that_cannot_be_written_is_one_line_and_exit_2() {
    let fis = "presets/fuzzy_pid.fis";
    let urdf = "crates/spatial/models/paper_arm.urdf";
    let planar = [
        "dynamics", "--base", "fixed", "--q", "0", "0", "--qd", "0", "0",
    ];
    let tree = [
        "dynamics", "--model", urdf, "--base", "fixed", "--q", "0", "0", "--qd", "0", "0",
    ];
    let cases: [(&[&str], &str); 8] = [
        (&planar, ""),
        (&tree, ""),
        (&["fuzzy", "eval", fis], "0.1 0.2\n0.3 0.4\n"),
        (&["fuzzy", "convert", fis, "-", "--to", "fll"], ""),
        (&["--help"], ""),
        (&["--version"], ""),
        (&["fuzzy", "--help"], ""),
        (&["dynamics", "--help"], ""),
    ];
    for (args, input) in cases {
        let (code, err) = into_a_full_disk(args, input, true, false);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert_eq!(err.lines().count(), 1, "{args:?}: {err}");
        assert!(err.starts_with("error: writing output"), "{args:?}: {err}");
        assert!(err.contains("No space left on device"), "{args:?}: {err}");
    }
    // With stderr full too: still exit 2 (no panic on the error line itself); a run that
    // succeeds with only stderr full still succeeds.
    let (code, _) = into_a_full_disk(&planar, "", true, true);
    assert_eq!(code, 2);
    let (code, _) = into_a_full_disk(&["dynamics", "--base", "sideways"], "", false, true);
    assert_eq!(code, 2);
    let (code, _) = into_a_full_disk(&["fuzzy", "eval", fis], "0.1 0.2\n", false, true);
    assert_eq!(code, 0);
}
