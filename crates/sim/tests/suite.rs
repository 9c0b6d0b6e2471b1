//! The integration tests of `sim` as one test binary (one link, one set of
//! monomorphised dependencies, tests of every file scheduled together); each module is
//! one file of this folder. `no_alloc.rs` stays apart: it installs a global allocator.

mod bounded;
mod builders;
mod building_blocks;
mod closed_loop;
#[path = "common/fuzz_check.rs"]
mod fuzz_check;
mod fuzz_regressions;
mod joint_space;
mod model_free;
mod planar_dls;
mod registry;
mod spatial_loop;
mod study;
#[path = "common/tracking.rs"]
mod tracking;
mod tune;
