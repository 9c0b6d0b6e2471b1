//! The integration tests of `scenario` as one test binary (one link, one set of monomorphised
//! dependencies, tests of every file scheduled together); each module is one file of this
//! folder. `no_alloc.rs` stays apart: it installs a global allocator.

mod bounded_reads;
mod builders;
#[path = "common/fuzz_check.rs"]
mod fuzz_check;
mod fuzz_regressions;
mod joint_space;
mod planar_dls;
mod registry;
mod spatial_loop;
#[path = "common/tracking.rs"]
mod tracking;
