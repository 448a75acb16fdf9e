//! Pass or fail, decided once: the verdicts on a study's layouts and
//! reduced tables that the report (stage 4) draws and `voidtrack assess`
//! prints.
//!
//! - [`limits`]: the engineering limits as data, and the check of the
//!   simulated maxima against them (`max_value <= limit`);
//! - [`compliance`]: the layouts against the sleeper standard, at each speed
//!   band in the curvature band of each of the cases' sites, and each
//!   voided case at its own speed and site;
//! - [`speed`]: the recommended speed of an inspected site (`voidtrack
//!   assess`) from the same two verdicts at each candidate speed.
//!
//! The verdicts take their own inputs ([`Criteria`]: a standard, the
//! study's radius and limits; the layouts; the reduced tables), never the
//! report's, so that the report can read them without a circle, and they
//! hand back plain data. Nothing here is stored in the per-case results, so
//! the build fingerprint (`build.rs`) leaves `src/verdict` out: a change
//! here re-runs no finished case.

pub mod compliance;
mod error;
pub mod limits;
pub mod speed;

pub use error::VerdictError;
pub use limits::{Limit, Limits};

use crate::standards::{Radius, Standard};

/// What a study's or a site's layouts and maxima are judged by.
#[derive(Clone, Debug)]
pub struct Criteria {
    /// The sleeper standard.
    pub standard: Standard,
    /// Where the layouts lie, for the cases that set no radius of their own.
    pub radius: Radius,
    /// The engineering limits.
    pub limits: Limits,
}
