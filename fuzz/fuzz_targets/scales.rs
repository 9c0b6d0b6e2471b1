//! Any bytes as the scales of `fuzzy plot`: a range and a tick count through the tick, label,
//! position and padding code of `spacearm_plot::scale`, and in figure mode a membership
//! function over that range drawn by `spacearm_plot::fuzzy_figures` (as SVG). The checks live
//! in `crates/plot/tests/common/scale_check.rs`, shared with
//! `crates/plot/tests/fuzz_regressions.rs`.
#![no_main]

use libfuzzer_sys::fuzz_target;

#[path = "../../crates/plot/tests/common/scale_check.rs"]
mod scale_check;

fuzz_target!(|data: &[u8]| scale_check::check(data));
