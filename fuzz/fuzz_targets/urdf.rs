//! Any bytes as a URDF text: `parse_urdf`, then `Model::new` on a fixed and a free-flying base,
//! and the model's dynamics at two configurations. The checks live in
//! `crates/spatial/tests/common/urdf_check.rs`, shared with the test that replays findings
//! (`crates/spatial/tests/fuzz_regressions.rs`).
#![no_main]

use libfuzzer_sys::fuzz_target;

#[path = "../../crates/spatial/tests/common/urdf_check.rs"]
mod urdf_check;

fuzz_target!(|data: &[u8]| urdf_check::check(data));
