//! Any bytes as IEC 61131-7 FCL text: parse, build an engine with the file's options, evaluate
//! inside and outside the ranges, write in every format and read back. The checks live in
//! `crates/fuzzy/tests/common/format_check.rs`, shared with the test that replays findings
//! (`crates/fuzzy/tests/fuzz_regressions.rs`).
#![no_main]

use libfuzzer_sys::fuzz_target;

#[path = "../../crates/fuzzy/tests/common/format_check.rs"]
mod format_check;

fuzz_target!(|data: &[u8]| format_check::check(data, spacearm_fuzzy::Format::Fcl));
