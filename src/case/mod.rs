//! A simulation case: the YAML case file, its validation, the run, and its
//! output files (`summary.json` and Parquet time histories).
//!
//! ```yaml
//! name: one-void-161kmh            # optional
//! vehicle: class91                 # built-in name, path, or "load:107.5kN" (a constant force per rail)
//! track: ballasted-60e1            # built-in name or path
//! speed: 161 km/h
//! ballast_stiffness: 60 kN/mm      # optional: the track file's default
//! layout: SSSSSSSSSSSSSSSSSSSSSSSSSV  # optional: S/V string (sleeper 0 first) or a CSV of measured voids
//! voids: [{sleeper: 25, gap: 7 mm, end: both}]   # optional, added to the layout
//! gap: 7 mm                        # gap of the V sleepers of a layout string
//! sleepers: 50                     # flexible section (default: the track file's)
//! elements_per_bay: 8
//! dt: 1e-4 s
//! contact: hertz                   # or linear (the seed's simplified linear contact)
//! track_model: flexible            # or moving (the seed's standard moving track)
//! irregularity: rail-top.csv       # optional: position_m and vertical_mm (or left_mm, right_mm)
//! outputs: {interval: 0.5 ms, histories: true}
//! ```
//!
//! Relative paths inside a case file are relative to its folder.
//!
//! Geometry of a run: sleeper 0 at x = 0; the leading wheel starts 1 m
//! before the flexible rail (on rigid track, in static equilibrium) and the
//! run ends when the last wheel reaches the end of the flexible rail.
//! Maxima are taken over the monitored zone: the flexible rail less the end
//! length `1.25·π·L` of seed section 5 at each end (sleepers in it; wheels
//! while in it).

use crate::config::{Checker, ConfigError, parse_yaml};
use crate::contact::hertz::{Elastic, hertz_constant_radii};
use crate::embedded::{self, Kind, path_in, resolve_in};
use crate::frame::Rail;
use crate::solver::contact_law::ContactLaw;
use crate::solver::curve::{CurveDirection, TrackGeometry};
use crate::solver::full::{
    ContactModels, FullResult, FullSimulation, FullSpec, FullTrack, FullVehicle,
};
use crate::solver::irregularity::{Component, SyntheticIrregularity};
use crate::solver::moving_track::MovingTrack;
use crate::solver::scheme::Newmark;
use crate::solver::vehicle_input::{MovingForce, VehicleDynamics, VehicleInput};
use crate::solver::vertical::{
    Irregularity, RunResult, RunSpec, Simulation, SolverError, TrackRef,
};
use crate::standards::layout::{Layout, is_pattern};
use crate::table::{TableError, write_parquet};
use crate::track::{Subsystem, TrackModel, TrackOptions, TrackParams};
use crate::units::{Force, Length, Speed, Stiffness, Time};
use crate::vehicle::{Mode, Vehicle};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// Which end(s) of a sleeper a void is under.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum VoidEnd {
    /// Both ends.
    #[default]
    Both,
    /// The left end.
    Left,
    /// The right end.
    Right,
}

/// One voided sleeper written by hand.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VoidSpec {
    /// Sleeper index (0 at x = 0).
    pub sleeper: usize,
    /// The gap, >= 0.
    pub gap: Length,
    /// Which end(s).
    #[serde(default)]
    pub end: VoidEnd,
}

/// Which track model.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum TrackModelKind {
    /// The flexible track system model (FTSM).
    #[default]
    Flexible,
    /// The seed's standard moving-track model.
    Moving,
}

/// Which dynamics.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum SimMode {
    /// Vertical dynamics (bodies in bounce, pitch, roll; wheelsets vertical
    /// and roll), one Hertz contact per wheel: the default on tangent track.
    Vertical,
    /// The full 3D vehicle with profile contact and FASTSIM: the default on curves.
    Full,
}

/// What the run records.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Outputs {
    /// Time between history samples (maxima are taken at every step), >= dt.
    #[serde(default = "default_interval")]
    pub interval: Time,
    /// Write the Parquet time histories.
    #[serde(default = "default_true")]
    pub histories: bool,
}

impl Default for Outputs {
    fn default() -> Self {
        Outputs {
            interval: default_interval(),
            histories: true,
        }
    }
}

fn default_interval() -> Time {
    Time(5e-4)
}
fn default_true() -> bool {
    true
}
fn default_track() -> String {
    embedded::DEFAULT_TRACK.into()
}
fn default_gap() -> Length {
    Length(0.007)
}
/// The default time step: 0.1 ms (see the solver's notes on convergence).
pub const DEFAULT_DT: f64 = 1e-4;
fn default_dt() -> Time {
    Time(DEFAULT_DT)
}

/// The largest cant a case (or a site) may have: 200 mm, a bound above the
/// cants in use on standard-gauge lines (EN 13803 allows up to 180 mm on
/// plain line).
pub const MAX_CANT: Length = Length(0.2);

