//! One build path for both modes: from a [`CaseFile`] to the track (with
//! its voids), the vehicle and its contact, the irregularities, the
//! monitored zone and the run settings.
//!
//! # Where the two modes differ
//!
//! Each difference between a vertical and a full (3D) run is one named
//! choice below, with its reason:
//!
//! - [`Subsystem`]: the vertical run assembles the track's vertical
//!   subsystem only (exact: the linear track splits into a vertical and a
//!   lateral part, see [`crate::track::model`]); the full run all of it.
//! - [`default_start`]: where the vehicle starts when the case does not say
//!   (1 m of rigid track before the flexible rail, or the `lead_in`).
//! - [`monitor_margin`]: what the monitored zone discards at each end (the
//!   seed's end zone, plus the longest wheelset spacing in full runs).
//! - [`synthetic_extent`]: the stretch a synthetic irregularity is realised
//!   over (a fixed stretch, or one that follows the run).
//!
//! The rest is common: the track file and options, the voids, the run's
//! end (the last wheel at the end of the flexible rail), the time step and
//! the output interval.

use super::irregularity::read_irregularity_column;
use super::{
    CaseError, CaseFile, DEFAULT_LEAD_IN, RAIL_CROWN_RADIUS, SimMode, TrackModelKind, VoidEnd,
    VoidSpec,
};
use crate::config::ConfigError;
use crate::contact::ProfileKind;
use crate::contact::hertz::{Elastic, hertz_constant_radii};
use crate::contact::profile::resolve_profile;
use crate::embedded::{Kind, path_in, resolve_in};
use crate::frame::Rail;
use crate::solver::curve::TrackGeometry;
use crate::solver::full::ContactModels;
use crate::solver::irregularity::Component;
use crate::solver::moving_track::MovingTrack;
use crate::solver::problem::{FullOptions, Irregularity, RunSpec, TrackRef, VerticalOptions};
use crate::solver::scheme::Newmark;
use crate::solver::vehicle::{MovingForce, VehicleInput, VehicleModel};
use crate::standards::layout::{Layout, LayoutError, is_pattern};
use crate::track::{RailEnds, Subsystem, TrackModel, TrackOptions, TrackParams};
use crate::units::{Force, Length};
use crate::vehicle::{Mode, Vehicle};
use std::path::Path;

