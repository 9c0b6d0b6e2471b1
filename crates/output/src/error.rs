//! [`OutputError`]: why a folder was refused or a file could not be written.

use spacearm_plot::animation::MotionError;
use spacearm_plot::raster::RasterError;
use spacearm_plot::record_figures::FigureError;

/// What went wrong writing a command's results. The message names the file or folder (the
/// destination, never the hidden folder being filled); the cause, when there is one, is its
/// [`source`](std::error::Error::source).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum OutputError {
    /// The command may not write there: another command's results, a folder holding files
    /// spacearm did not write, a path that is not a folder, a link that leads nowhere.
    #[error("{0}")]
    Refused(String),
    /// Another run (of this or another process) holds the folder's lock.
    #[error(
        "{dest} is being written by another spacearm run{holder}; wait for it to finish or choose another output folder"
    )]
    Busy {
        /// The destination, as given.
        dest: String,
        /// ` (process N)` when the holder wrote its id, else empty.
        holder: String,
    },
    /// A file or folder that could not be read, created, written, moved or removed.
    #[error("{what}")]
    Io {
        /// What was being done, naming the path.
        what: String,
        /// The system's reason.
        #[source]
        source: std::io::Error,
    },
    /// A table that could not be created or written.
    #[error("{what}")]
    Table {
        /// What was being done, naming the CSV file.
        what: String,
        /// The csv crate's reason.
        #[source]
        source: csv::Error,
    },
    /// A figure of runs that cannot be drawn from the data given.
    #[error(transparent)]
    Figure(#[from] FigureError),
    /// The same, for a named chart.
    #[error("{what}")]
    Chart {
        /// The chart, by its file stem.
        what: String,
        /// Why it cannot be drawn.
        #[source]
        source: FigureError,
    },
    /// A figure whose SVG could not be rasterised.
    #[error("drawing {stem}")]
    Drawing {
        /// The figure's file stem.
        stem: String,
        /// The rasteriser's reason.
        #[source]
        source: RasterError,
    },
    /// A case whose motion cannot be drawn in `report.html`.
    #[error("case {case}")]
    Motion {
        /// The case's name.
        case: String,
        /// Why.
        #[source]
        source: MotionError,
    },
    /// A resolved scenario that TOML cannot hold.
    #[error("cannot serialise the resolved scenario")]
    Scenario(#[source] toml::ser::Error),
    /// A JSON document that could not be written.
    #[error(transparent)]
    Json(#[from] serde_json::Error),
    /// Filling the folder failed: the caller's message (with its causes), naming the
    /// destination where it named the folder being filled.
    #[error("{0}")]
    Fill(String),
}

/// The error's message followed by each of its causes, `: `-separated (as the CLI prints it).
pub fn chain_text(e: &(dyn std::error::Error + 'static)) -> String {
    let mut text = e.to_string();
    let mut cause = e.source();
    while let Some(c) = cause {
        text.push_str(": ");
        text.push_str(&c.to_string());
        cause = c.source();
    }
    text
}

/// `result.or_io(|| "cannot write …")`: an I/O failure as an [`OutputError::Io`].
pub(crate) trait IoContext<T> {
    fn or_io(self, what: impl FnOnce() -> String) -> Result<T, OutputError>;
}

impl<T> IoContext<T> for std::io::Result<T> {
    fn or_io(self, what: impl FnOnce() -> String) -> Result<T, OutputError> {
        self.map_err(|source| OutputError::Io {
            what: what(),
            source,
        })
    }
}
