//! Any bytes as a MATLAB .fis text: parse, build an engine in every resolution, evaluate
//! inside, outside and far outside the ranges, write back with `to_fis` and compare. The
//! checks live in `crates/fuzzy/tests/common/fis_check.rs`, shared with the test that
//! replays crash inputs (`crates/fuzzy/tests/fuzz_regressions.rs`).
#![no_main]

use libfuzzer_sys::fuzz_target;

#[path = "../../crates/fuzzy/tests/common/fis_check.rs"]
mod fis_check;

fuzz_target!(|data: &[u8]| fis_check::check(data));
