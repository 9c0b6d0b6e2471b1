//! Inputs the `scenario` and `csv` fuzz targets (`fuzz/`) found, and their seed corpora,
//! replayed through the same checks (`tests/common/fuzz_check.rs`) on every `cargo test`.

use crate::fuzz_check;

use std::path::{Path, PathBuf};

fn files(dir: &Path) -> Vec<PathBuf> {
    let mut v: Vec<_> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_file())
        .collect();
    v.sort();
    v
}

fn replay(target: &str, check: fn(&[u8])) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let dirs = [
        root.join("tests/data/fuzz-regressions").join(target),
        root.join("../../fuzz/corpus").join(target),
    ];
    let mut seen = 0;
    for path in dirs.iter().flat_map(|d| files(d)) {
        let data = std::fs::read(&path).unwrap();
        let run = std::panic::catch_unwind(|| check(&data));
        assert!(run.is_ok(), "{} fails the fuzz checks", path.display());
        seen += 1;
    }
    assert!(seen > 0, "no {target} inputs");
}

#[test]
fn scenario_findings_and_corpus_pass_the_checks() {
    replay("scenario", fuzz_check::scenario);
}

#[test]
fn csv_findings_and_corpus_pass_the_checks() {
    replay("csv", fuzz_check::csv);
}
