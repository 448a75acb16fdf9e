//! The ranges of a measured wheel or rail profile file (SIMPACK `.prr`/
//! `.prw`, MiniProf `.ban`/`.whl`, CSV; read by `crate::contact::profile`):
//! its points' coordinates, their number and spacing, and the local fit's
//! window. The coordinates are checked as read (in the file's frame, in mm
//! once a SIMPACK file's `spline` options are applied), before the
//! orientation and datum are found.
//!
//! The points are in order along the profile, either way round (a file
//! from the field side is reversed); the lateral coordinate need not grow
//! along it (a flange may fold back). Consecutive points closer than
//! 0.1 µm are one point.

use super::Range;

/// A point's lateral or vertical coordinate.
pub const PROFILE_COORDINATE: Range = Range {
    field: "point (lateral, vertical)",
    input: "profile",
    min: -0.5,
    max: 0.5,
    text: "-500 to 500 mm, a finite number",
    why: "a wheel profile is about 140 mm wide and a rail head 75 mm; half a metre leaves room for any measuring device's datum; a file in µm read as mm is refused",
};

/// The number of distinct points.
pub const PROFILE_POINTS: Range = Range {
    field: "points (their number)",
    input: "profile",
    min: 5.0,
    max: 20000.0,
    text: "5 to 20000 points, at least 5 of them distinct",
    why: "the Manchester benchmark's files have 400 to 500 points; 20000 is a point every 10 µm over 200 mm; the local fit needs 5",
};

/// The distance between consecutive points.
pub const PROFILE_STEP: Range = Range {
    field: "point (distance from the point before)",
    input: "profile",
    min: 0.0,
    max: 0.02,
    text: "at most 20 mm",
    why: "the benchmark's points are 0.02 to 1.7 mm apart; a longer jump is a hole in the measurement or points out of order, which the fit would bridge with a straight line",
};

/// The half-width of the local parabola fit (`ReadOptions::half_window`).
pub const PROFILE_HALF_WINDOW: Range = Range {
    field: "half_window",
    input: "profile reading (library)",
    min: 1e-4,
    max: 1e-2,
    text: "0.1 to 10 mm (default 1 mm)",
    why: "below 0.1 mm the fit follows the measurement noise; above 10 mm it smooths the flange root (on S1002 a 13 mm radius over 3.4 mm) into its neighbours",
};

/// The profile file's ranges, in the order of the README's table.
pub const ALL: &[Range] = &[
    PROFILE_COORDINATE,
    PROFILE_POINTS,
    PROFILE_STEP,
    PROFILE_HALF_WINDOW,
];
