//! What a run is asked to do: the track it runs on ([`TrackRef`]), the run
//! settings both methods share ([`RunSpec`]), each method's own options
//! ([`VerticalOptions`], [`FullOptions`]) and the rail irregularities.
//!
//! The vehicle's reference point moves at the constant speed `V` from
//! `start_x`: `x(t) = start_x + V t`; the run takes
//! `ceil((end_x − start_x) / (V dt))` steps (at zero speed
//! `ceil(duration / dt)`).

use super::contact_law::ContactLaw;
use super::curve::TrackGeometry;
use super::error::{DT_RANGE, SolverError};
use super::moving_track::MovingTrack;
use super::scheme::Newmark;
use crate::frame::Rail;
use crate::track::TrackModel;
use crate::track::model::GapElement;
use faer::sparse::SparseColMat;

/// A sparse track matrix.
pub type Sparse = SparseColMat<usize, f64>;

/// The track a run uses.
#[derive(Debug, Clone, Copy)]
pub enum TrackRef<'a> {
    /// The flexible track section, rigid track before and after it
    /// (assembled with the subsystem of the method: vertical or full).
    Flexible(&'a TrackModel),
    /// The moving-track baseline ([`MovingTrack::new`] for the vertical
    /// method, [`MovingTrack::new_full`] for the full one).
    Moving(&'a MovingTrack),
}

impl<'a> TrackRef<'a> {
    /// Degrees of freedom.
    pub fn n_dof(&self) -> usize {
        match self {
            TrackRef::Flexible(m) => m.n_dof,
            TrackRef::Moving(m) => m.n_dof,
        }
    }

    /// Mass, damping and stiffness.
    pub fn matrices(&self) -> (&'a Sparse, &'a Sparse, &'a Sparse) {
        match *self {
            TrackRef::Flexible(m) => (&m.mass, &m.damping, &m.stiffness),
            TrackRef::Moving(m) => (&m.mass, &m.damping, &m.stiffness),
        }
    }

    /// The gravity load, N.
    pub fn gravity(&self) -> &'a [f64] {
        match *self {
            TrackRef::Flexible(m) => &m.gravity,
            TrackRef::Moving(m) => &m.gravity,
        }
    }

    /// The voided sleeper ends (the moving track has none).
    pub fn gaps(&self) -> &'a [GapElement] {
        match *self {
            TrackRef::Flexible(m) => &m.gaps,
            TrackRef::Moving(_) => &[],
        }
    }

    /// The flexible track, if this is it.
    pub fn flexible(&self) -> Option<&'a TrackModel> {
        match *self {
            TrackRef::Flexible(m) => Some(m),
            TrackRef::Moving(_) => None,
        }
    }
}

/// A rail irregularity: a rail-top profile (vertical, down positive) or an
/// alignment (lateral, to the right) per rail.
#[derive(Clone, Debug, PartialEq)]
pub struct Irregularity {
    /// Positions, m, increasing.
    pub x: Vec<f64>,
    /// Values per rail `[left, right]`, m.
    pub z: [Vec<f64>; 2],
}

impl Irregularity {
    /// Value and slope at `x` on `rail` (linear interpolation; zero outside).
    pub fn at(&self, rail: Rail, x: f64) -> (f64, f64) {
        let xs = &self.x;
        if xs.len() < 2 || x < xs[0] || x > xs[xs.len() - 1] {
            return (0.0, 0.0);
        }
        let i = match xs.binary_search_by(|v| v.total_cmp(&x)) {
            Ok(i) => i.min(xs.len() - 2),
            Err(i) => i - 1,
        };
        let z = &self.z[rail.index()];
        let slope = (z[i + 1] - z[i]) / (xs[i + 1] - xs[i]);
        (z[i] + slope * (x - xs[i]), slope)
    }
}

/// The settings of a run that both methods share.
#[derive(Clone, Debug)]
pub struct RunSpec {
    /// Forward speed, m/s (>= 0; > 0 for the full method).
    pub speed: f64,
    /// Time step, s, in [`DT_RANGE`].
    pub dt: f64,
    /// The scheme.
    pub scheme: Newmark,
    /// Position of the vehicle reference point at t = 0, m.
    pub start_x: f64,
    /// The run ends when the reference point reaches this position, m
    /// (or after `duration` when the speed is zero).
    pub end_x: f64,
    /// Duration of a zero-speed run, s.
    pub duration: f64,
    /// The monitored zone `[from, to]`, m: sleepers in it, and wheels while in it.
    pub monitor: (f64, f64),
    /// Record a history sample every this many steps (>= 1).
    pub output_every: usize,
    /// Vertical rail irregularity (rail-top profile, down positive).
    pub irregularity: Option<Irregularity>,
}

impl RunSpec {
    /// A run at `speed` with step `dt` from `start_x` to `end_x`: average
    /// acceleration, the whole track monitored, every step sampled, no
    /// irregularity.
    pub fn new(speed: f64, dt: f64, start_x: f64, end_x: f64) -> RunSpec {
        RunSpec {
            speed,
            dt,
            scheme: Newmark::AVERAGE_ACCELERATION,
            start_x,
            end_x,
            duration: 0.0,
            monitor: (f64::NEG_INFINITY, f64::INFINITY),
            output_every: 1,
            irregularity: None,
        }
    }

    /// Checks the step, the speed (`>= 0`) and the sampling.
    pub fn check(&self) -> Result<(), SolverError> {
        if !DT_RANGE.contains(self.dt) {
            return Err(SolverError::TimeStep(self.dt));
        }
        if !(self.speed.is_finite() && self.speed >= 0.0) {
            return Err(SolverError::Setup(format!(
                "the speed must be >= 0; got {} m/s",
                self.speed
            )));
        }
        if self.output_every == 0 {
            return Err(SolverError::Setup("output_every must be >= 1".into()));
        }
        Ok(())
    }

    /// The number of steps of the run.
    pub fn steps(&self) -> usize {
        if self.speed > 0.0 {
            ((self.end_x - self.start_x) / (self.speed * self.dt))
                .ceil()
                .max(0.0) as usize
        } else {
            (self.duration / self.dt).ceil() as usize
        }
    }

    /// The vehicle reference position at time `t`, m.
    pub fn position(&self, t: f64) -> f64 {
        self.start_x + self.speed * t
    }
}

/// The vertical method's own settings.
#[derive(Clone, Debug)]
pub struct VerticalOptions {
    /// The normal contact law.
    pub contact: ContactLaw,
    /// Hertz constant per wheel, N/m^1.5 (ignored for moving forces).
    pub hertz_constants: Vec<f64>,
    /// Track the energy balance (for damping-free checks).
    pub energy: bool,
}

/// The full method's own settings.
#[derive(Clone, Debug)]
pub struct FullOptions {
    /// Plan and cant.
    pub geometry: TrackGeometry,
    /// Lateral rail irregularity (alignment, +y).
    pub lateral_irregularity: Option<Irregularity>,
    /// Lateral offset given to every wheelset and body at t = 0, m (stability checks).
    pub initial_offset: f64,
}

impl FullOptions {
    /// Straight level track (rail centres `rail_centres` apart), no
    /// alignment, no offset.
    pub fn tangent(rail_centres: f64) -> FullOptions {
        FullOptions {
            geometry: TrackGeometry::tangent(rail_centres),
            lateral_irregularity: None,
            initial_offset: 0.0,
        }
    }
}
