//! The flexible track: rails as Timoshenko beams on discrete rail pads,
//! rigid sleepers, ballast springs and voids (seed sections 3 and 5, Table 3).
//!
//! - [`params`]: the track file (seed Table 3) and its validation;
//! - [`beam`]: the Timoshenko and torsion rail elements and their shape functions;
//! - [`continuation`]: the static track beyond the section's ends;
//! - [`lateral_ends`]: its lateral and roll continuations (full model);
//! - [`model`]: assembly of mass, damping and stiffness (faer sparse), the
//!   DOF layout, voids as gap elements, loads between nodes;
//! - [`statics`]: the static solution with the gap law;
//! - [`response`]: pad, ballast, rail moment and stress recovery;
//! - [`receptance`]: frequency-domain receptance.
//!
//! Signs follow [`crate::frame`]: x forward, y right, z down; pad and ballast
//! forces positive in compression.
//!
//! ```
//! use voidtrack::track::{params::TrackParams, model::{TrackModel, TrackOptions}, statics::StaticLoad};
//! use voidtrack::frame::Rail;
//! let text = voidtrack::embedded::resolve(voidtrack::embedded::Kind::Track, "ballasted-60e1").unwrap().text;
//! let params = TrackParams::from_yaml(&text, "ballasted-60e1").unwrap();
//! let mut opts = TrackOptions::defaults(&params);
//! opts.gaps = vec![[0.0; 2]; 25];
//! opts.gaps[24] = [0.007, 0.007]; // sleeper 24 hangs 7 mm above the ballast
//! let model = TrackModel::new(&params, &opts).unwrap();
//! let load = |rail| StaticLoad { rail, x: 24.0 * 0.65, vertical: 107.5e3, lateral: 0.0 };
//! let sol = model.solve_static(&[load(Rail::Left), load(Rail::Right)], true).unwrap();
//! assert_eq!(sol.sleepers[24].ballast_vertical, [0.0, 0.0]);
//! ```

pub mod beam;
pub mod continuation;
pub mod lateral_ends;
pub mod model;
pub mod params;
pub mod receptance;
pub mod response;
pub mod statics;
mod supports;

pub use model::{RailEnds, Subsystem, TrackError, TrackModel, TrackOptions};
pub use params::TrackParams;
