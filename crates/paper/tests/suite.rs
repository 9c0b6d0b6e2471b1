//! The integration tests of `paper` as one test binary: the paper's runs, the study and the
//! tuning on them; each module is one file of this folder.

mod bounded;
mod building_blocks;
mod closed_loop;
mod model_free;
mod study;
#[path = "../../scenario/tests/common/tracking.rs"]
mod tracking;
mod tune;