/// A void layout or hand-written void that does not fit the flexible
/// section.
#[derive(Debug, thiserror::Error)]
pub enum VoidError {
    /// The layout is longer than the section.
    #[error("the layout has {layout} sleepers but the flexible section has {sleepers}")]
    LayoutTooLong {
        /// Sleepers of the layout.
        layout: usize,
        /// Sleepers of the section.
        sleepers: usize,
    },
    /// A void on a sleeper the section does not have.
    #[error("sleeper {sleeper} does not exist (0 to {})", sleepers - 1)]
    NoSuchSleeper {
        /// Which entry of the void list.
        entry: usize,
        /// Its sleeper.
        sleeper: usize,
        /// Sleepers of the section.
        sleepers: usize,
    },
    /// The layout string or file.
    #[error(transparent)]
    Layout(#[from] LayoutError),
}

/// The void gaps `[left, right]` per sleeper of a section of `sleepers`
/// sleepers at `spacing`: a layout (an S/V string whose V sleepers get
/// `gap`, or a CSV of measured voids, relative to `base`), then the voids
/// written by hand on top of it.
pub fn void_gaps(
    sleepers: usize,
    spacing: Length,
    layout: Option<&str>,
    gap: Length,
    voids: &[VoidSpec],
    base: Option<&Path>,
) -> Result<Vec<[f64; 2]>, VoidError> {
    let mut gaps = vec![[0.0; 2]; sleepers];
    if let Some(l) = layout {
        let layout = if is_pattern(l) {
            Layout::from_pattern(l, spacing, gap)?
        } else {
            Layout::load_csv(&path_in(l, base))?
        };
        if layout.len() > sleepers {
            return Err(VoidError::LayoutTooLong {
                layout: layout.len(),
                sleepers,
            });
        }
        for (i, g) in layout.gaps().into_iter().enumerate() {
            gaps[i] = [g, g];
        }
    }
    for (entry, v) in voids.iter().enumerate() {
        if v.sleeper >= sleepers {
            return Err(VoidError::NoSuchSleeper {
                entry,
                sleeper: v.sleeper,
                sleepers,
            });
        }
        let g = &mut gaps[v.sleeper];
        match v.end {
            VoidEnd::Both => *g = [v.gap.0, v.gap.0],
            VoidEnd::Left => g[0] = v.gap.0,
            VoidEnd::Right => g[1] = v.gap.0,
        }
    }
    Ok(gaps)
}

/// The track part of a case: the file, the options with the voids.
fn track_options(
    case: &CaseFile,
    params: &TrackParams,
    subsystem: Subsystem,
    base: Option<&Path>,
) -> Result<TrackOptions, CaseError> {
    let mut o = TrackOptions::defaults(params);
    o.subsystem = subsystem;
    // The rails end on the static continuation of the track unless the
    // case asks for the seed's pinned ends.
    o.ends = case.rail_ends.unwrap_or(RailEnds::Elastic);
    if let Some(n) = case.sleepers {
        o.sleepers = n;
    }
    if let Some(e) = case.elements_per_bay {
        o.elements_per_bay = e;
    }
    if let Some(k) = case.ballast_stiffness {
        o.ballast_stiffness = k.0;
    }
    o.gaps = void_gaps(
        o.sleepers,
        params.sleeper.spacing,
        case.layout.as_deref(),
        case.gap,
        &case.voids,
        base,
    )
    .map_err(|e| match e {
        VoidError::Layout(e) => CaseError::Layout(e),
        VoidError::LayoutTooLong { .. } => {
            ConfigError::new(case.origin(), "layout", e.to_string()).into()
        }
        VoidError::NoSuchSleeper { entry, .. } => ConfigError::new(
            case.origin(),
            format!("voids[{entry}].sleeper"),
            e.to_string(),
        )
        .into(),
    })?;
    Ok(o)
}

/// The track subsystem a mode assembles: the vertical run needs only the
/// vertical one (rail `w`, `φ`, `ψ_w`; sleeper `z`, `φ_s`), which the
/// linear track model holds exactly apart from the lateral one.
fn subsystem(mode: SimMode) -> Subsystem {
    match mode {
        SimMode::Vertical => Subsystem::Vertical,
        SimMode::Full => Subsystem::Full,
    }
}

/// Where the vehicle's reference point starts when the case gives no
/// `start_position`, for the flexible rail starting at `x0`, the curve
/// reached at `curve_start` and the leading wheel `xmax` ahead of the
/// reference point.
///
/// - Vertical: the leading wheel 1 m before the flexible rail. The
///   vertical method starts from the static equilibrium of the whole
///   coupled system, so nothing is left to settle.
/// - Full: `lead_in` (default [`DEFAULT_LEAD_IN`]) of rigid track before
///   the flexible rail, and on a curve with a transition 5 m before the
///   transition. The full method settles the vehicle into its
///   quasi-static curving state on the rigid track by pseudo-transient
///   continuation; the lead-in lets what is left of that start die away.
pub fn default_start(case: &CaseFile, mode: SimMode, x0: f64, curve_start: f64, xmax: f64) -> f64 {
    match mode {
        SimMode::Vertical => x0 - 1.0 - xmax,
        SimMode::Full => match case.transition {
            Some(t) if case.radius.is_some() => curve_start - t.0 - 5.0 - xmax,
            _ => x0 - lead_in(case) - xmax,
        },
    }
}

/// The rigid track run before the flexible section in full mode, m.
fn lead_in(case: &CaseFile) -> f64 {
    case.lead_in.map_or(DEFAULT_LEAD_IN, |l| l.0)
}

/// The length the monitored zone discards at each end of the flexible
/// section, for a vehicle with wheelsets at `wheel_x` (vehicle frame).
///
/// - Vertical: the end zone `1.25·π·L` of seed section 5, where the
///   flexible section's pinned ends still show (the margin the seed's
///   results and the reference study `seed-tangent` are computed with).
/// - Full: that end zone plus the longest distance between adjacent
///   wheelsets, because a wheelset entering or leaving the flexible rail
///   shakes its bogie, in the full model laterally too, and so the
///   wheelset behind or ahead of it, still inside. (The same reason holds
///   for the vertical bogie; the vertical runs keep the seed's margin so
///   that their results stay those the seed comparison was made with.)
pub fn monitor_margin(mode: SimMode, params: &TrackParams, ballast_k: f64, wheel_x: &[f64]) -> f64 {
    let end_zone = params.end_zone_length(ballast_k);
    match mode {
        SimMode::Vertical => end_zone,
        SimMode::Full => {
            let mut xs = wheel_x.to_vec();
            xs.sort_by(|a, b| a.total_cmp(b));
            xs.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
            let base = xs.windows(2).map(|w| w[1] - w[0]).fold(0.0, f64::max);
            end_zone + base
        }
    }
}

/// Why [`monitor_margin`] discards what it does, for messages.
fn margin_reason(mode: SimMode) -> &'static str {
    match mode {
        SimMode::Vertical => "1.25·π·L of seed section 5",
        SimMode::Full => "1.25·π·L of seed section 5 plus the longest wheelset spacing",
    }
}

