//! The ranges of the standards' numeric fields (`standards/*.yaml` rule
//! sets, read by `crate::standards`) and of the engineering limits
//! (`standards/limits.yaml`, read by `crate::verdict::limits`).

use super::Range;

/// The gap at or above which a standard calls a sleeper ineffective.
pub const VOID_GAP: Range = Range {
    field: "ineffective.void_gap",
    input: "standard",
    min: 1e-4,
    max: 0.05,
    text: "0.1 to 50 mm",
    why: "the shipped standards call a sleeper ineffective from a 7 mm void; above 50 mm no supported sleeper is left to call sound",
};

/// The bounds of a speed band.
pub const BAND_SPEED: Range = Range {
    field: "speed_bands[].above, speed_bands[].up_to",
    input: "standard",
    min: 0.0,
    max: 150.0,
    text: "0 to 150 m/s (0 to 335 mph), up_to above above",
    why: "as a case's speed",
};

/// A speed band's track class.
pub const TRACK_CLASS: Range = Range {
    field: "speed_bands[].track_class",
    input: "standard",
    min: 1.0,
    max: 9.0,
    text: "1 to 9",
    why: "the FRA's track classes are 1 to 5 and the high-speed classes 6 to 9 (49 CFR 213.9, 213.307)",
};

/// The radius bounds of a curvature band.
pub const BAND_RADIUS: Range = Range {
    field: "curvature_bands[].radius_above, curvature_bands[].radius_up_to",
    input: "standard",
    min: 0.0,
    max: 1e5,
    text: "0 to 100 km (radius_up_to above 0)",
    why: "as a case's radius; `radius_above: 0 m` takes every curve",
};

/// The degree-of-curve bounds of a curvature band.
pub const BAND_DEGREE: Range = Range {
    field: "curvature_bands[].degree_above, curvature_bands[].degree_up_to",
    input: "standard",
    min: 1.0e-2 * std::f64::consts::PI / 180.0,
    max: 20.0 * std::f64::consts::PI / 180.0,
    text: "0.01 to 20 deg (100 ft chord)",
    why: "1 deg is a 1746 m radius, 17.5 deg the 100 m below which no sleeper standard applies",
};

/// The largest count a rule allows.
pub const RULE_MAX: Range = Range {
    field: "rule_sets[].rules[].in_length.max, rule_sets[].rules[].consecutive.max",
    input: "standard",
    min: 0.0,
    max: 200.0,
    text: "0 to 200 sleepers",
    why: "the shipped rules allow 1 to 6; 200 sleepers is 130 m of track",
};

/// The smallest count a rule asks for.
pub const RULE_MIN: Range = Range {
    field: "rule_sets[].rules[].separation.min_sound, rule_sets[].rules[].min_effective.min",
    input: "standard",
    min: 1.0,
    max: 200.0,
    text: "1 to 200 sleepers",
    why: "0 sound sleepers between two runs would make them one run; the shipped rules ask for 2 to 14",
};

/// The window of a rule.
pub const RULE_WINDOW: Range = Range {
    field: "rule_sets[].rules[].in_length.window, rule_sets[].rules[].min_effective.window",
    input: "standard",
    min: 0.1,
    max: 1000.0,
    text: "0.1 to 1000 m",
    why: "the shipped windows are 39 ft and 60 ft (12 and 18 m)",
};

/// A limit on a force.
pub const LIMIT_FORCE: Range = Range {
    field: "limits[].max (a force)",
    input: "limits",
    min: 1e3,
    max: 1e7,
    text: "1 kN to 10 MN",
    why: "a static wheel load is about 100 kN; the shipped force limits are 161 to 228 kN",
};

/// A limit on a stress or pressure.
pub const LIMIT_STRESS: Range = Range {
    field: "limits[].max (a stress or pressure)",
    input: "limits",
    min: 1e6,
    max: 1e10,
    text: "1 MPa to 10 GPa",
    why: "rail steel yields at about 500 MPa and wheel-rail contact pressures reach 1 to 2 GPa; the shipped rail bending limit is 172 MPa",
};

/// A limit on a ratio (Y/Q).
pub const LIMIT_RATIO: Range = Range {
    field: "limits[].max (a ratio: Y/Q)",
    input: "limits",
    min: 0.01,
    max: 10.0,
    text: "0.01 to 10",
    why: "Nadal's flange-climb limit is 0.8 to 1.2 for flange angles of 60 to 70 deg",
};

/// The standards' and limits' ranges, in the order of the README's table.
pub const ALL: &[Range] = &[
    VOID_GAP,
    BAND_SPEED,
    TRACK_CLASS,
    BAND_RADIUS,
    BAND_DEGREE,
    RULE_MAX,
    RULE_MIN,
    RULE_WINDOW,
    LIMIT_FORCE,
    LIMIT_STRESS,
    LIMIT_RATIO,
];
