//! # voidtrack
//!
//! What hanging (voided) sleepers do to ballasted track, and what speed
//! restriction makes a site safe again.
//!
//! The library implements the flexible track system model (FTSM) of the
//! seed paper ("An investigation of sleeper voids using a flexible track model
//! integrated with railway multi-body dynamics"): rails as Timoshenko beams on
//! discrete pads, rigid sleepers on ballast springs, a void as a gap that
//! must close before the ballast carries load, and a multibody vehicle
//! running over it through nonlinear wheel-rail contact. Around the solver
//! sits a four-stage pipeline: void layouts from sleeper standards held as
//! data, simulation, reduction with polars, and reports.
//!
//! Conventions (axes, signs, rails) are fixed once in [`frame`]; quantities
//! with units are read by [`units`]; input files by [`config`].

// Numerical kernels index several arrays with one loop variable; iterator
// chains there would hide the maths.
#![allow(clippy::needless_range_loop)]

pub mod analytic;
pub mod config;
pub mod contact;
pub mod embedded;
pub mod frame;
pub mod fsio;
pub mod pipeline;
pub mod quantity;
pub mod reduce;
pub mod report;
pub mod schema;
pub mod seed;
pub mod solver;
pub mod sparse;
pub mod standards;
pub mod table;
pub mod track;
pub mod units;
pub mod vehicle;
pub mod verdict;