/// The stretch `[from, to]` (m) over which a synthetic irregularity is
/// realised (every 0.05 m, linear in between, zero outside), for a run
/// starting at `start_x` on a flexible rail ending at `x1`.
///
/// - Vertical: the fixed stretch −200 m to 400 m, which holds every
///   vertical run of a section the track files allow from its default
///   start.
/// - Full: from 20 m before the start to 20 m after the flexible rail,
///   because the full run's lead-in and transition can start it far
///   before the section.
///
/// The realisation is a sum of cosines sampled from `from` on, so the
/// stretch sets the sample points and thereby the interpolated profile:
/// unifying the two would change the results of every synthetic case.
pub fn synthetic_extent(mode: SimMode, start_x: f64, x1: f64) -> (f64, f64) {
    match mode {
        SimMode::Vertical => (-200.0, 400.0),
        SimMode::Full => (start_x - 20.0, x1 + 20.0),
    }
}

/// The rail irregularity of one component: the case's file (`column` for
/// both rails, or `left_mm`/`right_mm`), else its synthetic spectrum over
/// `extent`, else none.
fn irregularity(
    case: &CaseFile,
    file: &Option<String>,
    column: &str,
    component: Component,
    extent: (f64, f64),
    base: Option<&Path>,
) -> Result<Option<Irregularity>, CaseError> {
    Ok(match (file, &case.synthetic_irregularity) {
        (Some(p), _) => Some(read_irregularity_column(&path_in(p, base), column)?),
        (None, Some(si)) => Some(si.realise(component, extent.0, extent.1, 0.05)),
        (None, None) => None,
    })
}

/// The monitored zone `(x0 + margin, x1 - margin)` of the flexible rail
/// `(x0, x1)`, or an error on field `sleepers` when no sleeper stands in it
/// (every maximum would be empty).
fn monitored_zone(
    case: &CaseFile,
    model: &TrackModel,
    margin: f64,
    why: &str,
) -> Result<(f64, f64), CaseError> {
    let (x0, x1) = model.rail_range();
    let zone = (x0 + margin, x1 - margin);
    let n = model.n_sleepers();
    let inside = (0..n)
        .map(|i| model.sleeper_x(i))
        .any(|x| x >= zone.0 && x <= zone.1);
    if inside {
        return Ok(zone);
    }
    let spacing = if n > 1 { model.sleeper_x(1) } else { x1 - x0 };
    let needed = ((2.0 * margin) / spacing).ceil() as usize + 2;
    Err(ConfigError::new(
        case.origin(),
        "sleepers",
        format!(
            "{n} sleepers leave no sleeper in the monitored zone: the flexible rail is {:.2} m long and {margin:.2} m is discarded at each end ({why}); give at least {needed} sleepers",
            x1 - x0
        ),
    )
    .into())
}

