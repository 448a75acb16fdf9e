//! `voidtrack degrade`: from one passage to the life of a site. The closed
//! degradation loop of Nielsen & Li (2018, "Railway track geometry
//! degradation due to differential settlement of ballast/subgrade –
//! numerical prediction by an iterative procedure", J. Sound Vib. 412,
//! 441–456) on the flexible track with its voids.
//!
//! The state of the site is the ballast surface settlement `s_i` under each
//! sleeper end of the flexible section, with each end's load history
//! ([`law::EndHistory`]). One step of the loop:
//!
//! 1. the track at rest on the settled ballast ([`rest`]): which ends hang
//!    and by how much (a sleeper whose ballast settled more than the rail
//!    lets it follow hangs; a uniform settlement hangs nothing), and the
//!    rail's unloaded line;
//! 2. one passage of each vehicle of the traffic at the line speed
//!    ([`passage`]): the vertical solver on the flexible track with those
//!    rest gaps and the rail line as a rail-top profile, the peak ballast
//!    force of each axle at each monitored sleeper end;
//! 3. the settlement law ([`law`], `standards/settlement-laws.yaml`) turns
//!    the peaks into a settlement per passage at each end; the step is the
//!    tonnage that brings the largest *differential* increment (an end's
//!    increment less the median end's) to the bound `--max-increment`
//!    (default 0.1 mm), or the rest of the horizon when it stays within it;
//!    the ends outside the monitored zone settle as the median end.
//!
//! The bound is on the differential increment, not the total one as
//! Nielsen & Li's: what changes the forces is the differential settlement
//! (a uniform settlement changes no gap and no force), so bounding it keeps
//! the forces of a step valid over it while a uniform consolidation does
//! not cost steps.
//!
//! Each step is a predictor–corrector in tonnage (PEC): the predictor
//! takes the step with the forces at its start held (each vehicle's
//! increment from the history at the step's start); the passage at the
//! predicted state gives the forces at its end; the corrector takes the
//! step again from its start with each axle's force linear in tonnage
//! between the two, in four blocks (each block on the history the blocks
//! before it left), and its state is the step's. A block's forces are
//! those at the mean start of its passages, half a passage before its
//! midpoint: each passage runs under the forces of the state its
//! predecessors left, so that the loop tends to the passage-by-passage
//! loop as the bound shrinks (`run.rs`, `block_theta`).
//! The passage at the predicted end is the next step's start, so a step
//! still costs one passage per vehicle; the forces recorded with a state
//! are those of the predicted state (they differ by the corrector's change
//! of the gaps). A step of a single passage (the shortest step, taken on
//! fresh ballast where one passage settles by more than the bound) is
//! applied as it is: that passage's forces are those of its one cycle. The
//! tonnage at the void threshold is interpolated over the corrector's
//! inner block states as well as the step states.
//!
//! Convergence, on the test site of `tests/it/degrade.rs` (one 4 mm void,
//! 100 kN per rail, the tonnage at which the void's neighbours first hang
//! 0.15 mm, against the loop passage by passage: 67.94 and 86.13
//! passages): 2.3 and 3.7 % late at the 0.1 mm bound, 0.67 and 1.2 % at
//! 0.05 mm, 0.18 and 0.34 % at 0.025 mm; halving 0.1 -> 0.05 mm moves
//! the dates by 1.6 and 2.5 %, 0.05 -> 0.025 mm by 0.48 and 0.87 %. What
//! is left at the default bound is the predictor's: it holds the forces
//! at the step's start, so the passage at the predicted end, which is
//! both the corrector's end and the next step's start, is first order
//! (after a six-passage step the force of sleeper 7 read 50 N, a tenth of
//! its change over the step, above the passage-by-passage loop's). A
//! predictor carrying the forces along their trend over the step before,
//! linear in the differential settlement, gave 0.39 and 0.65 % at
//! 0.1 mm and 0.34 and 0.58 % for the halving, but on the example site
//! it fed an oscillation of the forces between steps (130 steps for the
//! first MGT instead of 45, a spurious 0.76 mm gap at the stretch's
//! first sleeper) and, held where a force jumps by more than 2 %, it
//! took 126 steps and 76 s of CPU over 10 years (over the 60 s target):
//! not kept.
//!
//! The loop stops at the horizon. The dates ([`Outcome`]), each by linear
//! interpolation in tonnage between the two step states that bracket it:
//! (a) each sleeper of the stretch first at the standard's void threshold
//! (the larger gap of its two ends); (b) the stretch first breaking the
//! standard at the line speed (the crossing that makes it break); (c) a
//! simulated maximum first over an engineering limit; (d) the longitudinal
//! level over the stretch ([`level`]) first over the EN 13848-5 alert limit
//! of the line speed's band (`standards/en13848-5.yaml`).
//!
//! With `support_variability` ([`vary`]) the loop also runs once per
//! sample of random ballast stiffness per sleeper end (lognormal, mean 1),
//! and the dates are summarised as P10/P50/P90 over the samples.
//!
//! # The lean passage
//!
//! Each passage simulates the whole flexible section (the measured stretch
//! in its middle, as `assess` places it), the vertical model on tangent
//! track, with the histories kept in memory at the case's output interval.
//! Its cost is the loop's: measured with callgrind on the example site
//! (class 91 at 125 mph, 50 sleepers), the time loop's Newton iterations
//! and sparse solves are about 75 % of a passage, the recorder's rail
//! stresses (the limits' rail foot stress) about 20 %, and building and
//! factorising the track model for the step's gaps below 1 %, so reusing
//! the factorisation where the gaps did not change would gain nothing and
//! the model is rebuilt each step. The levers are the number of time steps
//! and of rail degrees of freedom: unless the site's `case:` or the
//! section's `case:` say otherwise the loop runs 4 rail elements per bay
//! (not the track file's 8) and a 0.4 ms time step (not 0.1 ms)
//! ([`setup::LOOP_CASE`]). On the example site that passage gives every
//! sleeper end's peak ballast force within 0.15 % of the 8-element, 0.1 ms
//! passage, the zone maxima within 0.7 % (wheel–rail force +0.65 %, pad
//! force +0.23 %, ballast force and rail foot stress within 0.03 %), at a
//! fifth of the cost (0.3 s instead of 1.5 s of CPU). A shorter flexible
//! section is not used: with 44 or 46 sleepers instead of 50 the forces of
//! the stretch's first sleepers move by 2 % (the entry transient reaches
//! them), so the section keeps the site's (or track file's) length.

