//! The report's sections, in the order [`super::write`] adds them. Each
//! draws from the reduced tables and the verdicts; none decides.

pub mod compliance;
pub mod curving;
pub mod files;
pub mod limits;
pub mod receptance;
pub mod stress;
pub mod summary;
pub mod traces;
pub mod trends;
pub mod voids;
