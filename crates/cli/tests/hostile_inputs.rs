//! Mutated scenario and .fis files through the whole command line: every run ends, quickly,
//! either with success and finite numbers or with exit code 2 and one line saying why — never
//! a panic, an abort, or a run without end. (The cargo-fuzz targets in `fuzz/` do the same at
//! the library level for far longer; this is the CI-sized version.)

use crate::common;

use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use common::repo;
use proptest::prelude::*;

/// Pieces worth splicing into a file: numbers at the edges of f64, structure, quotes.
const TOKENS: &[&str] = &[
    "0",
    "-",
    "9",
    "1e308",
    "-1e308",
    "1e-320",
    "nan",
    "inf",
    "99999999999",
    "[",
    "]",
    "{",
    "}",
    "=",
    "'",
    "\"",
    ",",
    "\n",
    "#",
    ":",
    ".",
    " ",
    "[Rules]",
    "[Input1]",
    "trimf",
    "NumMFs=",
    "kind = \"csv\"",
    "[release]",
    "[[plant.arm.links]]",
    "1e9",
    "4294967296",
];

#[derive(Debug, Clone)]
enum Edit {
    Delete { at: f64, len: usize },
    Insert { at: f64, token: usize },
    Replace { at: f64, len: usize, token: usize },
}

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        (0.0..1.0f64, 1..8usize).prop_map(|(at, len)| Edit::Delete { at, len }),
        (0.0..1.0f64, 0..TOKENS.len()).prop_map(|(at, token)| Edit::Insert { at, token }),
        (0.0..1.0f64, 1..6usize, 0..TOKENS.len()).prop_map(|(at, len, token)| Edit::Replace {
            at,
            len,
            token
        }),
    ]
}

fn mutate(text: &str, edits: &[Edit]) -> String {
    let mut b = text.as_bytes().to_vec();
    for e in edits {
        let pos = |at: f64| ((at * b.len() as f64) as usize).min(b.len());
        match *e {
            Edit::Delete { at, len } => {
                let p = pos(at);
                b.drain(p..(p + len).min(b.len()));
            }
            Edit::Insert { at, token } => {
                let p = pos(at);
                b.splice(p..p, TOKENS[token].bytes());
            }
            Edit::Replace { at, len, token } => {
                let p = pos(at);
                b.splice(p..(p + len).min(b.len()), TOKENS[token].bytes());
            }
        }
    }
    String::from_utf8_lossy(&b).into_owned()
}