/// How a case runs: the method with its vehicle, contact and own options.
// One per case, built once and never moved in a loop: no box needed.
#[allow(clippy::large_enum_variant)]
pub enum Method {
    /// The vertical method: a vehicle or moving forces, one Hertz contact
    /// per wheel.
    Vertical {
        /// What runs over the track.
        input: VehicleInput,
        /// The contact law and Hertz constants.
        options: VerticalOptions,
    },
    /// The full 3D method: profile contact with FASTSIM.
    Full {
        /// The vehicle.
        vehicle: VehicleModel,
        /// The wheel-rail contact.
        contact: ContactModels,
        /// The geometry, alignment and initial offset.
        options: FullOptions,
    },
}

/// A case ready to run.
pub struct CaseSetup {
    /// The track file.
    pub params: TrackParams,
    /// The track options (with the voids).
    pub options: TrackOptions,
    /// The flexible track.
    pub model: TrackModel,
    /// The moving-track baseline, when the case asks for it.
    pub moving: Option<MovingTrack>,
    /// The run settings both methods share.
    pub spec: RunSpec,
    /// The method.
    pub method: Method,
    /// The vehicle's name for reports.
    pub vehicle_name: String,
    /// Each wheel's position in the vehicle frame, rail and wheelset.
    pub wheels: Vec<(f64, Rail, usize)>,
    /// The monitored zone, m.
    pub zone: (f64, f64),
    /// The length the zone discards at each end of the flexible rail, m.
    pub end_zone: f64,
    /// The plan and cant.
    pub geometry: TrackGeometry,
    /// The vehicle reference position at t = 0, m.
    pub start_x: f64,
}

/// The vehicle of a case in the vertical mode: a multibody vehicle, or
/// `load:FORCE` (one constant force per rail); with its wheelsets.
fn vertical_input(
    case: &CaseFile,
    base: Option<&Path>,
) -> Result<(VehicleInput, usize), CaseError> {
    if let Some(f) = case.vehicle.strip_prefix("load:") {
        let force: Force = f.parse().map_err(|e: crate::units::UnitError| {
            ConfigError::new(case.origin(), "vehicle", format!("load:FORCE: {e}"))
        })?;
        let r = &crate::ranges::MOVING_LOAD;
        if !r.contains(force.0) {
            return Err(ConfigError::new(
                case.origin(),
                "vehicle",
                format!("load:FORCE {}", r.message(&format!("{} N", force.0))),
            )
            .into());
        }
        let forces = Rail::BOTH
            .iter()
            .map(|&rail| MovingForce {
                x: 0.0,
                rail,
                force: force.0,
            })
            .collect();
        return Ok((
            VehicleInput::MovingForces {
                name: format!("moving force {:.1} kN per rail", force.kn()),
                forces,
            },
            1,
        ));
    }
    let vsrc = resolve_in(Kind::Vehicle, &case.vehicle, base)?;
    let v = Vehicle::from_yaml(&vsrc.text, &vsrc.origin)?;
    let model = VehicleModel::new(&v, Mode::Vertical)?;
    let n = model.wheelsets.len();
    Ok((VehicleInput::Dynamic(model), n))
}

