//! `spacearm fuzzy plot` on systems that `fuzzy eval` accepts but that sit at the edges of what
//! a chart can show (issue 20, item 5): ranges whose width overflows f64 or is a few
//! subnormals wide, a Discrete term on such a range, thousands of terms, names of a million
//! characters. Each run ends well within its deadline with charts or with exit 2 and one line
//! saying why; never a panic, and never a hidden partial folder left beside `--out`.

use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// An FLL system with one input over `range` holding `terms` (FLL `term:` lines), one output
/// and one rule on the input's term `a`.
fn system(input: &str, range: &str, terms: &str) -> String {
    format!(
        "Engine: t\nInputVariable: {input}\n  range: {range}\n  lock-range: false\n{terms}\n\
         OutputVariable: y\n  range: 0 1\n  aggregation: Maximum\n  defuzzifier: Centroid 100\n  \
         default: nan\n  term: t Triangle 0 0.5 1\nRuleBlock:\n  conjunction: Minimum\n  \
         implication: Minimum\n  rule: if {input} is a then y is t\n"
    )
}

/// `spacearm ARGS` in `dir`, killed and failed past a deadline that only a hang reaches:
/// (exit code, stderr).
fn run(dir: &Path, args: &[&str]) -> (Option<i32>, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_spacearm"))
        .current_dir(dir)
        .args(args)
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let start = Instant::now();
    // Generous for a debug build on a loaded 2-core machine; the hangs were minutes.
    let deadline = Duration::from_secs(90);
    while child.try_wait().unwrap().is_none() {
        if start.elapsed() > deadline {
            child.kill().unwrap();
            panic!("spacearm {:?} ran past {deadline:?}", &args[..2]);
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    let out = child.wait_with_output().unwrap();
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// What `fuzzy plot` left in `dir` besides the system file: the output folder only (no
/// hidden partial or previous folder), and the names of the charts in it.
fn charts(dir: &Path) -> Vec<String> {
    let mut left: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n != "sys.fll")
        .collect();
    left.sort();
    if left.is_empty() {
        return left;
    }
    assert_eq!(left, ["charts"], "left beside the output folder");
    let mut names: Vec<String> = std::fs::read_dir(dir.join("charts"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| !n.starts_with('.'))
        .collect();
    names.sort();
    names
}

/// Plot `text` as `sys.fll`: (exit code, stderr, the charts written).
fn plot(text: &str) -> (Option<i32>, String, Vec<String>) {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("sys.fll"), text).unwrap();
    let (code, err) = run(dir.path(), &["fuzzy", "plot", "sys.fll", "--out", "charts"]);
    let names = charts(dir.path());
    (code, err, names)
}

/// Exit 0 with the input's chart drawn, or exit 2 with one `error:` line that says `because`.
fn drawn_or_refused(text: &str, because: &str) {
    let (code, err, names) = plot(text);
    match code {
        Some(0) => assert!(
            names.contains(&"input1_x.svg".to_string()) && names.contains(&"input1_x.png".into()),
            "{names:?}"
        ),
        Some(2) => {
            assert_eq!(err.trim().lines().count(), 1, "{err}");
            assert!(
                err.starts_with("error: sys.fll: ") && err.contains(because),
                "{err}"
            );
            assert!(names.is_empty(), "{names:?}");
        }
        other => panic!("exit {other:?}: {err}"),
    }
}

#[test]
fn a_range_whose_width_overflows_is_drawn() {
    // The label's clamp had min > max (lo + 0.03 (hi - lo) = inf), a panic that left
    // `.charts.partial-PID` behind.
    let text = system("x", "-1.7e308 1.7e308", "  term: a Triangle -1 0 1");
    let (code, err, names) = plot(&text);
    assert_eq!(code, Some(0), "{err}");
    assert!(names.contains(&"input1_x.svg".to_string()), "{names:?}");
}

#[test]
fn a_discrete_term_on_such_a_range_is_drawn() {
    // Sampled at lo + (hi - lo) · 0 = NaN, the Discrete term indexed before its first point.
    let text = system(
        "x",
        "-1.7e308 1.7e308",
        "  term: a Discrete -1e308 0 0 1 1e308 0",
    );
    let (code, err, names) = plot(&text);
    assert_eq!(code, Some(0), "{err}");
    assert!(names.contains(&"input1_x.png".to_string()), "{names:?}");
}

#[test]
fn subnormal_ranges_end() {
    // A range one subnormal wide looped for ever in the tick step's search (its first
    // candidate decade was log10(0) = -inf).
    for (range, term) in [
        ("0 5e-324", "Triangle 0 0 5e-324"),
        ("0 1e-320", "Triangle 0 5e-321 1e-320"),
        ("-1e-310 1e-310", "Triangle -1e-310 0 1e-310"),
        ("1 1.0000000000000002", "Triangle 1 1 1.0000000000000002"),
    ] {
        let text = system("x", range, &format!("  term: a {term}"));
        drawn_or_refused(&text, "too narrow to draw");
    }
}

#[test]
fn thousands_of_terms_are_refused_with_the_limit() {
    let terms: String = (0..20_000)
        .map(|i| {
            format!(
                "  term: {} Triangle {i} {i}.5 {}\n",
                if i == 0 { "a".into() } else { format!("a{i}") },
                i + 1
            )
        })
        .collect();
    let text = system("x", "0 20001", &terms);
    let (code, err, names) = plot(&text);
    assert_eq!(code, Some(2), "{err}");
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    assert!(
        err.contains("'x' has 20000 terms") && err.contains("at most 100"),
        "{err}"
    );
    assert!(names.is_empty());
}

#[test]
fn names_of_a_million_characters_are_shortened() {
    let long = "n".repeat(1_000_000);
    for text in [
        system(&long, "-1 1", "  term: a Triangle -1 0 1"),
        system(
            "x",
            "-1 1",
            &format!("  term: a Triangle -1 0 1\n  term: {long} Triangle 0 0.5 1"),
        ),
    ] {
        let (code, err, names) = plot(&text);
        assert_eq!(code, Some(0), "{err}");
        // The file stems are cut too (a million-byte file name cannot be created).
        assert!(names.iter().all(|n| n.len() <= 80), "{names:?}");
        assert_eq!(names.len(), 6, "{names:?}");
    }
}
