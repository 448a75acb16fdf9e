//! Running a case: build it, run its method over the solver's core, and
//! keep what the outputs need.

use super::build::{Method, build};
use super::summary::CaseSummary;
use super::{CaseError, CaseFile};
use crate::frame::Rail;
use crate::solver::curve::TrackGeometry;
use crate::solver::full::FullMethod;
use crate::solver::record::{Method as _, RunResult};
use crate::solver::vertical::VerticalMethod;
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
    /// The plan and cant of the run (for high/low rail labels).
    pub geometry: TrackGeometry,
}

/// Runs a case. `base` is the folder relative paths are taken from.
pub fn run_case(case: &CaseFile, base: Option<&Path>) -> Result<CaseOutput, CaseError> {
    let setup = build(case, base)?;
    let track = setup.track();
    let spec = setup.spec.clone();
    let result = match &setup.method {
        Method::Vertical { input, options } => {
            VerticalMethod::new(track, input, spec, options.clone())?.run()?
        }
        Method::Full {
            vehicle,
            contact,
            options,
        } => FullMethod::new(track, vehicle, contact, spec, options.clone())?.run()?,
    };
    let summary = CaseSummary::new(case, &setup, &result);
    Ok(CaseOutput {
        summary,
        result,
        wheels: setup.wheels,
        kinematics: (setup.start_x, case.speed.0),
        spacing: setup.params.sleeper.spacing.0,
        geometry: setup.geometry,
    })
}
