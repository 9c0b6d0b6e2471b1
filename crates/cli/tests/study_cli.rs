//! `spacearm study` end to end: a short tuning of one controller, the files it writes, the
//! presets it writes read back by the library, and bad input.

use crate::common;

use common::spacearm;
use spacearm_paper::study::{Contender, Presets, cost};

#[test]
fn a_short_study_writes_presets_that_rerun_to_their_recorded_cost() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("study");
    let (code, _, err) = spacearm(&[
        "study",
        "--only",
        "tde",
        "--evaluations",
        "12",
        "--no-plots",
        "--quiet",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    for f in [
        "study.toml",
        "table.csv",
        "robustness.csv",
        "study.md",
        "summary.json",
    ] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    let p = Presets::parse(&std::fs::read_to_string(out.join("study.toml")).unwrap()).unwrap();
    assert_eq!(
        p.command,
        "spacearm study --evaluations 12 --seed 1 --only tde"
    );
    let t = p.get(Contender::Tde).unwrap();
    assert!(t.cost <= t.start_cost && t.evaluations <= 12);
    assert_eq!(cost(Contender::Tde, &t.controller, &p.budget), t.cost);
    // One row per environment in the table, one per environment in the robustness table.
    let table = std::fs::read_to_string(out.join("table.csv")).unwrap();
    assert_eq!(table.lines().count(), 1 + 3, "{table}");
    let md = std::fs::read_to_string(out.join("study.md")).unwrap();
    assert!(md.contains("**Answer.**"), "{md}");
}

#[test]
fn bad_study_arguments_are_errors_naming_them() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("s");
    let o = out.to_str().unwrap();
    let (code, _, err) = spacearm(&["study", "--only", "pdi", "--out", o]);
    assert_eq!(code, 2);
    assert!(
        err.contains("--only") && err.contains("\"pdi\"") && err.contains("adrc"),
        "{err}"
    );
    let (code, _, err) = spacearm(&["study", "--evaluations", "0", "--out", o]);
    assert_eq!(code, 2);
    assert!(err.contains("--evaluations 0"), "{err}");
    assert!(!out.exists(), "a refused study writes nothing");
}
