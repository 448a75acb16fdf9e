//! Running stability of the full vehicle: the critical (hunting) speed on
//! straight rigid track, and the equivalent conicity it follows from.
//!
//! Method: the vehicle starts with every wheelset and body offset laterally
//! by 3 mm on straight, level, rigid track (no flexible section is reached)
//! and runs for 3 s; it is stable when the wheelsets' lateral motion in the
//! last 0.6 s is below 5 % of the offset (a decaying oscillation) and
//! unstable when it settles into, or grows to, a limit cycle. The critical
//! speed is bracketed by bisection to within `tolerance`. Above it a wheelset
//! on new S1002/60E1 1:40 profiles settles into a small limit cycle, because
//! the profile pair's equivalent conicity falls with the amplitude.

use super::error::SolverError;
use super::full::{ContactModels, FullMethod, track_layout};
use super::problem::{FullOptions, RunSpec, TrackRef};
use super::record::Method;
use super::vehicle::VehicleModel;
use crate::contact::geometry::{
    GeometryConfig, WheelsetGeometry, WheelsetLayout, equivalent_conicity,
};
use crate::contact::{ContactError, Profile};
use crate::track::{TrackModel, TrackParams};

/// The outcome of one stability run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StabilityRun {
    /// Speed, m/s.
    pub speed: f64,
    /// Largest wheelset lateral displacement in the last 0.6 s, m.
    pub residual_amplitude: f64,
    /// Stable (the motion died away)?
    pub stable: bool,
}

/// Runs the offset test at `speed` (m/s). `track` is only used for its
/// static state: the run stays on the rigid track before it.
pub fn offset_test(
    vehicle: &VehicleModel,
    contact: &ContactModels,
    track: &TrackModel,
    speed: f64,
) -> Result<StabilityRun, SolverError> {
    let duration = 3.0;
    let offset = 0.003;
    let (x0, _) = track.rail_range();
    let start = x0 - 20.0 - speed * duration;
    let spec = RunSpec {
        output_every: 10,
        ..RunSpec::new(speed, 1e-4, start, start + speed * duration)
    };
    let options = FullOptions {
        initial_offset: offset,
        ..FullOptions::tangent(1.5)
    };
    let res = FullMethod::new(TrackRef::Flexible(track), vehicle, contact, spec, options)?.run()?;
    let h = &res.history;
    let n = h.time.len();
    let tail = n - n / 5;
    let residual = h
        .wheelset_lateral
        .iter()
        .flat_map(|y| y[tail..].iter())
        .fold(0.0f64, |a, v| a.max(v.abs()));
    Ok(StabilityRun {
        speed,
        residual_amplitude: residual,
        stable: residual < 0.05 * offset,
    })
}
/// The critical speed (m/s) between `low` and `high` (m/s) to within
/// `tolerance` (m/s), with the runs made. `Ok(None)` when `low` is already
/// unstable or `high` still stable.
pub fn critical_speed(
    vehicle: &VehicleModel,
    contact: &ContactModels,
    track: &TrackModel,
    low: f64,
    high: f64,
    tolerance: f64,
) -> Result<(Option<f64>, Vec<StabilityRun>), SolverError> {
    let mut runs = Vec::new();
    let lo = offset_test(vehicle, contact, track, low)?;
    runs.push(lo);
    let hi = offset_test(vehicle, contact, track, high)?;
    runs.push(hi);
    if !lo.stable || hi.stable {
        return Ok((None, runs));
    }
    let (mut a, mut b) = (low, high);
    while b - a > tolerance {
        let m = 0.5 * (a + b);
        let r = offset_test(vehicle, contact, track, m)?;
        runs.push(r);
        if r.stable {
            a = m;
        } else {
            b = m;
        }
    }
    Ok((Some(0.5 * (a + b)), runs))
}

/// The equivalent conicity of the profiles `wheel` on `rail` at each
/// amplitude (m) of a wheelset of `vehicle`'s first wheel radius on the
/// track `params`, from the rigid-wheelset contact table over ±12 mm.
pub fn equivalent_conicities(
    vehicle: &VehicleModel,
    wheel: &Profile,
    rail: &Profile,
    params: &TrackParams,
    amplitudes: &[f64],
) -> Result<Vec<f64>, ContactError> {
    let radius = vehicle.wheelsets.first().map_or(0.5, |w| w.radius);
    let geom = WheelsetGeometry::symmetric(
        wheel,
        rail,
        &GeometryConfig {
            track: track_layout(params),
            wheelset: WheelsetLayout {
                nominal_radius: radius,
                ..WheelsetLayout::default()
            },
            ..GeometryConfig::default()
        },
    )?;
    let rows = geom.rigid_table(-0.012, 0.012, 1e-4)?;
    amplitudes
        .iter()
        .map(|&a| equivalent_conicity(&rows, a))
        .collect()
}
