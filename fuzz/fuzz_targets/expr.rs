//! Any bytes as a fuzzylite `Function` formula: parse, compile, evaluate, write in
//! fuzzylite's syntax and read back. The checks live in
//! `crates/fuzzy/tests/common/expr_check.rs`, shared with the test that replays findings
//! (`crates/fuzzy/tests/fuzz_regressions.rs`).
#![no_main]

use libfuzzer_sys::fuzz_target;

#[path = "../../crates/fuzzy/tests/common/expr_check.rs"]
mod expr_check;

fuzz_target!(|data: &[u8]| expr_check::check(data));
