//! Canonical problems with their reference values, shared by the tests and
//! the benchmarks (diffsol's `test_models`, russell's `samples`): the seed
//! track and its set-ups, the wheel loads and run windows, the benchmark
//! cases, and the reference values the track model and the solver are
//! checked against.
//!
//! The problems are data: the track file and options, the vehicle's name,
//! the run's speed and window, the loads. This module sits below the
//! solver and the case (it reads only the track file's data), so building
//! the finite-element model and a run from a problem is one call each in
//! the caller: `TrackModel::new(&track, &options)`, `RunSpec::new(speed,
//! dt, start_x, end_x)`. The reference values come from the independent
//! solutions of this module's siblings, never from the finite-element code.
//!
//! | problem | reference |
//! |---|---|
//! | the seed track with voids, wheel loads over a sleeper ([`track_options`], [`wheel_loads`]) | the static discrete-support solutions |
//! | a constant force per rail moving at speed ([`moving_load_deflection`]) | the steady state of a Timoshenko beam on the equivalent damped continuous foundation |
//! | a vehicle on a canted curve ([`balance_speed`]) | `V² / R = g tan(asin(E / G))` |
//! | a wheelset over a smooth dip on the moving track ([`DIP`]) | a fine time step (the Newmark scheme's order) |
//! | the benchmark cases ([`BENCH_VERTICAL_CASE`], [`BENCH_FULL_CASE`]) | the instruction counts of the redesign |

use super::moving_load::MovingLoadBeam;
use super::{AnalyticError, BeamTheory, reference};
use crate::frame::{GRAVITY, Rail};
use crate::track::model::{Subsystem, TrackOptions};
use crate::track::params::TrackParams;
use crate::track::statics::StaticLoad;

pub use super::reference::seed_track;

/// The static wheel load of the seed's vehicles (class 91, the single
/// wheelset), N.
pub const WHEEL_LOAD: f64 = 107.5e3;

/// A Hertz constant of the vertical contact, N/m^1.5, for runs that give
/// it directly (of the order of a wheel on the 60E1 head crown).
pub const HERTZ_CONSTANT: f64 = 9.63e10;

/// The seed's maintenance limit of a void gap, m (7 mm).
pub const VOID_GAP: f64 = 0.007;

/// The three voided sleepers of the benchmarks (every third sleeper around
/// the middle of the 50-sleeper section).
pub const THREE_VOIDS: [usize; 3] = [22, 25, 28];

/// The vertical benchmark: the class 91 at 200 km/h over the 50-sleeper
/// section, 8 elements per bay, with the three voids of [`THREE_VOIDS`],
/// 100 kN/mm ballast, histories off.
pub const BENCH_VERTICAL_CASE: &str = "vehicle: class91\nspeed: 200 km/h\nballast_stiffness: 100 kN/mm\n\
     layout: SSSSSSSSSSSSSSSSSSSSSSVSSVSSVSSSSSSSSSSSSSSSSSSSSS\n\
     outputs: {histories: false}\n";

/// The full 3D benchmark: the class 91 at 125 mph on the R 1200 m curve
/// with 150 mm cant (the seed's fastest curved case) over the 50-sleeper
/// section with one void, FASTSIM at every wheel, histories off.
pub const BENCH_FULL_CASE: &str = "vehicle: class91\nspeed: 125 mph\nradius: 1200 m\ncant: 150 mm\n\
     ballast_stiffness: 100 kN/mm\n\
     layout: SSSSSSSSSSSSSSSSSSSSSSSSSVSSSSSSSSSSSSSSSSSSSSSSSS\n\
     outputs: {histories: false}\n";

/// The options of the track `p` for `subsystem`, its defaults otherwise,
/// with voids `(sleeper, gap)` under both ends.
pub fn track_options(
    p: &TrackParams,
    subsystem: Subsystem,
    voids: &[(usize, f64)],
) -> TrackOptions {
    let mut o = TrackOptions::defaults(p);
    o.subsystem = subsystem;
    o.gaps = vec![[0.0; 2]; o.sleepers];
    for &(i, g) in voids {
        o.gaps[i] = [g, g];
    }
    o
}

/// The same vertical load on both rails at `x`.
pub fn wheel_loads(x: f64, load: f64) -> [StaticLoad; 2] {
    Rail::BOTH.map(|rail| StaticLoad {
        rail,
        x,
        vertical: load,
        lateral: 0.0,
    })
}

