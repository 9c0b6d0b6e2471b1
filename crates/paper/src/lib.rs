//! The paper as an application of spacearm: its section 4 as data and computation, its six simulation cases, the claims of its
//! conclusions judged from the numbers, an ablation over the choices it leaves open, the runs
//! beyond it, and the report's text.
#![warn(missing_docs)]

mod ablation;
mod cases;
mod claims;
mod markdown;
pub mod report;
mod reproduce;
pub mod study;

/// The paper's numbers (section 4's gains, the fuzzy scalings, g), which are the controllers'
/// defaults.
pub use spacearm_sim::defaults as params;

pub use ablation::{AblationRow, Variant, ablation_variants};
pub(crate) use cases::scenario as paper_scenario;
pub use cases::{BeyondCase, PaperCase, RELEASE_AT, beyond_cases, cases, fuzzy_pid};
pub use claims::{Claim, PaperResults, STEADY_STATE_RATIO, TRACK_TOLERANCE, judge, tracks_well};
pub use reproduce::{Reproduction, Run, gravity_load, reproduce, steps};
