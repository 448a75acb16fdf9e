//! The time-domain vehicle-track solver (seed sections 4-7): a vehicle runs
//! over the flexible track (or the moving-track baseline) through wheel-rail
//! contact, integrated with Newmark's method and an exact condensation of
//! the few nonlinear degrees of freedom.
//!
//! Two methods over one core (as diffsol and russell split problem, state,
//! method, output and the loop): the vertical method
//! ([`vertical::VerticalMethod`], one Hertz contact per wheel) and the full
//! 3D method ([`full::FullMethod`], profile contact with FASTSIM) implement
//! [`record::Method`]; [`run::run`] steps either to the end, guards it and
//! records what its [`record::Channels`] name into one
//! [`record::RunResult`].
//!
//! ```text
//! problem (RunSpec, TrackRef, options) ─┐
//! vehicle (VehicleModel, VehicleInput) ─┼─> method ──step()──> run ──> Recorder ──> RunResult
//! state (TrackState, VehicleState) ─────┘      (vertical | full)
//! ```
//!
//! - [`problem`]: the run settings, the track a run uses, irregularities;
//! - [`vehicle`]: the vehicle as the solver sees it (from [`crate::vehicle`]), or moving forces;
//! - [`state`]: track and vehicle state, the Newmark predictor and update;
//! - [`scheme`]: Newmark coefficients as data;
//! - `condense`: the exact condensation of the track onto the nonlinear channels;
//! - `newton`: what the two Newton systems share (gap rows, suspension, block solve);
//! - [`vertical`]: the vertical method;
//! - [`full`]: the full 3D method (contacts, curve frame terms, its Newton system and its creep rows);
//! - [`record`]: the method interface, the recorder, the one result type;
//! - [`run`]: the time loop, written once;
//! - [`error`]: failures, the Newton limit, the time-step range;
//! - [`stats`]: the counters of a run;
//! - [`contact_law`]: Hertz and linearised normal contact of the vertical method;
//! - [`curve`]: plan and cant geometry of the track;
//! - [`irregularity`]: synthetic rail irregularities from the FRA spectra;
//! - [`moving_track`]: the seed's standard moving-track model;
//! - `support`: the continuation's moving mass under a wheel beyond the section;
//! - [`stability`]: the critical (hunting) speed and equivalent conicity.

pub(crate) mod condense;
pub mod contact_law;
pub mod curve;
pub mod error;
pub mod full;
pub mod irregularity;
pub mod moving_track;
pub(crate) mod newton;
pub mod problem;
pub mod record;
pub mod run;
pub mod scheme;
pub mod stability;
pub mod state;
pub mod stats;
pub(crate) mod support;
pub mod vehicle;
pub mod vertical;

pub use error::{DT_RANGE, MAX_ITERATIONS, SolverError};
pub use problem::{FullOptions, Irregularity, RunSpec, TrackRef, VerticalOptions};
pub use record::{Method, RunResult};
