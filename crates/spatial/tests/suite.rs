//! The integration tests of `spatial` as one test binary (one link, one set of
//! monomorphised dependencies, tests of every file scheduled together); each module is
//! one file of this folder. `no_alloc.rs` stays apart: it installs a global allocator.

mod common;
mod derivatives;
mod fuzz_regressions;
mod integration;
mod physics;
mod pinocchio;
mod planar;
mod urdf;
#[path = "common/urdf_check.rs"]
mod urdf_check;
mod urdf_messages;