/// A wheel or rail profile argument: a file relative to `base`, else a
/// built-in name or a path as given.
fn profile(
    arg: &str,
    kind: ProfileKind,
    base: Option<&Path>,
) -> Result<crate::contact::Profile, CaseError> {
    let p = path_in(arg, base);
    let arg = if p.is_file() {
        p.display().to_string()
    } else {
        arg.to_string()
    };
    resolve_profile(&arg, kind)
        .map_err(|e| CaseError::Config(ConfigError::new("case", "profile", e.to_string())))
}

/// The vehicle of a case in the full mode with its wheel-rail contact.
fn full_vehicle(
    case: &CaseFile,
    params: &TrackParams,
    base: Option<&Path>,
) -> Result<(VehicleModel, ContactModels), CaseError> {
    if case.vehicle.starts_with("load:") {
        return Err(ConfigError::new(
            case.origin(),
            "vehicle",
            "a moving force has no wheels to steer: the full (3D) model needs a vehicle",
        )
        .into());
    }
    let vsrc = resolve_in(Kind::Vehicle, &case.vehicle, base)?;
    let vehicle = Vehicle::from_yaml(&vsrc.text, &vsrc.origin)?;
    let fv = VehicleModel::new(&vehicle, Mode::Full)?;
    let wheel = profile(&case.wheel_profile, ProfileKind::Wheel, base)?;
    let rail = profile(&case.rail_profile, ProfileKind::Rail, base)?;
    let contact = ContactModels::on_track(&fv, &wheel, &rail, params, case.friction)?;
    Ok((fv, contact))
}

/// A start position the run can use: before the end of the run (else it
/// would run no step) and at most [`crate::ranges::START_POSITION`]'s
/// length before the flexible rail starting at `x0`.
fn check_start(case: &CaseFile, start_x: f64, end_x: f64, x0: f64) -> Result<(), CaseError> {
    let Some(p) = case.start_position else {
        return Ok(());
    };
    let r = &crate::ranges::START_POSITION;
    let earliest = x0 + r.min;
    if case.duration.is_none() && start_x >= end_x {
        return Err(ConfigError::new(
            case.origin(),
            "start_position",
            format!(
                "{} m is at or beyond the end of the run ({end_x:.3} m, where the last wheel leaves the flexible section): the run would take no step",
                p.0
            ),
        )
        .into());
    }
    if start_x < earliest {
        return Err(ConfigError::new(
            case.origin(),
            "start_position",
            format!(
                "{} m is more than {} m before the flexible section (it starts at {x0:.3} m): allowed {}",
                p.0, -r.min, r.text
            ),
        )
        .into());
    }
    Ok(())
}

/// The work of a run, DOF-steps: its time steps times `dofs`.
pub fn work_estimate(spec: &RunSpec, dofs: usize) -> (f64, f64) {
    let steps = if spec.duration > 0.0 {
        spec.duration / spec.dt
    } else {
        (spec.end_x - spec.start_x).max(0.0) / (spec.speed * spec.dt)
    };
    (steps, steps * dofs as f64)
}

/// Refuses a case whose work estimate is above its `max_work` (default
/// [`crate::ranges::DEFAULT_MAX_WORK`]), with the estimate, the limit and
/// how to raise it.
fn check_work(case: &CaseFile, spec: &RunSpec, dofs: usize) -> Result<(), CaseError> {
    let limit = case.max_work.unwrap_or(crate::ranges::DEFAULT_MAX_WORK);
    let (steps, work) = work_estimate(spec, dofs);
    if work.is_finite() && work <= limit {
        return Ok(());
    }
    Err(ConfigError::new(
        case.origin(),
        "max_work",
        format!(
            "the run would take about {steps:.3e} time steps × {dofs} degrees of freedom = {work:.2e} DOF-steps, above the limit of {limit:.2e} (the speed, dt, start_position or duration set the steps); raise it with `max_work: {:.0e}` in the case (in a study: under `case:`) or `--max-work` on simulate",
            (work * 1.1).min(crate::ranges::WORK.max)
        ),
    )
    .into())
}

