//! Pass or fail, decided once: the verdicts on a study's reduced tables
//! that the report (stage 4) draws and `voidtrack assess` prints.
//!
//! - [`limits`]: the engineering limits as data, and the check of the
//!   simulated maxima against them (`max_value <= limit`).
//!
//! The verdicts take their own inputs (a standard, layouts, limits and the
//! reduced tables), never the report's, so that the report can read them
//! without a circle. Nothing here is stored in the per-case results, so the
//! build fingerprint (`build.rs`) leaves `src/verdict` out: a change here
//! re-runs no finished case.

pub mod limits;

pub use limits::{Limit, Limits};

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
fn polars(what: &'static str) -> impl Fn(PolarsError) -> VerdictError {
    move |source| VerdictError::Polars { what, source }
}
