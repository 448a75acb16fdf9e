//! A simulation case: the YAML case file, its validation, the run, and its
//! output files (`summary.json` and Parquet time histories). The case sits
//! above the solver: it resolves files, builds the models and writes the
//! results; the solver only integrates.
//!
//! - this module: [`CaseFile`], its defaults and validation;
//! - [`build`]: the one build path of both modes (track with voids,
//!   vehicle, contact, irregularities, monitored zone, run settings), with
//!   each difference between the modes a named choice;
//! - [`run`]: [`run_case`] and its [`CaseOutput`];
//! - [`summary`]: the typed `summary.json`, [`CaseSummary`];
//! - [`files`]: the case folder's files, their names, writing and reading;
//! - [`irregularity`]: the irregularity CSV readers.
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
//! rail_ends: elastic               # or pinned (the seed's section 5); see track::continuation
//! irregularity: rail-top.csv       # optional: position_m and vertical_mm (or left_mm, right_mm)
//! outputs: {interval: 0.5 ms, histories: true}
//! ```
//!
//! Relative paths inside a case file are relative to its folder.
//!
//! Geometry of a run: sleeper 0 at x = 0; the leading wheel starts 1 m
//! before the flexible rail (in static equilibrium on the static
//! continuation of the track beyond the section's ends, `rail_ends:
//! elastic`, [`crate::track::continuation`]; in full mode `lead_in` before
//! it; with `rail_ends: pinned` on rigid
//! track, the rails pinned at the section's ends as in the seed) and the
//! run ends when the last wheel reaches
//! the end of the flexible rail. Maxima are taken over the monitored zone:
//! the flexible rail less the end length `1.25·π·L` of seed section 5 at
//! each end (in full mode plus the longest wheelset spacing; sleepers in
//! it; wheels while in it). See [`build`] for why the modes differ.

pub mod build;
pub mod files;
pub mod irregularity;
pub mod run;
pub mod summary;

pub use irregularity::{read_irregularity, read_irregularity_column};
pub use run::{CaseOutput, run_case};
pub use summary::CaseSummary;

use crate::config::{Checker, ConfigError, parse_yaml};
use crate::embedded;
use crate::solver::contact_law::ContactLaw;
use crate::solver::curve::{CurveDirection, TrackGeometry};
use crate::solver::error::SolverError;
use crate::solver::irregularity::SyntheticIrregularity;
use crate::table::TableError;
use crate::track::RailEnds;
use crate::units::{Length, Speed, Stiffness, Time};
use serde::{Deserialize, Serialize};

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
pub const MAX_CANT: Length = Length(crate::ranges::CANT.max);

/// Where a case was read from (a file, or a study's matrix entry), for its
/// errors. Not part of the case: it is not serialised and compares equal.
#[derive(Clone, Debug, Default)]
pub struct Origin(Option<String>);

impl PartialEq for Origin {
    fn eq(&self, _: &Origin) -> bool {
        true
    }
}

