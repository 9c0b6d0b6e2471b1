//! Any bytes as a CSV trajectory (`t, x, y` rows): parsed, then sampled. The checks live in
//! `crates/sim/tests/common/fuzz_check.rs`, shared with `crates/sim/tests/fuzz_regressions.rs`.
#![no_main]

use libfuzzer_sys::fuzz_target;

#[path = "../../crates/scenario/tests/common/fuzz_check.rs"]
mod fuzz_check;

fuzz_target!(|data: &[u8]| fuzz_check::csv(data));