/// Run with a deadline: (exit code, stdout, stderr). A run past the deadline fails the test.
fn run(dir: &Path, args: &[&str], stdin: &str) -> (Option<i32>, String, String) {
    use std::io::Write;
    let mut child = Command::new(env!("CARGO_BIN_EXE_spacearm"))
        .current_dir(dir)
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut input = child.stdin.take().unwrap();
    // The child may exit before reading: a closed pipe is its answer.
    let _ = input.write_all(stdin.as_bytes());
    drop(input);
    let start = Instant::now();
    // Generous for a debug build on a loaded 2-core machine; a hang is minutes or more.
    let deadline = Duration::from_secs(60);
    while child.try_wait().unwrap().is_none() {
        if start.elapsed() > deadline {
            child.kill().unwrap();
            panic!("spacearm {args:?} ran past {deadline:?}");
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    let out = child.wait_with_output().unwrap();
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// Exit 0, or exit 2 with one line starting `error:`; never a panic (101) or a signal (None).
fn check_failure(code: Option<i32>, err: &str, what: &str) -> Result<bool, TestCaseError> {
    match code {
        Some(0) => Ok(true),
        Some(2) => {
            prop_assert_eq!(err.trim().lines().count(), 1, "{}: {}", what, err);
            prop_assert!(err.starts_with("error: "), "{}: {}", what, err);
            Ok(false)
        }
        other => Err(TestCaseError::fail(format!(
            "{what}: exit {other:?}: {err}"
        ))),
    }
}

fn all_finite(csv: &str, what: &str) -> Result<(), TestCaseError> {
    for line in csv.lines().skip(1) {
        for f in line.split(',') {
            let v: f64 = f
                .parse()
                .map_err(|_| TestCaseError::fail(format!("{what}: field {f:?} in {line:?}")))?;
            prop_assert!(v.is_finite(), "{}: {} in {:?}", what, v, line);
        }
    }
    Ok(())
}

fn cases() -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|c| c.parse().ok())
        .unwrap_or(24)
}

const FIS: [&str; 4] = [
    "presets/fuzzy_pid.fis",
    "crates/fuzzy/tests/data/reference/mixed.fis",
    "crates/fuzzy/tests/data/reference/sugeno.fis",
    "crates/fuzzy/tests/data/reference/mixed_probor.fis",
];

const SCENARIOS: [&str; 6] = [
    "examples/fuzzy-space.toml",
    "examples/pid-ground.toml",
    "examples/figure-eight.toml",
    "examples/ground-to-orbit-adaptive.toml",
    "examples/moon-point-to-point.toml",
    "examples/orbit-task-space.toml",
];

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(), ..ProptestConfig::default() })]

    #[test]
    fn mutated_fis_files_evaluate_or_fail_in_one_line(
        which in 0..FIS.len(),
        edits in prop::collection::vec(edit(), 1..5),
        resolution in prop::sample::select(vec!["exact", "matlab:101", "midpoint:100"]),
    ) {
        let dir = tempfile::tempdir().unwrap();
        let text = std::fs::read_to_string(repo().join(FIS[which])).unwrap();
        std::fs::write(dir.path().join("m.fis"), mutate(&text, &edits)).unwrap();
        // In range, at the edges, far outside, and rows of the wrong width.
        let rows = "0 0\n-3 3\n1e300 -1e300\n0.5 -0.25\n1\n";
        let (code, out, err) = run(dir.path(), &["fuzzy", "eval", "m.fis", "--resolution", resolution], rows);
        if check_failure(code, &err, "fuzzy eval")? {
            all_finite(&out, "fuzzy eval")?;
        }
    }

    #[test]
    fn mutated_scenarios_run_or_fail_in_one_line(
        which in 0..SCENARIOS.len(),
        edits in prop::collection::vec(edit(), 1..4),
        fis_edits in prop::collection::vec(edit(), 0..3),
    ) {
        let dir = tempfile::tempdir().unwrap();
        let source = repo().join(SCENARIOS[which]);
        let mut text = std::fs::read_to_string(&source).unwrap();
        let csv = std::fs::read_to_string(repo().join("examples/figure-eight.csv")).unwrap();
        std::fs::write(dir.path().join("figure-eight.csv"), mutate(&csv, &fis_edits)).unwrap();
        if text.contains("fis = \"preset:paper\"") {
            let fis = std::fs::read_to_string(repo().join("presets/fuzzy_pid.fis")).unwrap();
            std::fs::write(dir.path().join("m.fis"), mutate(&fis, &fis_edits)).unwrap();
            text = text.replace("fis = \"preset:paper\"", "fis = \"m.fis\"");
        }
        std::fs::write(dir.path().join("s.toml"), mutate(&text, &edits)).unwrap();
        let (code, _, err) = run(dir.path(), &["simulate", "s.toml", "--no-plots", "--out", "res"], "");
        if check_failure(code, &err, "simulate")? {
            let csv = std::fs::read_dir(dir.path().join("res"))
                .unwrap()
                .flatten()
                .find(|e| e.path().extension().is_some_and(|x| x == "csv"))
                .expect("a CSV");
            all_finite(&std::fs::read_to_string(csv.path()).unwrap(), "simulate")?;
        } else {
            prop_assert!(!dir.path().join("res").exists(), "a failed run leaves no folder");
        }
    }

    #[test]
    fn hostile_values_in_valid_scenarios_run_or_fail_in_one_line(
        which in 0..SCENARIOS.len(),
        picks in prop::collection::vec((any::<prop::sample::Index>(), 0..HOSTILE.len()), 1..4),
    ) {
        let dir = tempfile::tempdir().unwrap();
        let source = repo().join(SCENARIOS[which]);
        let mut table: toml::Table = toml::from_str(&std::fs::read_to_string(&source).unwrap()).unwrap();
        std::fs::copy(repo().join("examples/figure-eight.csv"), dir.path().join("figure-eight.csv")).unwrap();
        for (leaf, value) in &picks {
            let mut leaves = Vec::new();
            collect_leaves(&mut table, &mut leaves);
            let target = leaf.get_mut(&mut leaves);
            **target = toml::from_str::<toml::Table>(&format!("v = {}", HOSTILE[*value])).unwrap()["v"].clone();
        }
        std::fs::write(dir.path().join("s.toml"), toml::to_string(&table).unwrap()).unwrap();
        let (code, _, err) = run(dir.path(), &["simulate", "s.toml", "--no-plots", "--out", "res"], "");
        if check_failure(code, &err, "simulate")? {
            let csv = std::fs::read_dir(dir.path().join("res"))
                .unwrap()
                .flatten()
                .find(|e| e.path().extension().is_some_and(|x| x == "csv"))
                .expect("a CSV");
            all_finite(&std::fs::read_to_string(csv.path()).unwrap(), "simulate")?;
        }
    }
}

/// Values at the edges of what a scenario key could be given.
const HOSTILE: &[&str] = &[
    "0",
    "-1",
    "1e308",
    "-1e308",
    "1e-300",
    "5e-324",
    "1e9",
    "9223372036854775807",
    "0.5",
    "100.0",
    "\"\"",
    "\"x\"",
    "[]",
    "[1e300, 1e300]",
    "[0.0, 0.0, 0.0]",
    "true",
    "{}",
];

/// Every scalar or array leaf of a table, to be replaced.
fn collect_leaves<'a>(table: &'a mut toml::Table, out: &mut Vec<&'a mut toml::Value>) {
    for (_, v) in table.iter_mut() {
        collect(v, out);
    }
}

fn collect<'a>(v: &'a mut toml::Value, out: &mut Vec<&'a mut toml::Value>) {
    let descend = match v {
        toml::Value::Table(_) => true,
        toml::Value::Array(a) => !a.is_empty() && a.iter().all(toml::Value::is_table),
        _ => false,
    };
    if !descend {
        out.push(v);
        return;
    }
    match v {
        toml::Value::Table(t) => collect_leaves(t, out),
        toml::Value::Array(a) => a.iter_mut().for_each(|x| collect(x, out)),
        _ => {}
    }
}
