//! The wheel-rail contact models of a full run (profile geometry tables,
//! friction, FASTSIM grid, steel), and what one contact patch holds in an
//! iterate and what it reports.

use crate::contact::fastsim::{CreepForces, Creepage, FastsimGrid};
use crate::contact::geometry::{
    ContactCandidate, GeometryConfig, PairState, RailPose, TableOptions, TrackLayout,
    WheelsetGeometry, WheelsetLayout, WheelsetPose, WheelsetTables,
};
use crate::contact::hertz::Elastic;
use crate::contact::{ContactError, Profile};
use crate::frame::Rail;
use crate::solver::vehicle::VehicleModel;
use crate::track::TrackParams;
use std::sync::Arc;

/// The wheel-rail contact models of a run.
#[derive(Clone, Debug)]
pub struct ContactModels {
    /// Geometry tables per wheelset (shared when the radii agree).
    pub tables: Vec<Arc<WheelsetTables>>,
    /// Friction coefficient.
    pub friction: f64,
    /// FASTSIM grid.
    pub grid: FastsimGrid,
    /// Wheel and rail steel.
    pub elastic: Elastic,
    /// Height of the rail head's reference point above the rail's neutral axis, m.
    pub head_height: f64,
    /// Taping-line half spacing of the wheels, m.
    pub half_spacing: f64,
}

/// The contact layout of a track: its rail inclination, the standard gauge.
pub fn track_layout(params: &TrackParams) -> TrackLayout {
    TrackLayout {
        inclination: params.rail.inclination.0,
        ..TrackLayout::default()
    }
}

impl ContactModels {
    /// Builds the geometry tables for each wheelset of `vehicle` from the
    /// wheel and rail profiles on the track's layout (gauge, inclination)
    /// and the wheelsets' radii (one table per distinct radius).
    pub fn new(
        vehicle: &VehicleModel,
        wheel: &Profile,
        rail: &Profile,
        track: TrackLayout,
        friction: f64,
        head_height: f64,
    ) -> Result<ContactModels, ContactError> {
        let mut built: Vec<(f64, Arc<WheelsetTables>)> = Vec::new();
        let mut tables = Vec::new();
        let mut half_spacing = 0.75;
        for ws in &vehicle.wheelsets {
            if let Some((_, t)) = built.iter().find(|(r, _)| (r - ws.radius).abs() < 1e-9) {
                tables.push(t.clone());
                continue;
            }
            let cfg = GeometryConfig {
                track,
                wheelset: WheelsetLayout {
                    nominal_radius: ws.radius,
                    ..WheelsetLayout::default()
                },
                ..GeometryConfig::default()
            };
            half_spacing = cfg.wheelset.taping_half_spacing();
            let geometry = WheelsetGeometry::symmetric(wheel, rail, &cfg)?;
            let t = Arc::new(geometry.tables(&TableOptions::default())?);
            built.push((ws.radius, t.clone()));
            tables.push(t);
        }
        Ok(ContactModels {
            tables,
            friction,
            grid: FastsimGrid::default(),
            elastic: Elastic::default(),
            head_height,
            half_spacing,
        })
    }

    /// [`ContactModels::new`] on the layout ([`track_layout`]) and rail
    /// head height of the track `params`.
    pub fn on_track(
        vehicle: &VehicleModel,
        wheel: &Profile,
        rail: &Profile,
        params: &TrackParams,
        friction: f64,
    ) -> Result<ContactModels, ContactError> {
        ContactModels::new(
            vehicle,
            wheel,
            rail,
            track_layout(params),
            friction,
            params.rail.head_height.0,
        )
    }
}

/// One contact candidate's state in an iterate.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct Patch {
    pub(super) cand: Option<ContactCandidate>,
    /// Creep forces on the wheel in the contact frame.
    pub(super) fx: f64,
    pub(super) fy: f64,
    pub(super) mz: f64,
    /// What the contact module was asked, for [`ContactRecord`].
    pub(super) pose: WheelsetPose,
    pub(super) rail_pose: RailPose,
    pub(super) state: PairState,
    pub(super) creepage: Creepage,
    pub(super) grid: Option<FastsimGrid>,
    pub(super) normal: f64,
}

/// One contact patch as the last step evaluated it: the contact module's
/// inputs and outputs (for checks that the loop uses the module as is).
#[derive(Clone, Copy, Debug)]
pub struct ContactRecord {
    /// Wheelset index.
    pub wheelset: usize,
    /// The rail.
    pub rail: Rail,
    /// 0: tread, 1: flange.
    pub slot: usize,
    /// The wheelset pose given to the table query.
    pub wheelset_pose: WheelsetPose,
    /// The rail pose given to the table query.
    pub rail_pose: RailPose,
    /// The pair state the query returned.
    pub pair_state: PairState,
    /// The candidate the query returned.
    pub candidate: ContactCandidate,
    /// Normal force, N.
    pub normal: f64,
    /// Creepages given to FASTSIM.
    pub creepage: Creepage,
    /// The FASTSIM grid used.
    pub grid: FastsimGrid,
    /// FASTSIM's result.
    pub forces: CreepForces,
}

impl ContactRecord {
    /// The record of `patch` (slot `slot` of the wheel of `wheelset` on
    /// `rail`), if it had a contact evaluated by FASTSIM.
    pub(super) fn of(patch: &Patch, wheelset: usize, rail: Rail, slot: usize) -> Option<Self> {
        let (Some(cand), Some(grid)) = (patch.cand, patch.grid) else {
            return None;
        };
        Some(ContactRecord {
            wheelset,
            rail,
            slot,
            wheelset_pose: patch.pose,
            rail_pose: patch.rail_pose,
            pair_state: patch.state,
            candidate: cand,
            normal: patch.normal,
            creepage: patch.creepage,
            grid,
            forces: CreepForces {
                fx: patch.fx,
                fy: patch.fy,
                mz: patch.mz,
            },
        })
    }
}