/// A case file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CaseFile {
    /// A name for reports.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// Vehicle: built-in name, path, or `load:FORCE` (one constant force per rail).
    pub vehicle: String,
    /// Track: built-in name or path.
    #[serde(default = "default_track")]
    pub track: String,
    /// Forward speed, >= 0 (0 needs `duration`).
    pub speed: Speed,
    /// Vertical ballast stiffness per sleeper end (default: the track file's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ballast_stiffness: Option<Stiffness>,
    /// A void layout: S/V string (sleeper 0 first) or a CSV path.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub layout: Option<String>,
    /// Voids written by hand (added to the layout).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub voids: Vec<VoidSpec>,
    /// Gap of the V sleepers of a layout string.
    #[serde(default = "default_gap")]
    pub gap: Length,
    /// Number of sleepers of the flexible section (default: the track file's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sleepers: Option<usize>,
    /// Rail elements per bay (default: the track file's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub elements_per_bay: Option<usize>,
    /// Time step, in (0, 1 ms].
    #[serde(default = "default_dt")]
    pub dt: Time,
    /// Normal contact law.
    #[serde(default = "default_contact")]
    pub contact: ContactLaw,
    /// Track model.
    #[serde(default)]
    pub track_model: TrackModelKind,
    /// Vertical rail irregularity CSV.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub irregularity: Option<String>,
    /// Vehicle reference position at t = 0 (default: the leading wheel 1 m before the flexible rail).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub start_position: Option<Length>,
    /// Duration of a zero-speed run.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub duration: Option<Time>,
    /// Outputs.
    #[serde(default)]
    pub outputs: Outputs,
    /// Dynamics (default: vertical on tangent track, full on a curve).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mode: Option<SimMode>,
    /// Curve radius (none: tangent track), in [100 m, 100 km].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub radius: Option<Length>,
    /// Cant (superelevation of the high rail), in [0, 200 mm].
    #[serde(default, skip_serializing_if = "is_zero_length")]
    pub cant: Length,
    /// Transition (clothoid with linear cant ramp) before the curve, ending
    /// `lead_in` before the flexible section (none: the curve everywhere).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub transition: Option<Length>,
    /// Which way the curve turns.
    #[serde(default, skip_serializing_if = "is_default_direction")]
    pub curve_direction: CurveDirection,
    /// Wheel-rail friction coefficient, in [0, 1] (full mode).
    #[serde(
        default = "default_friction",
        skip_serializing_if = "is_default_friction"
    )]
    pub friction: f64,
    /// Wheel profile: `s1002` or a profile file (full mode).
    #[serde(
        default = "default_wheel_profile",
        skip_serializing_if = "is_default_wheel_profile"
    )]
    pub wheel_profile: String,
    /// Rail profile: `60e1` or a profile file (full mode).
    #[serde(
        default = "default_rail_profile",
        skip_serializing_if = "is_default_rail_profile"
    )]
    pub rail_profile: String,
    /// Lateral rail irregularity (alignment) CSV: `position_m` and `lateral_mm`
    /// (or `left_mm`, `right_mm`), positive to the right (full mode).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lateral_irregularity: Option<String>,
    /// Rigid track run before the flexible section (full mode; default 15 m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lead_in: Option<Length>,
    /// Lateral offset of every wheelset and body at the start (full mode, stability checks).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub initial_offset: Option<Length>,
    /// Synthetic vertical (and, in full mode, lateral) rail irregularities
    /// from the FRA track-class spectra with a fixed seed, for cases without a
    /// measured file (a file given in `irregularity` / `lateral_irregularity` wins).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub synthetic_irregularity: Option<SyntheticIrregularity>,
}

fn is_zero_length(l: &Length) -> bool {
    l.0 == 0.0
}
fn is_default_direction(d: &CurveDirection) -> bool {
    *d == CurveDirection::default()
}
/// The default friction coefficient: 0.3, a dry rail (assumption; the seed
/// does not give it).
pub const DEFAULT_FRICTION: f64 = 0.3;
fn default_friction() -> f64 {
    DEFAULT_FRICTION
}
fn is_default_friction(f: &f64) -> bool {
    *f == DEFAULT_FRICTION
}
fn default_wheel_profile() -> String {
    embedded::DEFAULT_WHEEL_PROFILE.into()
}
fn is_default_wheel_profile(s: &str) -> bool {
    s == embedded::DEFAULT_WHEEL_PROFILE
}
fn default_rail_profile() -> String {
    embedded::DEFAULT_RAIL_PROFILE.into()
}
fn is_default_rail_profile(s: &str) -> bool {
    s == embedded::DEFAULT_RAIL_PROFILE
}

fn default_contact() -> ContactLaw {
    ContactLaw::Hertz
}

