//! The folders spacearm's commands write, for both front ends: the `spacearm` binary and the
//! Python package call the same functions, so they write the same bytes and refuse the same
//! folders.
//!
//! - [`folder`]: the folder a command owns — checked and locked before any work
//!   ([`OutputFolder::claim`]), filled beside it and swapped in atomically
//!   ([`OutputFolder::commit`]), cleaned after signals and kills;
//! - [`files`]: the number format of every CSV and JSON file, tables, time series, resolved
//!   scenarios, a file replaced whole;
//! - [`sweep`]: the table of a sweep (its columns, its rows as text or numbers) and its folder;
//! - [`case`], [`reproduce`], [`study`]: the files of `simulate`, `reproduce` and the study;
//! - [`charts`], [`report`], [`report_html`]: figures as PNG and SVG, the Markdown report as
//!   HTML, the animated `report.html`.
#![warn(missing_docs)]

pub mod case;
pub mod charts;
pub mod error;
pub mod files;
pub mod folder;
pub mod report;
pub mod report_html;
pub mod reproduce;
pub mod study;
pub mod sweep;

pub use error::OutputError;
pub use folder::{MARKER, OutputFolder, default_dest};
