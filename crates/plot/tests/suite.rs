//! The integration tests of `plot` as one test binary; each module is one file of this
//! folder.

mod fuzz_regressions;
mod render;
#[path = "common/scale_check.rs"]
mod scale_check;
