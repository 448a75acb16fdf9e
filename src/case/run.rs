//! Running a case: build it, run its method, and keep what the outputs
//! need.

use super::build::{Method, build};
use super::summary::CaseSummary;
use super::{CaseError, CaseFile};
use crate::frame::Rail;
use crate::solver::curve::TrackGeometry;
use crate::solver::full::{FullResult, FullSimulation, FullTrack};
use crate::solver::vertical::{RunResult, Simulation, TrackRef};
use std::path::Path;

/// The result of one case.
#[derive(Debug)]
pub struct CaseOutput {
    /// The summary (what `summary.json` holds).
    pub summary: CaseSummary,
    /// The run's result with its histories.
    pub result: RunResult,
    /// Wheel positions in the vehicle frame, rails and wheelsets.
    pub wheels: Vec<(f64, Rail, usize)>,
    /// Vehicle reference position at t = 0 and speed.
    pub kinematics: (f64, f64),
    /// Sleeper spacing, m.
    pub spacing: f64,
    /// The full run's own result (lateral quantities), in full mode.
    pub full: Option<FullResult>,
    /// The plan and cant of the run (for high/low rail labels).
    pub geometry: TrackGeometry,
}

/// Runs a case. `base` is the folder relative paths are taken from.
pub fn run_case(case: &CaseFile, base: Option<&Path>) -> Result<CaseOutput, CaseError> {
    let setup = build(case, base)?;
    let (result, full) = match &setup.method {
        Method::Vertical { input, spec } => {
            let track = match &setup.moving {
                Some(m) => TrackRef::Moving(m),
                None => TrackRef::Flexible(&setup.model),
            };
            (Simulation::new(track, input, spec.clone())?.run()?, None)
        }
        Method::Full {
            vehicle,
            contact,
            spec,
        } => {
            let track = match &setup.moving {
                Some(m) => FullTrack::Moving(m),
                None => FullTrack::Flexible(&setup.model),
            };
            let fr = FullSimulation::new(track, vehicle, contact, spec.clone())?.run()?;
            (fr.to_vertical(vehicle), Some(fr))
        }
    };
    let summary = CaseSummary::new(case, &setup, &result, full.as_ref());
    Ok(CaseOutput {
        summary,
        result,
        wheels: setup.wheels,
        kinematics: (setup.start_x, case.speed.0),
        spacing: setup.params.sleeper.spacing.0,
        full,
        geometry: setup.geometry,
    })
}