pub mod law;
pub mod level;
pub mod output;
pub mod passage;
pub mod rest;
mod run;
pub mod setup;
pub mod study;
pub mod traffic;
pub mod vary;

pub use law::{Law, Laws};
pub use traffic::Traffic;

use crate::case::{CaseError, CaseFile};
use crate::config::ConfigError;
use crate::standards::{Layout, Radius, Standard};
use crate::units::Speed;
use crate::verdict::Limits;
use passage::Runner;
use rest::Beam;
use serde::{Deserialize, Serialize};
use traffic::Stream;

/// The default bound on the differential settlement increment of a step:
/// 0.1 mm.
pub const DEFAULT_MAX_INCREMENT: f64 = 1e-4;

/// A degradation that could not be prepared or run.
#[derive(Debug, thiserror::Error)]
pub enum DegradeError {
    /// A bad input.
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// A case (build or run).
    #[error(transparent)]
    Case(#[from] CaseError),
    /// The site's stages (its layout).
    #[error(transparent)]
    Pipeline(#[from] super::PipelineError),
    /// A layout.
    #[error(transparent)]
    Layout(#[from] crate::standards::LayoutError),
    /// A standard.
    #[error(transparent)]
    Standard(#[from] crate::standards::StandardError),
    /// An output table.
    #[error(transparent)]
    Table(#[from] crate::table::TableError),
    /// An output file.
    #[error(transparent)]
    File(#[from] crate::fsio::FileError),
    /// The plot.
    #[error(transparent)]
    Plot(#[from] crate::report::plot::PlotError),
    /// Too many steps.
    #[error(
        "the degradation loop needed more than {steps} steps (at {mgt:.2} MGT): the bound of {bound_mm} mm per step is too small for the horizon; raise --max-increment"
    )]
    Steps {
        /// The limit.
        steps: usize,
        /// Tonnage reached, MGT.
        mgt: f64,
        /// The bound, mm.
        bound_mm: f64,
    },
}

/// A degradation ready to run.
pub struct Degradation {
    /// The site's name.
    pub site: String,
    /// Each vehicle of the traffic with its case.
    pub runners: Vec<(Stream, Runner)>,
    /// The measured stretch (positions, initial gaps, marks).
    pub stretch: Layout,
    /// Its first sleeper in the flexible section.
    pub offset: usize,
    /// The sleeper standard.
    pub standard: Standard,
    /// Where the site lies.
    pub radius: Radius,
    /// The line speed (every passage runs at it).
    pub line_speed: Speed,
    /// The engineering limits.
    pub limits: Limits,
    /// The settlement law.
    pub law: Law,
    /// The traffic.
    pub traffic: Traffic,
    /// Horizon, years (> 0).
    pub years: f64,
    /// Bound on a step's differential increment, m.
    pub max_increment: f64,
    /// The rest-state beam of a rail.
    pub beam: Beam,
    /// Ballast stiffness factor per section sleeper end `[left, right]`
    /// (empty: 1 everywhere; [`vary`]).
    pub factors: Vec<[f64; 2]>,
}

/// The state at the start of a step, over the stretch.
#[derive(Clone, Debug, PartialEq)]
pub struct StepRecord {
    /// Tonnage, MGT.
    pub mgt: f64,
    /// Years.
    pub years: f64,
    /// Settlement per stretch sleeper `[left, right]`, m.
    pub settlement: Vec<[f64; 2]>,
    /// Rest gap per stretch sleeper, m.
    pub gaps: Vec<[f64; 2]>,
    /// Largest axle peak of the ballast force, N.
    pub force: Vec<[f64; 2]>,
    /// Longitudinal level over the stretch, mean to peak, m.
    pub level: f64,
    /// The stretch complies with the standard at the line speed.
    pub compliant: bool,
    /// The violations, in words.
    pub violations: String,
    /// Per limit: id, value, limit, unit.
    pub limits: Vec<(String, f64, f64, &'static str)>,
    /// Settlement of every sleeper end of the section, m.
    pub all_settlement: Vec<[f64; 2]>,
    /// The rest gaps per stretch sleeper within the step that ends at this
    /// state, at the ends of the corrector's inner blocks: `(mgt, gaps)`
    /// (empty after a step of one passage). The tonnage at the void
    /// threshold is interpolated over them.
    pub inner: Inner,
}

/// States within a step: `(mgt, rest gaps per stretch sleeper [left,
/// right])`.
pub type Inner = Vec<(f64, Vec<[f64; 2]>)>;

/// One sleeper at the horizon.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SleeperState {
    /// Index in the stretch.
    pub index: usize,
    /// Mean settlement of its two ends, mm.
    pub settlement_mm: f64,
    /// The larger gap of its two ends, mm.
    pub gap_mm: f64,
    /// Settlement `[left, right]`, mm.
    pub settlement_ends_mm: [f64; 2],
    /// Gap `[left, right]`, mm.
    pub gap_ends_mm: [f64; 2],
}

/// A sleeper's first date at the void threshold.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FirstIneffective {
    /// Index in the stretch.
    pub sleeper: usize,
    /// Years from now.
    pub years: f64,
    /// MGT from now.
    pub mgt: f64,
}

/// A predicted date.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Event {
    /// Years from now.
    pub years: f64,
    /// MGT from now.
    pub mgt: f64,
    /// What happens.
    pub reason: String,
}

/// The outcome (what `degrade --json` prints).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Outcome {
    /// The site.
    pub site: String,
    /// The law's name.
    pub law: String,
    /// The traffic, in words.
    pub traffic: String,
    /// The traffic's MGT per year.
    pub mgt_per_year: f64,
    /// Horizon, years.
    pub horizon_years: f64,
    /// Loop steps (dynamic runs per vehicle: steps + 1).
    pub steps: usize,
    /// The bound on a step's differential increment, mm.
    pub max_increment_mm: f64,
    /// The standard's void threshold, mm.
    pub void_threshold_mm: f64,
    /// The longitudinal level alert limit, mm, and its band.
    pub level_alert_limit_mm: f64,
    /// The band of the alert limit and its source.
    pub level_alert_band: String,
    /// The longitudinal level at the start and at the horizon, mm.
    pub level_mm: [f64; 2],
    /// Every stretch sleeper at the horizon.
    pub sleepers: Vec<SleeperState>,
    /// The sleepers that reach the void threshold within the horizon.
    pub first_ineffective: Vec<FirstIneffective>,
    /// The stretch first breaks the standard at the line speed.
    pub standard_breach: Option<Event>,
    /// A simulated maximum first exceeds an engineering limit.
    pub limit_exceeded: Option<Event>,
    /// The longitudinal level first exceeds the EN 13848-5 alert limit.
    pub level_alert: Option<Event>,
    /// With support variability: the times to intervention over the
    /// samples ([`vary`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub variability: Option<vary::VariabilitySummary>,
    /// The records of the steps (tables and plot).
    #[serde(skip)]
    pub records: Vec<StepRecord>,
}

/// `assess --traffic`: the first date at which the site's recommended
/// speed would drop, the degradation loop's first standard breach or
/// engineering limit exceeded at the line speed (`years`, `mgt` and
/// `reason` null when neither happens within the horizon).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct NextRestriction {
    /// The traffic, in words.
    pub traffic: String,
    /// The settlement law.
    pub law: String,
    /// Horizon, years.
    pub horizon_years: f64,
    /// Loop steps.
    pub steps: usize,
    /// Years from now.
    pub years: Option<f64>,
    /// MGT from now.
    pub mgt: Option<f64>,
    /// What happens (or that nothing does within the horizon).
    pub reason: String,
}

impl NextRestriction {
    /// The earlier of `o`'s standard breach and limit exceedance.
    pub fn of(o: &Outcome) -> NextRestriction {
        let first = [&o.standard_breach, &o.limit_exceeded]
            .into_iter()
            .flatten()
            .min_by(|a, b| a.mgt.total_cmp(&b.mgt));
        NextRestriction {
            traffic: o.traffic.clone(),
            law: o.law.clone(),
            horizon_years: o.horizon_years,
            steps: o.steps,
            years: first.map(|e| e.years),
            mgt: first.map(|e| e.mgt),
            reason: first.map_or_else(
                || {
                    format!(
                        "no standard breach or limit exceeded at the line speed within {} years",
                        o.horizon_years
                    )
                },
                |e| e.reason.clone(),
            ),
        }
    }
}

impl std::fmt::Display for NextRestriction {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let when = match (self.years, self.mgt) {
            (Some(y), Some(m)) => format!("after {y:.2} years ({m:.1} MGT): "),
            _ => String::new(),
        };
        write!(
            f,
            "time to next restriction ({}, law {}, {} loop steps): {when}{}",
            self.traffic, self.law, self.steps, self.reason
        )
    }
}