/// A case file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CaseFile {
    /// Where it was read from (errors name it).
    #[serde(skip)]
    pub origin: Origin,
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
    /// How the flexible rails end: `elastic` (on the continuing track,
    /// vertically and in the full mode also laterally and in roll, the
    /// wheels beyond the section on it; the default in both modes) or
    /// `pinned` (the seed's section 5).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rail_ends: Option<RailEnds>,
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
    /// The most work the case may take, DOF-steps (time steps × degrees of
    /// freedom; default [`crate::ranges::DEFAULT_MAX_WORK`]): a case whose
    /// estimate is larger is refused before it starts.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_work: Option<f64>,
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
        let mut c: CaseFile = parse_yaml(text, origin)?;
        c.validate(origin)?;
        c.origin = Origin(Some(origin.to_string()));
        Ok(c)
    }

    /// Where the case was read from, for errors (`case` when it was built
    /// in code).
    pub fn origin(&self) -> &str {
        self.origin.0.as_deref().unwrap_or("case")
    }

    /// Checks the ranges (the models check their own inputs again).
    pub fn validate(&self, origin: &str) -> Result<(), ConfigError> {
        let mut c = Checker::new(origin);
        use crate::ranges as r;
        let si = r::shown;
        c.range(
            "speed",
            &r::SPEED,
            self.speed.0,
            &si(self.speed.0 * 3.6, "km/h"),
        );
        if self.speed.0 == 0.0 && self.duration.is_none() {
            c.fail(
                "duration",
                "a zero-speed run needs a duration (e.g. duration: 0.2 s)",
            );
        }
        c.range("dt", &r::DT, self.dt.0, &si(self.dt.0, "s"));
        if let Some(k) = self.ballast_stiffness {
            c.range(
                "ballast_stiffness",
                &r::BALLAST_STIFFNESS,
                k.0,
                &si(k.0 * 1e-6, "kN/mm"),
            );
        }
        c.range("gap", &r::GAP, self.gap.0, &si(self.gap.0 * 1e3, "mm"));
        let mut ends: Vec<(usize, VoidEnd)> = Vec::new();
        for (i, v) in self.voids.iter().enumerate() {
            c.range(
                &format!("voids[{i}].gap"),
                &r::GAP,
                v.gap.0,
                &si(v.gap.0 * 1e3, "mm"),
            );
            // One gap per sleeper end: a second would be dropped.
            if ends.iter().any(|&(s, e)| {
                s == v.sleeper && (e == v.end || e == VoidEnd::Both || v.end == VoidEnd::Both)
            }) {
                c.fail(
                    &format!("voids[{i}]"),
                    format!(
                        "sleeper {} already has a void at this end: give each sleeper end one gap",
                        v.sleeper
                    ),
                );
            }
            ends.push((v.sleeper, v.end));
        }
        if !self.voids.is_empty() && self.track_model == TrackModelKind::Moving {
            c.fail(
                "voids",
                "the moving-track model has no sleepers to hang: voids need track_model: flexible",
            );
        }
        if let Some(s) = self.sleepers {
            c.range("sleepers", &r::SLEEPERS, s as f64, &s.to_string());
        }
        if let Some(e) = self.elements_per_bay {
            c.range(
                "elements_per_bay",
                &r::ELEMENTS_PER_BAY,
                e as f64,
                &e.to_string(),
            );
        }
        if let Some(w) = self.max_work {
            c.range("max_work", &r::WORK, w, &si(w, "DOF-steps"));
        }
        // The default interval (0.5 ms) follows a larger dt: only an
        // interval written below dt is an error.
        if self.outputs.interval.0 < self.dt.0 * (1.0 - 1e-9)
            && self.outputs.interval != default_interval()
        {
            c.fail(
                "outputs.interval",
                format!(
                    "must be >= dt ({} s); got {} s",
                    self.dt.0, self.outputs.interval.0
                ),
            );
        }
        if let Some(d) = self.duration {
            c.range("duration", &r::DURATION, d.0, &si(d.0, "s"));
        }
        if let Some(rad) = self.radius {
            c.range("radius", &r::RADIUS, rad.0, &si(rad.0, "m"));
        }
        c.range("cant", &r::CANT, self.cant.0, &si(self.cant.0 * 1e3, "mm"));
        if let Some(t) = self.transition {
            c.range("transition", &r::TRANSITION, t.0, &si(t.0, "m"));
        }
        c.range(
            "friction",
            &r::FRICTION,
            self.friction,
            &si(self.friction, ""),
        );
        if let Some(l) = self.lead_in {
            c.range("lead_in", &r::LEAD_IN, l.0, &si(l.0, "m"));
        }
        if let Some(o) = self.initial_offset {
            c.range(
                "initial_offset",
                &r::INITIAL_OFFSET,
                o.0,
                &si(o.0 * 1e3, "mm"),
            );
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

/// The default rigid-track run before the flexible section in full mode, m:
/// enough for the pseudo-transient start to leave no trace.
pub const DEFAULT_LEAD_IN: f64 = 15.0;