/// A case that could not be prepared or run.
#[derive(Debug, thiserror::Error)]
pub enum CaseError {
    /// A bad input file or field.
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// The vehicle file.
    #[error(transparent)]
    Vehicle(#[from] crate::vehicle::VehicleError),
    /// The track model.
    #[error(transparent)]
    Track(#[from] crate::track::TrackError),
    /// A layout.
    #[error(transparent)]
    Layout(#[from] crate::standards::layout::LayoutError),
    /// The contact model.
    #[error(transparent)]
    Contact(#[from] crate::contact::ContactError),
    /// The run.
    #[error(transparent)]
    Solver(#[from] SolverError),
    /// An output file.
    #[error(transparent)]
    Table(#[from] TableError),
    /// summary.json.
    #[error(transparent)]
    File(#[from] crate::fsio::FileError),
}

/// Rail crown radius used for the Hertz constant of the vertical contact,
/// m (60E1: R300 head crown, EN 13674-1).
pub const RAIL_CROWN_RADIUS: f64 = 0.3;

impl CaseFile {
    /// Reads a case file's text; `origin` names it in errors.
    pub fn from_yaml(text: &str, origin: &str) -> Result<CaseFile, ConfigError> {
        let c: CaseFile = parse_yaml(text, origin)?;
        c.validate(origin)?;
        Ok(c)
    }

    /// Checks the ranges (the models check their own inputs again).
    pub fn validate(&self, origin: &str) -> Result<(), ConfigError> {
        let mut c = Checker::new(origin);
        c.in_range("speed", self.speed.0, 0.0, 150.0, "m/s");
        if self.speed.0 == 0.0 && self.duration.is_none() {
            c.fail(
                "duration",
                "a zero-speed run needs a duration (e.g. duration: 0.2 s)",
            );
        }
        c.in_range("dt", self.dt.0, 1e-7, 1e-3, "s");
        if let Some(k) = self.ballast_stiffness {
            c.positive("ballast_stiffness", k.0, "N/m");
        }
        c.non_negative("gap", self.gap.0, "m");
        for (i, v) in self.voids.iter().enumerate() {
            c.in_range(&format!("voids[{i}].gap"), v.gap.0, 0.0, 0.1, "m");
        }
        if self.outputs.interval.0 < self.dt.0 * (1.0 - 1e-9) {
            c.fail(
                "outputs.interval",
                format!(
                    "must be >= dt ({} s); got {} s",
                    self.dt.0, self.outputs.interval.0
                ),
            );
        }
        if let Some(d) = self.duration {
            c.positive("duration", d.0, "s");
        }
        if let Some(r) = self.radius {
            c.in_range("radius", r.0, 100.0, 1e5, "m");
        }
        c.in_range("cant", self.cant.0, 0.0, MAX_CANT.0, "m");
        if let Some(t) = self.transition {
            c.in_range("transition", t.0, 0.0, 1000.0, "m");
        }
        c.in_range("friction", self.friction, 0.0, 1.0, "");
        if let Some(l) = self.lead_in {
            c.in_range("lead_in", l.0, 0.0, 1000.0, "m");
        }
        if let Some(o) = self.initial_offset {
            c.in_range("initial_offset", o.0, -0.01, 0.01, "m");
        }
        if let Some(si) = &self.synthetic_irregularity
            && let Err(m) = si.validate()
        {
            c.fail("synthetic_irregularity", m);
        }
        if self.mode() == SimMode::Full && self.speed.0 == 0.0 {
            c.fail("speed", "a full (3D) run needs a speed > 0");
        }
        if self.mode() == SimMode::Vertical && (self.radius.is_some() || self.cant.0 != 0.0) {
            c.fail(
                "mode",
                "curves and cant need the full model: mode: full (or leave mode out)",
            );
        }
        c.finish()
    }

    /// A case with every default: `vehicle` at `speed` over the default track.
    pub fn new(vehicle: &str, speed: Speed) -> CaseFile {
        serde_json::from_value(serde_json::json!({"vehicle": vehicle, "speed": speed.0}))
            .expect("the defaults of a case file deserialise")
    }

    /// The dynamics this case runs.
    pub fn mode(&self) -> SimMode {
        self.mode
            .unwrap_or(if self.radius.is_some() || self.cant.0 != 0.0 {
                SimMode::Full
            } else {
                SimMode::Vertical
            })
    }

    /// The plan and cant geometry, for rail-centre distance `g`, with the
    /// curve reached `curve_start` m along the track (after the transition).
    pub fn geometry(&self, g: f64, curve_start: f64) -> TrackGeometry {
        match self.radius {
            None => {
                let mut t = TrackGeometry::tangent(g);
                if self.cant.0 != 0.0 {
                    t.cant = self.cant.0;
                    t.cant_angle = (self.cant.0 / g).asin();
                }
                t
            }
            Some(r) => TrackGeometry::curve(
                r.0,
                self.cant.0,
                self.curve_direction,
                g,
                self.transition.map_or(0.0, |t| t.0),
                curve_start,
            ),
        }
    }

    /// A display name: the given name, or one made of the inputs.
    pub fn display_name(&self) -> String {
        self.name
            .clone()
            .unwrap_or_else(|| format!("{} at {:.0} km/h", self.vehicle, self.speed.kmh()))
    }
}

/// Reads an irregularity CSV: `position_m` and `vertical_mm` (both rails) or
/// `left_mm` and `right_mm`; positions strictly increasing.
pub fn read_irregularity(path: &Path) -> Result<Irregularity, ConfigError> {
    read_irregularity_column(path, "vertical_mm")
}

/// As [`read_irregularity`], with the both-rails column named `column`
/// (`vertical_mm` for the vertical profile, `lateral_mm` for alignment).
pub fn read_irregularity_column(path: &Path, column: &str) -> Result<Irregularity, ConfigError> {
    let origin = path.display().to_string();
    let err = |line: u64, msg: String| ConfigError::new(&origin, format!("line {line}"), msg);
    let mut rdr = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .trim(csv::Trim::All)
        .from_path(path)
        .map_err(|e| ConfigError::new(&origin, ".", format!("cannot read: {e}")))?;
    let headers = rdr
        .headers()
        .map_err(|e| ConfigError::new(&origin, "line 1", e.to_string()))?
        .clone();
    let col = |name: &str| headers.iter().position(|h| h == name);
    let xcol = col("position_m").ok_or_else(|| {
        err(1, format!("the header needs a `position_m` column and `{column}` (both rails) or `left_mm` and `right_mm`"))
    })?;
    let (lcol, rcol) = match (col(column), col("left_mm"), col("right_mm")) {
        (Some(v), _, _) => (v, v),
        (None, Some(l), Some(r)) => (l, r),
        _ => {
            return Err(err(
                1,
                format!("the header needs `{column}`, or both `left_mm` and `right_mm`"),
            ));
        }
    };
    let mut x = Vec::new();
    let mut z = [Vec::new(), Vec::new()];
    for rec in rdr.records() {
        let rec = rec.map_err(|e| err(e.position().map_or(0, |p| p.line()), e.to_string()))?;
        let line = rec.position().map_or(0, |p| p.line());
        let num = |c: usize, name: &str| -> Result<f64, ConfigError> {
            let t = rec.get(c).unwrap_or("");
            t.parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| err(line, format!("column `{name}`: `{t}` is not a number")))
        };
        let xi = num(xcol, "position_m")?;
        if let Some(&last) = x.last()
            && xi <= last
        {
            return Err(err(
                line,
                format!("positions must increase; {xi} m follows {last} m"),
            ));
        }
        x.push(xi);
        z[0].push(num(lcol, &headers[lcol])? * 1e-3);
        z[1].push(num(rcol, &headers[rcol])? * 1e-3);
    }
    if x.len() < 2 {
        return Err(ConfigError::new(
            &origin,
            ".",
            "an irregularity needs at least two rows",
        ));
    }
    Ok(Irregularity { x, z })
}

/// The result of one case.
#[derive(Debug)]
pub struct CaseOutput {
    /// The summary (what `summary.json` holds).
    pub summary: serde_json::Value,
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

fn extreme_json(
    e: &crate::solver::vertical::Extreme,
    what: &str,
    scale: f64,
    wheelsets: Option<&[usize]>,
    geometry: &TrackGeometry,
) -> serde_json::Value {
    if e.rail.is_none() {
        return serde_json::Value::Null;
    }
    let mut o = serde_json::json!({
        "value": e.value * scale,
        what: e.index,
        "rail": e.rail.map(|r| geometry.rail_label(r)),
        "time_s": e.time,
        "position_m": e.x,
    });
    if let Some(ws) = wheelsets {
        o["wheelset"] = serde_json::json!(ws[e.index]);
    }
    o
}

/// Runs a case. `base` is the folder relative paths are taken from.
pub fn run_case(case: &CaseFile, base: Option<&Path>) -> Result<CaseOutput, CaseError> {
    let tsrc = resolve_in(Kind::Track, &case.track, base)?;
    let params = TrackParams::from_yaml(&tsrc.text, &tsrc.origin)?;
    let mut o = TrackOptions::defaults(&params);
    o.subsystem = Subsystem::Vertical;
    if let Some(n) = case.sleepers {
        o.sleepers = n;
    }
    if let Some(e) = case.elements_per_bay {
        o.elements_per_bay = e;
    }
    if let Some(k) = case.ballast_stiffness {
        o.ballast_stiffness = k.0;
    }
    o.gaps = vec![[0.0; 2]; o.sleepers];
    if let Some(l) = &case.layout {
        let layout = if is_pattern(l) {
            Layout::from_pattern(l, params.sleeper.spacing, case.gap)?
        } else {
            Layout::load_csv(&path_in(l, base))?
        };
        if layout.len() > o.sleepers {
            return Err(ConfigError::new(
                "case",
                "layout",
                format!(
                    "the layout has {} sleepers but the flexible section has {}",
                    layout.len(),
                    o.sleepers
                ),
            )
            .into());
        }
        for (i, g) in layout.gaps().into_iter().enumerate() {
            o.gaps[i] = [g, g];
        }
    }
    for (i, v) in case.voids.iter().enumerate() {
        if v.sleeper >= o.sleepers {
            return Err(ConfigError::new(
                "case",
                format!("voids[{i}].sleeper"),
                format!(
                    "sleeper {} does not exist (0 to {})",
                    v.sleeper,
                    o.sleepers - 1
                ),
            )
            .into());
        }
        let g = &mut o.gaps[v.sleeper];
        match v.end {
            VoidEnd::Both => *g = [v.gap.0, v.gap.0],
            VoidEnd::Left => g[0] = v.gap.0,
            VoidEnd::Right => g[1] = v.gap.0,
        }
    }
    if case.mode() == SimMode::Full {
        return run_full(case, base, &params, o);
    }
    let model = TrackModel::new(&params, &o)?;

    // The vehicle.
    let (input, wheelsets) = if let Some(f) = case.vehicle.strip_prefix("load:") {
        let force: Force = f.parse().map_err(|e: crate::units::UnitError| {
            ConfigError::new("case", "vehicle", format!("load:FORCE: {e}"))
        })?;
        let forces = Rail::BOTH
            .iter()
            .map(|&rail| MovingForce {
                x: 0.0,
                rail,
                force: force.0,
            })
            .collect();
        (
            VehicleInput::MovingForces {
                name: format!("moving force {:.1} kN per rail", force.kn()),
                forces,
            },
            1,
        )
    } else {
        let vsrc = resolve_in(Kind::Vehicle, &case.vehicle, base)?;
        let v = Vehicle::from_yaml(&vsrc.text, &vsrc.origin)?;
        let sys = v.assemble(Mode::Vertical)?;
        let n = sys.wheelsets.len();
        (VehicleInput::Dynamic(VehicleDynamics::from_system(sys)), n)
    };
    let hertz_constants = match &input {
        VehicleInput::Dynamic(v) => v
            .wheels
            .iter()
            .map(|w| hertz_constant_radii(w.radius, RAIL_CROWN_RADIUS, None, &Elastic::default()))
            .collect::<Result<Vec<_>, _>>()?,
        VehicleInput::MovingForces { .. } => Vec::new(),
    };
    let irregularity = match (&case.irregularity, &case.synthetic_irregularity) {
        (Some(p), _) => Some(read_irregularity(&path_in(p, base))?),
        (None, Some(si)) => Some(si.realise(Component::Vertical, -200.0, 400.0, 0.05)),
        (None, None) => None,
    };

    let (x0, x1) = model.rail_range();
    let end_zone = params.end_zone_length(o.ballast_stiffness);
    let zone = monitored_zone(&model, end_zone, "1.25·π·L of seed section 5")?;
    let wheel_pos = input.wheel_positions();
    let xmax = wheel_pos
        .iter()
        .map(|w| w.0)
        .fold(f64::NEG_INFINITY, f64::max);
    let xmin = wheel_pos.iter().map(|w| w.0).fold(f64::INFINITY, f64::min);
    let start_x = case.start_position.map_or(x0 - 1.0 - xmax, |p| p.0);
    let output_every = ((case.outputs.interval.0 / case.dt.0) + 1e-9)
        .floor()
        .max(1.0) as usize;
    let spec = RunSpec {
        speed: case.speed.0,
        dt: case.dt.0,
        scheme: Newmark::AVERAGE_ACCELERATION,
        contact: case.contact,
        hertz_constants,
        start_x,
        end_x: x1 - xmin,
        duration: case.duration.map_or(0.0, |d| d.0),
        monitor: zone,
        output_every,
        irregularity,
        energy: false,
    };
    let moving;
    let track = match case.track_model {
        TrackModelKind::Flexible => TrackRef::Flexible(&model),
        TrackModelKind::Moving => {
            moving = MovingTrack::new(&params, &o, wheelsets)?;
            TrackRef::Moving(&moving)
        }
    };
    let result = Simulation::new(track, &input, spec)?.run()?;
    let ws_of: Vec<usize> = input.wheelsets();
    let wheels: Vec<(f64, Rail, usize)> = wheel_pos
        .iter()
        .zip(&ws_of)
        .map(|(&(x, r), &w)| (x, r, w))
        .collect();
    let geometry = TrackGeometry::tangent(2.0 * params.sleeper.rail_seat_half_distance.0);
    Ok(finish(
        case,
        &params,
        &o,
        input.name(),
        Finished {
            result,
            full: None,
            wheels,
            ws_of,
            zone,
            end_zone,
            geometry,
            start_x,
        },
    ))
}

/// What a run leaves for its outputs.
struct Finished {
    result: RunResult,
    full: Option<FullResult>,
    /// Each wheel's offset, rail and wheelset.
    wheels: Vec<(f64, Rail, usize)>,
    /// Each wheel's wheelset.
    ws_of: Vec<usize>,
    zone: (f64, f64),
    end_zone: f64,
    geometry: TrackGeometry,
    start_x: f64,
}

/// The case's outputs: the summary and the results.
fn finish(
    case: &CaseFile,
    params: &TrackParams,
    o: &TrackOptions,
    vehicle: &str,
    f: Finished,
) -> CaseOutput {
    let summary = summary_json(
        case,
        params,
        o,
        vehicle,
        &f.result,
        f.full.as_ref(),
        &f.ws_of,
        f.zone,
        f.end_zone,
        &f.geometry,
    );
    CaseOutput {
        summary,
        result: f.result,
        wheels: f.wheels,
        kinematics: (f.start_x, case.speed.0),
        spacing: params.sleeper.spacing.0,
        full: f.full,
        geometry: f.geometry,
    }
}

/// The length discarded at each end of the flexible section: the end zone
/// `1.25·π·L` of seed section 5, plus the longest distance between adjacent
/// wheelsets, because a wheelset entering or leaving the flexible rail shakes
/// its bogie and so the wheelset behind or ahead of it, still inside.
pub fn monitor_margin(params: &TrackParams, ballast_k: f64, wheel_x: &[f64]) -> f64 {
    let mut xs = wheel_x.to_vec();
    xs.sort_by(|a, b| a.total_cmp(b));
    xs.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
    let base = xs.windows(2).map(|w| w[1] - w[0]).fold(0.0, f64::max);
    params.end_zone_length(ballast_k) + base
}

/// The monitored zone `(x0 + margin, x1 - margin)` of the flexible rail
/// `(x0, x1)`, or an error on field `sleepers` when no sleeper stands in it
/// (every maximum would be empty).
fn monitored_zone(model: &TrackModel, margin: f64, why: &str) -> Result<(f64, f64), CaseError> {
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
        "case",
        "sleepers",
        format!(
            "{n} sleepers leave no sleeper in the monitored zone: the flexible rail is {:.2} m long and {margin:.2} m is discarded at each end ({why}); give at least {needed} sleepers",
            x1 - x0
        ),
    )
    .into())
}

#[allow(clippy::too_many_arguments)]
fn summary_json(
    case: &CaseFile,
    params: &TrackParams,
    o: &TrackOptions,
    vehicle: &str,
    result: &RunResult,
    full: Option<&FullResult>,
    ws_of: &[usize],
    zone: (f64, f64),
    end_zone: f64,
    geometry: &TrackGeometry,
) -> serde_json::Value {
    let mx = &result.maxima;
    let lbl = |r: Rail| geometry.rail_label(r);
    let mut max = serde_json::json!({
        "wheel_rail_force_kn": extreme_json(&mx.wheel_rail_force, "wheel", 1e-3, Some(ws_of), geometry),
        "pad_force_kn": extreme_json(&mx.pad_force, "sleeper", 1e-3, None, geometry),
        "ballast_force_kn": extreme_json(&mx.ballast_force, "sleeper", 1e-3, None, geometry),
        "rail_foot_stress_mpa": extreme_json(&mx.rail_foot_stress, "sleeper", 1e-6, None, geometry),
    });
    let mut sleepers: Vec<serde_json::Value> = result
        .sleepers
        .iter()
        .map(|s| {
            serde_json::json!({
                "index": s.index,
                "position_m": s.x,
                "max_pad_force_kn": s.pad.map(|v| v * 1e-3),
                "max_ballast_force_kn": s.ballast.map(|v| v * 1e-3),
                "max_rail_foot_stress_mpa": s.foot_stress.map(|v| v * 1e-6),
            })
        })
        .collect();
    if let Some(f) = full {
        let fm = &f.maxima;
        max["y_over_q"] = extreme_json(&fm.y_over_q, "wheel", 1.0, Some(ws_of), geometry);
        max["lateral_force_kn"] =
            extreme_json(&fm.lateral_force, "wheel", 1e-3, Some(ws_of), geometry);
        max["lateral_pad_force_kn"] =
            extreme_json(&fm.lateral_pad_force, "sleeper", 1e-3, None, geometry);
        max["lateral_ballast_force_kn"] =
            extreme_json(&fm.lateral_ballast_force, "sleeper", 1e-3, None, geometry);
        max["rail_lateral_stress_mpa"] =
            extreme_json(&fm.rail_lateral_stress, "sleeper", 1e-6, None, geometry);
        for (j, s) in f.sleepers.iter().enumerate() {
            let o = &mut sleepers[j];
            o["max_lateral_pad_force_kn"] = serde_json::json!(s.lateral_pad.map(|v| v * 1e-3));
            o["max_lateral_ballast_force_kn"] =
                serde_json::json!(s.lateral_ballast.map(|v| v * 1e-3));
            o["max_rail_lateral_stress_mpa"] =
                serde_json::json!(s.lateral_stress.map(|v| v * 1e-6));
        }
    }
    serde_json::json!({
        "case": case.display_name(),
        "program": concat!("voidtrack ", env!("CARGO_PKG_VERSION")),
        "vehicle": vehicle,
        "track": params.name,
        "mode": case.mode(),
        "track_model": case.track_model,
        "contact": if case.mode() == SimMode::Full { "profiles+fastsim".to_string() } else { serde_json::to_value(case.contact).ok().and_then(|v| v.as_str().map(String::from)).unwrap_or_default() },
        "speed_kmh": case.speed.kmh(),
        "speed_mph": case.speed.mph(),
        "radius_m": case.radius.map(|r| r.0),
        "cant_mm": case.cant.0 * 1e3,
        "cant_deficiency_mm": geometry.cant_deficiency(case.speed.0) * 1e3,
        "rails": {"left": lbl(Rail::Left), "right": lbl(Rail::Right)},
        "ballast_stiffness_kn_per_mm": o.ballast_stiffness * 1e-6,
        "sleepers_count": o.sleepers,
        "elements_per_bay": o.elements_per_bay,
        "voids": o.gaps.iter().enumerate().filter(|(_, g)| g[0] > 0.0 || g[1] > 0.0)
            .map(|(i, g)| serde_json::json!({"sleeper": i, "gap_mm": [g[0] * 1e3, g[1] * 1e3]})).collect::<Vec<_>>(),
        "wall_time_s": result.stats.wall_time_s,
        "dt_s": result.dt,
        "dofs": result.stats.track_dofs + result.stats.vehicle_dofs,
        "track_dofs": result.stats.track_dofs,
        "vehicle_dofs": result.stats.vehicle_dofs,
        "steps": result.stats.steps,
        "newton_iterations": result.stats.newton_iterations,
        "monitored_zone_m": [zone.0, zone.1],
        "end_zone_m": end_zone,
        "characteristic_length_m": params.characteristic_length(o.ballast_stiffness),
        "max": max,
        "sleepers": sleepers,
    })
}

/// The full 3D run of a case.
fn run_full(
    case: &CaseFile,
    base: Option<&Path>,
    params: &TrackParams,
    mut o: TrackOptions,
) -> Result<CaseOutput, CaseError> {
    use crate::contact::ProfileKind;
    use crate::contact::geometry::TrackLayout;
    use crate::contact::profile::resolve_profile;
    o.subsystem = Subsystem::Full;
    let model = TrackModel::new(params, &o)?;
    if case.vehicle.starts_with("load:") {
        return Err(ConfigError::new(
            "case",
            "vehicle",
            "a moving force has no wheels to steer: the full (3D) model needs a vehicle",
        )
        .into());
    }
    let vsrc = resolve_in(Kind::Vehicle, &case.vehicle, base)?;
    let vehicle = Vehicle::from_yaml(&vsrc.text, &vsrc.origin)?;
    let fv = FullVehicle::new(&vehicle)?;
    let profile = |arg: &str, kind| -> Result<crate::contact::Profile, CaseError> {
        let p = path_in(arg, base);
        let arg = if p.is_file() {
            p.display().to_string()
        } else {
            arg.to_string()
        };
        resolve_profile(&arg, kind)
            .map_err(|e| CaseError::Config(ConfigError::new("case", "profile", e.to_string())))
    };
    let wheel = profile(&case.wheel_profile, ProfileKind::Wheel)?;
    let rail = profile(&case.rail_profile, ProfileKind::Rail)?;
    let layout = TrackLayout {
        inclination: params.rail.inclination.0,
        ..TrackLayout::default()
    };
    let contact = ContactModels::new(
        &fv,
        &wheel,
        &rail,
        layout,
        case.friction,
        params.rail.head_height.0,
    )?;
    let (x0, x1) = model.rail_range();
    let wx: Vec<f64> = fv.wheelsets.iter().map(|w| w.x).collect();
    let end_zone = monitor_margin(params, o.ballast_stiffness, &wx);
    let zone = monitored_zone(
        &model,
        end_zone,
        "1.25·π·L of seed section 5 plus the longest wheelset spacing",
    )?;
    let xmax = wx.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let xmin = wx.iter().copied().fold(f64::INFINITY, f64::min);
    let lead = case.lead_in.map_or(DEFAULT_LEAD_IN, |l| l.0);
    let curve_start = x0 - lead;
    let g = 2.0 * params.sleeper.rail_seat_half_distance.0;
    let geometry = case.geometry(g, curve_start);
    let start_x = match (case.start_position, case.transition) {
        (Some(p), _) => p.0,
        (None, Some(t)) if case.radius.is_some() => curve_start - t.0 - 5.0 - xmax,
        _ => x0 - lead - xmax,
    };
    let read = |p: &Option<String>, column: &str| -> Result<Option<Irregularity>, CaseError> {
        Ok(match p {
            Some(f) => Some(read_irregularity_column(&path_in(f, base), column)?),
            None => None,
        })
    };
    let output_every = ((case.outputs.interval.0 / case.dt.0) + 1e-9)
        .floor()
        .max(1.0) as usize;
    let spec = FullSpec {
        speed: case.speed.0,
        dt: case.dt.0,
        scheme: Newmark::AVERAGE_ACCELERATION,
        start_x,
        end_x: x1 - xmin,
        monitor: zone,
        output_every,
        geometry,
        irregularity: match read(&case.irregularity, "vertical_mm")? {
            Some(i) => Some(i),
            None => case
                .synthetic_irregularity
                .as_ref()
                .map(|si| si.realise(Component::Vertical, start_x - 20.0, x1 + 20.0, 0.05)),
        },
        lateral_irregularity: match read(&case.lateral_irregularity, "lateral_mm")? {
            Some(i) => Some(i),
            None => case
                .synthetic_irregularity
                .as_ref()
                .map(|si| si.realise(Component::Lateral, start_x - 20.0, x1 + 20.0, 0.05)),
        },
        initial_offset: case.initial_offset.map_or(0.0, |l| l.0),
    };
    let moving;
    let track = match case.track_model {
        TrackModelKind::Flexible => FullTrack::Flexible(&model),
        TrackModelKind::Moving => {
            moving = MovingTrack::new_full(params, &o, fv.wheelsets.len())?;
            FullTrack::Moving(&moving)
        }
    };
    let fr = FullSimulation::new(track, &fv, &contact, spec)?.run()?;
    let result = fr.to_vertical(&fv);
    let ws_of: Vec<usize> = (0..fv.wheelsets.len()).flat_map(|w| [w, w]).collect();
    let wheels: Vec<(f64, Rail, usize)> = fv
        .wheelsets
        .iter()
        .enumerate()
        .flat_map(|(w, ws)| Rail::BOTH.map(|r| (ws.x, r, w)))
        .collect();
    Ok(finish(
        case,
        params,
        &o,
        &fv.name,
        Finished {
            result,
            full: Some(fr),
            wheels,
            ws_of,
            zone,
            end_zone,
            geometry,
            start_x,
        },
    ))
}

/// The default rigid-track run before the flexible section in full mode, m:
/// enough for the pseudo-transient start to leave no trace.
pub const DEFAULT_LEAD_IN: f64 = 15.0;

impl CaseOutput {
    /// The wheel time histories as a tidy table:
    /// `time_s, wheel, wheelset, rail, position_m, contact_force_kn`.
    pub fn wheel_table(&self) -> polars::prelude::PolarsResult<polars::prelude::DataFrame> {
        use polars::prelude::*;
        let h = &self.result.history;
        let (x0, v) = self.kinematics;
        let (mut t, mut w, mut ws, mut r, mut x, mut q) =
            (vec![], vec![], vec![], vec![], vec![], vec![]);
        let (mut yl, mut yq) = (vec![], vec![]);
        for (k, &ti) in h.time.iter().enumerate() {
            for (c, &(xo, rail, set)) in self.wheels.iter().enumerate() {
                t.push(ti);
                w.push(c as u32);
                ws.push(set as u32);
                r.push(self.geometry.rail_label(rail));
                x.push(x0 + v * ti + xo);
                let qv = h.wheel_force[c][k];
                q.push(qv * 1e-3);
                if let Some(f) = &self.full {
                    let y = f.history.y[c][k];
                    yl.push(y * 1e-3);
                    yq.push(if qv > 1e3 { y / qv } else { 0.0 });
                }
            }
        }
        let mut df = df!("time_s" => t, "wheel" => w, "wheelset" => ws, "rail" => r, "position_m" => x, "contact_force_kn" => q)?;
        if self.full.is_some() {
            df.with_column(Column::new("lateral_force_kn".into(), yl))?;
            df.with_column(Column::new("y_over_q".into(), yq))?;
        }
        Ok(df)
    }

    /// The sleeper time histories as a tidy table: `time_s, sleeper,
    /// position_m, rail, pad_force_kn, ballast_force_kn, rail_foot_stress_mpa`
    /// (and in full mode `lateral_pad_force_kn, lateral_ballast_force_kn,
    /// rail_lateral_stress_mpa`); `rail` is high/low on a curve.
    pub fn sleeper_table(&self) -> polars::prelude::PolarsResult<polars::prelude::DataFrame> {
        use polars::prelude::*;
        let spacing = self.spacing;
        let h = &self.result.history;
        let (mut t, mut s, mut x, mut r, mut pad, mut bal, mut st) =
            (vec![], vec![], vec![], vec![], vec![], vec![], vec![]);
        let (mut lp, mut lb, mut ls) = (vec![], vec![], vec![]);
        for (k, &ti) in h.time.iter().enumerate() {
            for (j, &i) in h.sleepers.iter().enumerate() {
                for rail in Rail::BOTH {
                    let ri = rail.index();
                    t.push(ti);
                    s.push(i as u32);
                    x.push(i as f64 * spacing);
                    r.push(self.geometry.rail_label(rail));
                    pad.push(h.pad[j][ri][k] * 1e-3);
                    bal.push(h.ballast[j][ri][k] * 1e-3);
                    st.push(h.foot_stress[j][ri][k] * 1e-6);
                    if let Some(f) = &self.full {
                        let fh = &f.history;
                        lp.push(fh.lateral_pad[j][ri][k] * 1e-3);
                        lb.push(fh.lateral_ballast[j][ri][k] * 1e-3);
                        ls.push(fh.lateral_stress[j][ri][k] * 1e-6);
                    }
                }
            }
        }
        let mut df = df!("time_s" => t, "sleeper" => s, "position_m" => x, "rail" => r,
            "pad_force_kn" => pad, "ballast_force_kn" => bal, "rail_foot_stress_mpa" => st)?;
        if self.full.is_some() {
            df.with_column(Column::new("lateral_pad_force_kn".into(), lp))?;
            df.with_column(Column::new("lateral_ballast_force_kn".into(), lb))?;
            df.with_column(Column::new("rail_lateral_stress_mpa".into(), ls))?;
        }
        Ok(df)
    }

    /// Writes `summary.json` and (when asked) `wheels.parquet` and
    /// `sleepers.parquet` to `dir`, each atomically.
    pub fn write(&self, dir: &Path, histories: bool) -> Result<(), CaseError> {
        let to_table = |e: polars::prelude::PolarsError| {
            CaseError::Table(TableError::Polars {
                path: dir.display().to_string(),
                message: e.to_string(),
            })
        };
        if histories {
            write_parquet(
                &dir.join("wheels.parquet"),
                &mut self.wheel_table().map_err(to_table)?,
            )?;
            if !self.result.history.sleepers.is_empty() {
                write_parquet(
                    &dir.join("sleepers.parquet"),
                    &mut self.sleeper_table().map_err(to_table)?,
                )?;
            }
        }
        let text = serde_json::to_string_pretty(&self.summary).expect("a JSON value serialises");
        crate::fsio::write_bytes_atomic(&dir.join("summary.json"), text.as_bytes())?;
        Ok(())
    }
}
