//! The integration tests of `cli` as one test binary (one link, one set of
//! monomorphised dependencies, tests of every file scheduled together); each module is
//! one file of this folder. `no_alloc.rs` stays apart: it installs a global allocator.

mod bounded_reads;
mod common;
mod docs_figures;
mod dynamics_cli;
mod fuzzy_cli;
mod fuzzy_plot_limits;
mod hostile_inputs;
mod messages;
mod output_safety;
mod readme;
mod report_browser;
mod simulate_cli;
mod spatial_cli;
mod study_cli;
mod sweep_cli;
mod tune_cli;
