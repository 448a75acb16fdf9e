//! The time-domain vehicle-track solver (seed sections 4-7): a vehicle runs
//! over the flexible track (or the moving-track baseline) through wheel-rail
//! contact, integrated with Newmark's method and an exact condensation of
//! the few nonlinear degrees of freedom.
//!
//! - [`scheme`]: Newmark coefficients as data;
//! - [`contact_law`]: Hertz and linearised normal contact;
//! - [`vehicle_input`]: the vehicle as the solver sees it (from [`crate::vehicle`]), or moving forces;
//! - [`moving_track`]: the seed's standard moving-track model;
//! - [`vertical`]: the coupled vertical solver;

// TEMP: for the redesign's parallel branches; removed at merge
pub use crate::case;
pub(crate) mod condense;
pub mod contact_law;
pub mod curve;
pub mod full;
pub mod irregularity;
pub mod moving_track;
pub mod scheme;
pub mod stability;
pub mod vehicle_input;
pub mod vertical;
