//! The integration tests of `fuzzy` as one test binary (one link, one set of
//! monomorphised dependencies, tests of every file scheduled together); each module is
//! one file of this folder. `no_alloc.rs` stays apart: it installs a global allocator.

mod activation;
mod common;
mod consequent_hedges;
mod discrete;
mod engine;
#[path = "common/expr_check.rs"]
mod expr_check;
mod extreme_ranges;
mod fast_paths;
mod fis;
#[path = "common/fis_check.rs"]
mod fis_check;
#[path = "common/format_check.rs"]
mod format_check;
mod formats;
mod function;
mod fuzz_regressions;
mod fuzzylite;
mod fuzzylite_engines;
mod fuzzylite_state;
#[path = "common/large.rs"]
mod large;
mod limits;
mod messages;
mod mf;
mod norms;
mod premises;
mod preset;
mod properties;
mod reference;