/// Resolves and reads the files case `case` refers to (its track, its
/// vehicle unless it is a moving force, and in the full mode its wheel and
/// rail profiles) without building anything: what the plan stage checks
/// of every distinct combination before any case is simulated.
pub fn check_inputs(case: &CaseFile, base: Option<&Path>) -> Result<(), CaseError> {
    let tsrc = resolve_in(Kind::Track, &case.track, base)?;
    TrackParams::from_yaml(&tsrc.text, &tsrc.origin)?;
    if !case.vehicle.starts_with("load:") {
        let vsrc = resolve_in(Kind::Vehicle, &case.vehicle, base)?;
        Vehicle::from_yaml(&vsrc.text, &vsrc.origin)?;
    }
    if case.mode() == SimMode::Full {
        profile(&case.wheel_profile, ProfileKind::Wheel, base)?;
        profile(&case.rail_profile, ProfileKind::Rail, base)?;
    }
    Ok(())
}

/// Builds a case: the one path of both modes.
pub fn build(case: &CaseFile, base: Option<&Path>) -> Result<CaseSetup, CaseError> {
    let mode = case.mode();
    let tsrc = resolve_in(Kind::Track, &case.track, base)?;
    let params = TrackParams::from_yaml(&tsrc.text, &tsrc.origin)?;
    let options_track = track_options(case, &params, subsystem(mode), base)?;
    let model = TrackModel::new(&params, &options_track)?;
    // The vehicle: what the method needs of it, and each wheel's offset, rail
    // and wheelset.
    let (vehicle, wheels, vehicle_name) = match mode {
        SimMode::Vertical => {
            let (input, wheelsets) = vertical_input(case, base)?;
            let wheels = input
                .wheel_positions()
                .iter()
                .zip(input.wheelsets())
                .map(|(&(x, r), w)| (x, r, w))
                .collect::<Vec<_>>();
            let name = input.name().to_string();
            (Vehicles::Vertical(input, wheelsets), wheels, name)
        }
        SimMode::Full => {
            let (fv, contact) = full_vehicle(case, &params, base)?;
            let wheels = fv
                .wheelsets
                .iter()
                .enumerate()
                .flat_map(|(w, ws)| Rail::BOTH.map(|r| (ws.x, r, w)))
                .collect();
            let name = fv.name.clone();
            (Vehicles::Full(fv, contact), wheels, name)
        }
    };
    let wheel_x: Vec<f64> = match &vehicle {
        Vehicles::Vertical(..) => wheels.iter().map(|w| w.0).collect(),
        Vehicles::Full(fv, _) => fv.wheelsets.iter().map(|w| w.x).collect(),
    };
    let end_zone = monitor_margin(mode, &params, options_track.ballast_stiffness, &wheel_x);
    let zone = monitored_zone(case, &model, end_zone, margin_reason(mode))?;
    let (x0, x1) = model.rail_range();
    let xmax = wheel_x.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let xmin = wheel_x.iter().copied().fold(f64::INFINITY, f64::min);
    let curve_start = x0 - lead_in(case);
    let g = 2.0 * params.sleeper.rail_seat_half_distance.0;
    // The vertical model has no plan geometry: tangent track.
    let geometry = match mode {
        SimMode::Vertical => TrackGeometry::tangent(g),
        SimMode::Full => case.geometry(g, curve_start),
    };
    let start_x = case
        .start_position
        .map_or_else(|| default_start(case, mode, x0, curve_start, xmax), |p| p.0);
    let end_x = x1 - xmin;
    check_start(case, start_x, end_x, x0)?;
    let extent = synthetic_extent(mode, start_x, x1);
    let vertical_irregularity = irregularity(
        case,
        &case.irregularity,
        "vertical_mm",
        Component::Vertical,
        extent,
        base,
    )?;
    let output_every = ((case.outputs.interval.0 / case.dt.0) + 1e-9)
        .floor()
        .max(1.0) as usize;
    let spec = RunSpec {
        speed: case.speed.0,
        dt: case.dt.0,
        scheme: Newmark::AVERAGE_ACCELERATION,
        start_x,
        end_x,
        duration: case.duration.map_or(0.0, |d| d.0),
        monitor: zone,
        output_every,
        irregularity: vertical_irregularity,
    };
    check_work(case, &spec, model.n_dof)?;
    let (method, moving) = match vehicle {
        Vehicles::Vertical(input, wheelsets) => {
            let hertz_constants = match &input {
                VehicleInput::Dynamic(v) => v
                    .wheels
                    .iter()
                    .map(|w| {
                        hertz_constant_radii(w.radius, RAIL_CROWN_RADIUS, None, &Elastic::default())
                    })
                    .collect::<Result<Vec<_>, _>>()?,
                VehicleInput::MovingForces { .. } => Vec::new(),
            };
            let options = VerticalOptions {
                contact: case.contact,
                hertz_constants,
                energy: false,
            };
            let moving = match case.track_model {
                TrackModelKind::Flexible => None,
                TrackModelKind::Moving => {
                    Some(MovingTrack::new(&params, &options_track, wheelsets)?)
                }
            };
            (Method::Vertical { input, options }, moving)
        }
        Vehicles::Full(vehicle, contact) => {
            let lateral_irregularity = irregularity(
                case,
                &case.lateral_irregularity,
                "lateral_mm",
                Component::Lateral,
                extent,
                base,
            )?;
            let options = FullOptions {
                geometry,
                lateral_irregularity,
                initial_offset: case.initial_offset.map_or(0.0, |l| l.0),
            };
            let moving = match case.track_model {
                TrackModelKind::Flexible => None,
                TrackModelKind::Moving => Some(MovingTrack::new_full(
                    &params,
                    &options_track,
                    vehicle.wheelsets.len(),
                )?),
            };
            (
                Method::Full {
                    vehicle,
                    contact,
                    options,
                },
                moving,
            )
        }
    };
    Ok(CaseSetup {
        params,
        options: options_track,
        model,
        moving,
        spec,
        method,
        vehicle_name,
        wheels,
        zone,
        end_zone,
        geometry,
        start_x,
    })
}

