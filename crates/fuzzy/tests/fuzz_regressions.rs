//! Inputs the `fis` fuzz target (`fuzz/`) found crashing, hanging or running out of memory,
//! replayed through the same checks on every `cargo test` (`tests/common/fis_check.rs`), with
//! the fuzzer's seeds and corpus. Each file in `tests/data/fuzz-regressions/` is named
//! for what went wrong; see `fuzz/README.md` for how to add one.

use crate::expr_check;
use crate::fis_check;
use crate::format_check;

use spacearm_fuzzy::Format;

/// The checks for a file: by its extension, `.fll`, `.fcl` and `.expr` those of the `fll`,
/// `fcl` and `expr` targets, anything else those of `fis`.
fn check_file(path: &Path, data: &[u8]) {
    match path.extension().and_then(|e| e.to_str()) {
        Some("fll") => format_check::check(data, Format::Fll),
        Some("fcl") => format_check::check(data, Format::Fcl),
        Some("expr") => expr_check::check(data),
        _ => fis_check::check(data),
    }
}

use std::path::Path;
use std::time::Instant;

fn files(dir: &Path) -> Vec<std::path::PathBuf> {
    let mut v: Vec<_> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_file())
        .collect();
    v.sort();
    v
}

#[test]
fn fuzz_findings_stay_fixed() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/fuzz-regressions");
    let found = files(&dir);
    assert!(
        !found.is_empty(),
        "no regression inputs in {}",
        dir.display()
    );
    for path in found {
        let data = std::fs::read(&path).unwrap();
        let start = Instant::now();
        let run = std::panic::catch_unwind(|| check_file(&path, &data));
        assert!(run.is_ok(), "{} fails the fuzz checks", path.display());
        // Generous for an unoptimised build on a busy machine; the fuzzer's limit is 1 s
        // optimised.
        let took = start.elapsed();
        assert!(took.as_secs() < 30, "{} took {took:?}", path.display());
    }
}

/// The files the fuzzer starts from: the shipped and reference systems, and the corpus it
/// kept (`fuzz/corpus/fis/`, minimized), every one through the same checks.
#[test]
fn the_fuzzers_corpus_passes_the_checks() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut n = 0;
    for dir in [
        "../../presets",
        "tests/data/reference",
        "../../fuzz/corpus/fis",
    ] {
        for path in files(&root.join(dir)) {
            let data = std::fs::read(&path).unwrap();
            let fis = path.extension().is_some_and(|e| e == "fis");
            if fis || dir.ends_with("corpus/fis") {
                let run = std::panic::catch_unwind(|| fis_check::check(&data));
                assert!(run.is_ok(), "{} fails the fuzz checks", path.display());
                n += 1;
            }
        }
    }
    assert!(n > 10, "only {n} files");
}

/// The `fll` and `fcl` targets' corpora (seeded with fuzzylite's examples and the shipped
/// systems in both formats) through their checks.
#[test]
fn the_format_corpora_pass_the_checks() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut n = 0;
    for (dir, format) in [
        ("../../fuzz/corpus/fll", Format::Fll),
        ("../../fuzz/corpus/fcl", Format::Fcl),
    ] {
        for path in files(&root.join(dir)) {
            let data = std::fs::read(&path).unwrap();
            let run = std::panic::catch_unwind(|| format_check::check(&data, format));
            assert!(run.is_ok(), "{} fails the fuzz checks", path.display());
            n += 1;
        }
    }
    assert!(n >= 20, "only {n} files");
}

/// The `expr` target's corpus (`fuzz/corpus/expr/`) through its checks.
#[test]
fn the_expression_corpus_passes_the_checks() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let found = files(&root.join("../../fuzz/corpus/expr"));
    for path in &found {
        let data = std::fs::read(path).unwrap();
        let run = std::panic::catch_unwind(|| expr_check::check(&data));
        assert!(run.is_ok(), "{} fails the fuzz checks", path.display());
    }
    assert!(found.len() >= 10, "only {} files", found.len());
}
