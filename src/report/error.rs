//! The report's error.

use super::plot::PlotError;
use crate::fsio::FileError;
use crate::table::TableError;
use crate::verdict::VerdictError;
use polars::prelude::PolarsError;

/// A report that could not be written.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// A table query.
    #[error("report: {0}")]
    Polars(#[from] PolarsError),
    /// A table file.
    #[error(transparent)]
    Table(#[from] TableError),
    /// A file.
    #[error(transparent)]
    File(#[from] FileError),
    /// A figure.
    #[error(transparent)]
    Plot(#[from] PlotError),
    /// The track model (receptance).
    #[error(transparent)]
    Track(#[from] crate::track::TrackError),
    /// A verdict (compliance, the limit checks).
    #[error(transparent)]
    Verdict(#[from] VerdictError),
}