/// The vehicle of either mode while the case is built.
enum Vehicles {
    Vertical(VehicleInput, usize),
    Full(VehicleModel, ContactModels),
}

impl CaseSetup {
    /// The track the run uses: the moving-track baseline when the case asks
    /// for it, else the flexible track.
    pub fn track(&self) -> TrackRef<'_> {
        match &self.moving {
            Some(m) => TrackRef::Moving(m),
            None => TrackRef::Flexible(&self.model),
        }
    }
}

/// What a stability (hunting) check runs: the full vehicle, its contact on
/// the track's layout, and a short flexible track (the runs stay on the
/// rigid track before it; its static state is the start).
pub struct StabilitySetup {
    /// The vehicle in full mode.
    pub vehicle: VehicleModel,
    /// The wheel-rail contact.
    pub contact: ContactModels,
    /// The track model.
    pub track: TrackModel,
}

/// Builds the stability check of `vehicle` with profiles `wheel` and
/// `rail` on the track of `params` at friction `friction`.
pub fn stability_setup(
    vehicle: &Vehicle,
    params: &TrackParams,
    wheel: &crate::contact::Profile,
    rail: &crate::contact::Profile,
    friction: f64,
) -> Result<StabilitySetup, CaseError> {
    let fv = VehicleModel::new(vehicle, Mode::Full)?;
    let contact = ContactModels::on_track(&fv, wheel, rail, params, friction)?;
    let mut o = TrackOptions::defaults(params);
    o.subsystem = Subsystem::Full;
    o.sleepers = 3;
    let track = TrackModel::new(params, &o)?;
    Ok(StabilitySetup {
        vehicle: fv,
        contact,
        track,
    })
}