/// The run of a vehicle whose wheels sit at `wheel_x` (vehicle frame) over
/// the flexible rail `rail`: from the leading wheel 1 m before it to the
/// last wheel at its end, as `(start_x, end_x)` of the reference point.
pub fn run_window(rail: (f64, f64), wheel_x: &[f64]) -> (f64, f64) {
    let xmax = wheel_x.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let xmin = wheel_x.iter().copied().fold(f64::INFINITY, f64::min);
    (rail.0 - 1.0 - xmax, rail.1 - xmin)
}

/// The deflection (m) under a constant force `force` (N) per rail moving at
/// `speed` (m/s) along the track `p`, in the steady state of a Timoshenko
/// rail on the equivalent continuous foundation: the series pad-ballast
/// stiffness per seat over the spacing, and the series damping to first
/// order (the sleeper mass hardly matters at speed). The finite-element
/// track's bay average tends to it.
pub fn moving_load_deflection(
    p: &TrackParams,
    force: f64,
    speed: f64,
) -> Result<f64, AnalyticError> {
    let kb = p.ballast.vertical.default_stiffness.0;
    let sup = reference::vertical_support(p, kb);
    let (kp, kb) = (sup.pad_k, sup.ballast_k);
    // Two spring-dampers in series, to first order in the damping.
    let c_series = (sup.pad_c * kb * kb + sup.ballast_c * kp * kp) / (kp + kb).powi(2);
    let beam = MovingLoadBeam::new(
        &reference::rail_vertical(p),
        BeamTheory::Timoshenko,
        sup.foundation_modulus(),
        c_series / sup.spacing,
    )?;
    Ok(beam.solve(force, speed)?.deflection(0.0))
}

/// The speed (m/s) at which the cant `cant` (m) of a curve of radius
/// `radius` (m), rails `rail_centres` (m) apart, balances the centrifugal
/// acceleration: `V² / R = g tan(asin(E / G))`.
pub fn balance_speed(radius: f64, cant: f64, rail_centres: f64) -> f64 {
    ((cant / rail_centres).asin().tan() * GRAVITY * radius).sqrt()
}

/// A wheelset running over a smooth dip in both rails, on the seed's
/// moving track (a smooth, linear problem: the linear contact law, no
/// nonlinear suspension, no element boundaries), for the observed order of
/// the time integration against a fine step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DipProblem {
    /// The vehicle (built-in name).
    pub vehicle: &'static str,
    /// Speed, m/s.
    pub speed: f64,
    /// Depth of the dip, m (down positive).
    pub depth: f64,
    /// Its half-width (the Gaussian's `w`), m.
    pub width: f64,
    /// Where its bottom is, m (the run starts at x = 0).
    pub centre: f64,
    /// Duration of the run, s.
    pub duration: f64,
    /// The coarsest time step, s.
    pub dt: f64,
}

/// The dip problem: the single wheelset at 20 m/s over a 1 mm Gaussian dip
/// of half-width 0.2 m, 1 m ahead, for 0.1 s from a 0.1 ms step.
pub const DIP: DipProblem = DipProblem {
    vehicle: "single-wheelset",
    speed: 20.0,
    depth: 1e-3,
    width: 0.2,
    centre: 1.0,
    duration: 0.1,
    dt: 1e-4,
};

impl DipProblem {
    /// The rail-top profile at `x`, m: `d exp(−((x − x_c) / w)²)`.
    pub fn profile(&self, x: f64) -> f64 {
        let s = (x - self.centre) / self.width;
        self.depth * (-s * s).exp()
    }

    /// The profile sampled every 0.01 mm over the run, as positions and
    /// values: its linear interpolation is the smooth dip to 1e-12 m (under
    /// a contact stiffness of 1.5e9 N/m, 1e-3 N), far below the time
    /// integration's error at the finest step compared.
    pub fn samples(&self) -> (Vec<f64>, Vec<f64>) {
        let step = 1e-5;
        let n = (self.speed * self.duration / step).ceil() as usize + 2;
        let x: Vec<f64> = (0..n).map(|i| i as f64 * step).collect();
        let z = x.iter().map(|&x| self.profile(x)).collect();
        (x, z)
    }

    /// The end of the run, m.
    pub fn end_x(&self) -> f64 {
        self.speed * self.duration
    }
}