impl Degradation {
    /// Runs the loop; `progress(step, mgt)` after each step's passage.
    pub fn run(&mut self, progress: &mut dyn FnMut(usize, f64)) -> Result<Outcome, DegradeError> {
        let records = run::run_loop(self, progress)?;
        Ok(output::outcome(self, records)?)
    }
}

/// The case of one vehicle over the site.
pub fn site_case(
    base: &serde_yaml::Mapping,
    vehicle: &str,
    speed: Speed,
) -> Result<CaseFile, ConfigError> {
    let mut m = base.clone();
    m.insert("vehicle".into(), vehicle.into());
    m.insert(
        "speed".into(),
        serde_yaml::to_value(speed).expect("a speed"),
    );
    let text = serde_yaml::to_string(&m).expect("a mapping serialises");
    CaseFile::from_yaml(&text, "site case")
}

/// The rest-state beam of the track file `params` on ballast `k` (N/m).
pub fn beam(params: &crate::track::TrackParams, k: f64) -> Beam {
    let rail = &params.rail;
    let spacing = params.sleeper.spacing.0;
    Beam {
        ei: rail.young_modulus.0 * rail.i_vertical_bending.0,
        spacing,
        weight: (rail.mass_per_length.0 * spacing + 0.5 * params.sleeper.mass.0)
            * crate::frame::GRAVITY,
        ballast: k,
    }
}
