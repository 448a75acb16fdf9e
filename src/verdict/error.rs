//! The verdicts' error.

use polars::prelude::PolarsError;

/// A verdict that could not be reached.
#[derive(Debug, thiserror::Error)]
pub enum VerdictError {
    /// polars refused a query on the tables.
    #[error("{what}: {source}")]
    Polars {
        /// What was being decided.
        what: &'static str,
        /// polars' error.
        #[source]
        source: PolarsError,
    },
    /// The standard could not be applied.
    #[error(transparent)]
    Standard(#[from] crate::standards::StandardError),
}

/// The error of a polars query deciding `what`.
pub(crate) fn polars(what: &'static str) -> impl Fn(PolarsError) -> VerdictError {
    move |source| VerdictError::Polars { what, source }
}
