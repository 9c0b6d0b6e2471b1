//! Any bytes as a scenario file: TOML, the scenario's sections built into a case, the case
//! run. The checks live in `crates/sim/tests/common/fuzz_check.rs`, shared with the test that
//! replays findings (`crates/sim/tests/fuzz_regressions.rs`).
#![no_main]

use libfuzzer_sys::fuzz_target;

#[path = "../../crates/scenario/tests/common/fuzz_check.rs"]
mod fuzz_check;

fuzz_target!(|data: &[u8]| fuzz_check::scenario(data));
