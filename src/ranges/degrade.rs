//! The ranges of the degradation's inputs: the EN 13848-5 level limits
//! (`standards/en13848-5.yaml`, read by `crate::pipeline::degrade::level`),
//! the traffic (`--traffic`, or the `traffic:` of a site's or a study's
//! `degradation:` section, read by `crate::pipeline::degrade::traffic`)
//! and the loop's horizon and step bound (`--years`, `--max-increment`, or
//! the section's `years`, `max_increment`). The void threshold the loop
//! dates is the standard's `ineffective.void_gap` ([`super::standard`]).
//! The settlement laws' parameters carry their documented ranges in
//! `standards/settlement-laws.yaml` itself.
//!
//! The level limits' bounds are in mm, as the file writes them (`*_mm`);
//! the traffic's in MGT per year and passages per day, and the horizon in
//! years, as written.

use super::Range;

/// The upper speed of an EN 13848-5 speed band.
pub const LEVEL_BAND_SPEED: Range = Range {
    field: "bands[].up_to",
    input: "levels",
    min: 1.0,
    max: 150.0,
    text: "1 to 150 m/s (3.6 to 540 km/h), each band above the one before",
    why: "as a case's speed; the shipped bands end at 80 to 300 km/h",
};

/// A limit of longitudinal level D1 (mean to peak).
pub const LEVEL_LIMIT_MM: Range = Range {
    field: "bands[].alert_mm, bands[].alert_range_mm[*], bands[].intervention_range_mm[*], bands[].immediate_action_mm",
    input: "levels",
    min: 1.0,
    max: 50.0,
    text: "1 to 50 mm; alert_mm within alert_range_mm, each range low to high, the intervention range up to immediate_action_mm",
    why: "the shipped D1 limits are 4 mm (alert, 300 km/h) to 28 mm (immediate action, 80 km/h); the bounds leave a factor of about 2 either side",
};

/// A vehicle's tonnage per year.
pub const MGT_PER_YEAR: Range = Range {
    field: "traffic[].mgt_per_year",
    input: "traffic",
    min: 0.01,
    max: 500.0,
    text: "0.01 to 500 MGT/year (above 0)",
    why: "a busy main line carries 20 to 50 MGT a year, the heaviest heavy-haul lines a few hundred; 0.01 MGT is a few light trains a week",
};

/// A vehicle's passages per day.
pub const PASSAGES_PER_DAY: Range = Range {
    field: "traffic[].passages_per_day",
    input: "traffic",
    min: 0.01,
    max: 10000.0,
    text: "0.01 to 10000 per day (above 0)",
    why: "10000 a day is one passage every 9 s around the clock, more than the busiest lines' vehicles; 0.01 is one every 100 days",
};

/// The degradation's horizon.
pub const YEARS: Range = Range {
    field: "years, --years",
    input: "degrade, degradation",
    min: 1e-9,
    max: 100.0,
    text: "> 0 and at most 100 years (from 1e-9 years)",
    why: "ballast is renewed every few decades; a horizon may be as short as one passage (4e-8 years of a 20 t vehicle at 500 MGT/year)",
};

/// The bound on one loop step's differential settlement increment.
pub const MAX_INCREMENT: Range = Range {
    field: "max_increment, --max-increment",
    input: "degrade, degradation",
    min: 1e-6,
    max: 5e-3,
    text: "0.001 to 5 mm (default 0.1 mm)",
    why: "below 1 µm a 10 mm settlement takes 10 000 loop steps; above 5 mm one step could leap over the 7 mm void threshold",
};

/// The degradation's ranges, in the order of the README's table.
pub const ALL: &[Range] = &[
    LEVEL_BAND_SPEED,
    LEVEL_LIMIT_MM,
    MGT_PER_YEAR,
    PASSAGES_PER_DAY,
    YEARS,
    MAX_INCREMENT,
];
