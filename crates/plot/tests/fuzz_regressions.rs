//! Inputs the `scales` fuzz target (`fuzz/`) found, and its seed corpus, replayed through the
//! same checks (`tests/common/scale_check.rs`) on every `cargo test`.

use crate::scale_check;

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

#[test]
fn scales_findings_and_corpus_pass_the_checks() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let dirs = [
        root.join("tests/data/fuzz-regressions/scales"),
        root.join("../../fuzz/corpus/scales"),
    ];
    let mut seen = 0;
    for path in dirs.iter().flat_map(|d| files(d)) {
        let data = std::fs::read(&path).unwrap();
        let run = std::panic::catch_unwind(|| scale_check::check(&data));
        assert!(run.is_ok(), "{} fails the fuzz checks", path.display());
        seen += 1;
    }
    assert!(seen > 0, "no scales inputs");
}
