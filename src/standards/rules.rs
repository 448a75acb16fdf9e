//! The rule-set data read from a standard's YAML file, its validation, and
//! the lookup of the rule set for a context (speed band × curvature band).
//!
//! File shape (every field is required unless marked optional; unknown
//! fields are refused):
//!
//! ```yaml
//! name: network-rail              # short name, used in reports and JSON
//! title: ...                      # one line
//! source: ...                     # where the numbers come from
//! ineffective:
//!   void_gap: 7 mm                # at or above this a sleeper is ineffective (> 0)
//!   source: ...
//! speed_bands:                    # ascending, not overlapping
//!   - {name: up to 60 mph, above: 0 mph, up_to: 60 mph}   # (above, up_to]
//!   - {name: class 1, above: 0 mph, up_to: 10 mph, track_class: 1}  # optional class
//! curvature_bands:                # each radius, and tangent track, in exactly one
//!   - {name: open, tangent: true, radius_above: 800 m}
//!   - {name: tight, radius_up_to: 800 m}
//!   # also degree_above / degree_up_to (chord definition), turnouts: true
//! rule_sets:                      # exactly one per speed band × curvature band
//!   - speed_band: up to 60 mph
//!     curvature_band: open
//!     rules:
//!       - in_length: {max: 6, window: 60 ft}     # max >= 0, window > 0
//!       - consecutive: {max: 2}                  # max >= 0
//!       - separation: {min_sound: 2}             # min_sound >= 1
//!       - min_effective: {min: 5, window: 39 ft} # min >= 1, window > 0
//! ```
//!
//! YAML anchors (`&length`, `*length`) may be used so that a window length is
//! written once.
//!
//! Every number's range (the threshold gap, band bounds, track classes,
//! counts and windows) is in [`crate::ranges::standard`], checked here.

use super::{EDGE_TOLERANCE, Radius, Selector, Site, StandardError, trim_number};
use crate::config::{Checker, ConfigError, parse_yaml};
use crate::embedded::{self, Kind, Source};
use crate::ranges::{shown, standard as R};
use crate::units::{Angle, Length, Speed};
use serde::{Deserialize, Serialize};
use std::fmt;
use std::str::FromStr;

mod validate;

/// Half of the 100 ft chord of the US degree-of-curve definition, m.
pub const HALF_CHORD_M: f64 = 15.24;

/// The degree of curve (rad) of a radius by the chord definition,
/// `D = 2·asin(50 ft / R)`; `None` for R < 50 ft, where no 100 ft chord fits.
pub fn degree_of_curve(radius_m: f64) -> Option<f64> {
    (radius_m >= HALF_CHORD_M).then(|| 2.0 * (HALF_CHORD_M / radius_m).asin())
}

/// The radius (m) of a degree of curve `d` (rad, 0 < d ≤ π) by the chord
/// definition, `R = 50 ft / sin(D/2)`.
pub fn radius_of_degree(d: f64) -> f64 {
    HALF_CHORD_M / (d / 2.0).sin()
}

/// The four generic rule kinds.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RuleKind {
    /// At most N ineffective in any closed window of length W.
    InLength,
    /// At most N adjacent ineffective.
    Consecutive,
    /// Runs separated by at least N sound sleepers.
    Separation,
    /// At least N effective in every window of length W.
    MinEffective,
}

impl RuleKind {
    /// All kinds, in the order they are reported.
    pub const ALL: [RuleKind; 4] = [
        RuleKind::InLength,
        RuleKind::Consecutive,
        RuleKind::Separation,
        RuleKind::MinEffective,
    ];

    /// The name used in files, flags and JSON (`in_length`, ...).
    pub fn name(self) -> &'static str {
        match self {
            RuleKind::InLength => "in_length",
            RuleKind::Consecutive => "consecutive",
            RuleKind::Separation => "separation",
            RuleKind::MinEffective => "min_effective",
        }
    }
}

impl fmt::Display for RuleKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for RuleKind {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let norm = s.trim().to_ascii_lowercase().replace('-', "_");
        RuleKind::ALL
            .into_iter()
            .find(|k| k.name() == norm)
            .ok_or_else(|| {
                format!(
                    "unknown rule `{s}` (rules: in_length, consecutive, separation, min_effective)"
                )
            })
    }
}

/// `in_length`: at most `max` ineffective sleepers in any closed window of
/// length `window`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InLength {
    /// The most ineffective sleepers allowed in one window (≥ 0).
    pub max: u32,
    /// The window length (> 0).
    pub window: Length,
}

/// `consecutive`: at most `max` adjacent ineffective sleepers.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Consecutive {
    /// The longest run allowed (≥ 0).
    pub max: u32,
}

/// `separation`: at least `min_sound` sound sleepers between two runs.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Separation {
    /// The fewest sound sleepers between two runs of ineffective ones (≥ 1).
    pub min_sound: u32,
}

/// `min_effective`: at least `min` effective sleepers in every window of
/// length `window` within the layout.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MinEffective {
    /// The fewest effective sleepers allowed in one window (≥ 1).
    pub min: u32,
    /// The window (segment) length (> 0).
    pub window: Length,
}

/// One rule of a rule set, written as a one-key map
/// `- in_length: {max: 6, window: 60 ft}`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "RuleEntry", into = "RuleEntry")]
pub enum Rule {
    /// See [`InLength`].
    InLength(InLength),
    /// See [`Consecutive`].
    Consecutive(Consecutive),
    /// See [`Separation`].
    Separation(Separation),
    /// See [`MinEffective`].
    MinEffective(MinEffective),
}

/// The map form of a rule (serde_yaml 0.9 reads enums only from `!tags`).
#[derive(Clone, Copy, Debug, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct RuleEntry {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    in_length: Option<InLength>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    consecutive: Option<Consecutive>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    separation: Option<Separation>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    min_effective: Option<MinEffective>,
}

impl TryFrom<RuleEntry> for Rule {
    type Error = String;
    fn try_from(e: RuleEntry) -> Result<Rule, String> {
        let rules: Vec<Rule> = [
            e.in_length.map(Rule::InLength),
            e.consecutive.map(Rule::Consecutive),
            e.separation.map(Rule::Separation),
            e.min_effective.map(Rule::MinEffective),
        ]
        .into_iter()
        .flatten()
        .collect();
        match rules[..] {
            [r] => Ok(r),
            _ => Err(format!(
                "a rule is one of in_length, consecutive, separation, min_effective with its \
                 parameters, one per list item (e.g. `- consecutive: {{max: 2}}`); found {} here",
                rules.len()
            )),
        }
    }
}

impl From<Rule> for RuleEntry {
    fn from(r: Rule) -> RuleEntry {
        let mut e = RuleEntry::default();
        match r {
            Rule::InLength(x) => e.in_length = Some(x),
            Rule::Consecutive(x) => e.consecutive = Some(x),
            Rule::Separation(x) => e.separation = Some(x),
            Rule::MinEffective(x) => e.min_effective = Some(x),
        }
        e
    }
}

impl Rule {
    /// The rule's kind.
    pub fn kind(&self) -> RuleKind {
        match self {
            Rule::InLength(_) => RuleKind::InLength,
            Rule::Consecutive(_) => RuleKind::Consecutive,
            Rule::Separation(_) => RuleKind::Separation,
            Rule::MinEffective(_) => RuleKind::MinEffective,
        }
    }

    /// The rule in words ("at most 6 ineffective in any 18.288 m").
    pub fn describe(&self) -> String {
        match self {
            Rule::InLength(r) => format!(
                "at most {} ineffective in any {} m",
                r.max,
                trim_number(r.window.0)
            ),
            Rule::Consecutive(r) => format!("at most {} consecutive ineffective", r.max),
            Rule::Separation(r) => {
                format!("runs separated by at least {} sound sleepers", r.min_sound)
            }
            Rule::MinEffective(r) => format!(
                "at least {} effective in every {} m",
                r.min,
                trim_number(r.window.0)
            ),
        }
    }
}

/// The void threshold and its provenance.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Ineffective {
    /// A sleeper whose void gap is at or above this is ineffective (> 0).
    pub void_gap: Length,
    /// Where the threshold comes from.
    pub source: String,
}

/// A speed band `(above, up_to]`, optionally a track class.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpeedBand {
    /// The band's name as the standard writes it ("65-100 mph", "class 3").
    pub name: String,
    /// Exclusive lower limit (≥ 0).
    pub above: Speed,
    /// Inclusive upper limit (> `above`).
    pub up_to: Speed,
    /// The track class this band is (optional; FRA).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub track_class: Option<u32>,
}

impl SpeedBand {
    fn holds(&self, v: Speed) -> bool {
        let tol = EDGE_TOLERANCE * self.up_to.0;
        v.0 > self.above.0 + tol && v.0 <= self.up_to.0 + tol
    }

    /// "65-100 mph", or "class 3 (up to 40 mph)" for a track class.
    pub fn label(&self) -> String {
        match self.track_class {
            Some(_) => format!(
                "{} (up to {} mph)",
                self.name,
                trim_number(self.up_to.mph())
            ),
            None => self.name.clone(),
        }
    }
}

/// A curvature band: which radii (and tangent track, turnouts) it covers.
///
/// A curve is in the band when the band gives at least one radius or degree
/// bound and the curve meets all of them. `radius_above` is exclusive
/// (R > value), `radius_up_to` inclusive (R ≤ value); likewise
/// `degree_above` (D > value) and `degree_up_to` (D ≤ value), D by the chord
/// definition ([`degree_of_curve`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CurvatureBand {
    /// The band's name.
    pub name: String,
    /// What the band covers, in the standard's words (optional).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub description: Option<String>,
    /// Tangent track belongs to this band.
    #[serde(default)]
    pub tangent: bool,
    /// Turnouts belong to this band, whatever their radius.
    #[serde(default)]
    pub turnouts: bool,
    /// Curves of radius > this (≥ 0; 0 m: every curve).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub radius_above: Option<Length>,
    /// Curves of radius ≤ this (> 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub radius_up_to: Option<Length>,
    /// Curves of degree > this (chord definition; 0 < value < 180°).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub degree_above: Option<Angle>,
    /// Curves of degree ≤ this (chord definition; 0 < value < 180°).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub degree_up_to: Option<Angle>,
}

impl CurvatureBand {
    fn has_curve_bounds(&self) -> bool {
        self.radius_above.is_some()
            || self.radius_up_to.is_some()
            || self.degree_above.is_some()
            || self.degree_up_to.is_some()
    }

    fn uses_degrees(&self) -> bool {
        self.degree_above.is_some() || self.degree_up_to.is_some()
    }

    /// Whether a plain-line curve of radius `r` (m, > 0) is in this band.
    /// `None` when a degree bound is given and r < 50 ft.
    fn holds_curve(&self, r: f64) -> Option<bool> {
        if !self.has_curve_bounds() {
            return Some(false);
        }
        let mut ok = true;
        if let Some(a) = self.radius_above {
            ok &= r > a.0 * (1.0 + EDGE_TOLERANCE);
        }
        if let Some(b) = self.radius_up_to {
            ok &= r <= b.0 * (1.0 + EDGE_TOLERANCE);
        }
        if self.uses_degrees() {
            let d = degree_of_curve(r)?;
            if let Some(a) = self.degree_above {
                ok &= d > a.0 * (1.0 + EDGE_TOLERANCE);
            }
            if let Some(b) = self.degree_up_to {
                ok &= d <= b.0 * (1.0 + EDGE_TOLERANCE);
            }
        }
        Some(ok)
    }

    /// The band's description, or its name.
    pub fn label(&self) -> &str {
        self.description.as_deref().unwrap_or(&self.name)
    }
}

/// The rules of one speed band × curvature band.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RuleSet {
    /// The speed band's name.
    pub speed_band: String,
    /// The curvature band's name.
    pub curvature_band: String,
    /// The rules (at least one).
    pub rules: Vec<Rule>,
}

impl RuleSet {
    /// The first rule of `kind`, if the set has one.
    pub fn rule(&self, kind: RuleKind) -> Option<&Rule> {
        self.rules.iter().find(|r| r.kind() == kind)
    }
}

/// The file as written.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct StandardFile {
    name: String,
    title: String,
    source: String,
    ineffective: Ineffective,
    speed_bands: Vec<SpeedBand>,
    curvature_bands: Vec<CurvatureBand>,
    rule_sets: Vec<RuleSet>,
}

/// A validated standard: bands and a complete table of rule sets.
#[derive(Clone, Debug, PartialEq)]
pub struct Standard {
    /// Short name (`network-rail`).
    pub name: String,
    /// One-line title.
    pub title: String,
    /// Where the numbers come from.
    pub source: String,
    /// The file it was read from (path or built-in repository path).
    pub origin: String,
    /// The void threshold and its provenance.
    pub ineffective: Ineffective,
    /// Speed bands, ascending.
    pub speed_bands: Vec<SpeedBand>,
    /// Curvature bands.
    pub curvature_bands: Vec<CurvatureBand>,
    /// `table[speed_band][curvature_band]` = index into `rule_sets`.
    table: Vec<Vec<usize>>,
    rule_sets: Vec<RuleSet>,
}

/// The rule set chosen for a context, with its bands.
#[derive(Clone, Copy, Debug)]
pub struct Cell<'a> {
    /// Index of the speed band.
    pub speed_index: usize,
    /// Index of the curvature band.
    pub curvature_index: usize,
    /// The speed band.
    pub speed_band: &'a SpeedBand,
    /// The curvature band.
    pub curvature_band: &'a CurvatureBand,
    /// The rules.
    pub rule_set: &'a RuleSet,
}

impl Standard {
    /// Reads and validates a standard from a resolved source (a file or a
    /// built-in; see [`embedded::resolve`]).
    pub fn load(source: &Source) -> Result<Standard, ConfigError> {
        Standard::parse(&source.text, &source.origin)
    }

    /// Resolves `arg` (a path, or a built-in name such as `network-rail`)
    /// and loads it.
    pub fn resolve(arg: &str) -> Result<Standard, ConfigError> {
        Standard::load(&embedded::resolve(Kind::Standard, arg)?)
    }

    /// Parses and validates YAML text; `origin` names the file in errors.
    pub fn parse(text: &str, origin: &str) -> Result<Standard, ConfigError> {
        let file: StandardFile = parse_yaml(text, origin)?;
        validate::validate(file, origin)
    }

    /// All rule sets in file order.
    pub fn rule_sets(&self) -> &[RuleSet] {
        &self.rule_sets
    }

    /// The rule set of speed band `s` and curvature band `c` (indices).
    pub fn cell(&self, s: usize, c: usize) -> Cell<'_> {
        Cell {
            speed_index: s,
            curvature_index: c,
            speed_band: &self.speed_bands[s],
            curvature_band: &self.curvature_bands[c],
            rule_set: &self.rule_sets[self.table[s][c]],
        }
    }

    /// The index of the speed band chosen by `selector`.
    pub fn speed_band_index(&self, selector: Selector) -> Result<usize, StandardError> {
        match selector {
            Selector::LineSpeed(v) => {
                if !(v.0.is_finite() && v.0 > 0.0) {
                    return Err(StandardError::SpeedNotPositive {
                        standard: self.name.clone(),
                        speed_mph: v.mph(),
                    });
                }
                if let Some(i) = self.speed_bands.iter().position(|b| b.holds(v)) {
                    return Ok(i);
                }
                let first = &self.speed_bands[0];
                let last = &self.speed_bands[self.speed_bands.len() - 1];
                let tol = EDGE_TOLERANCE * last.up_to.0;
                if v.0 > last.up_to.0 + tol || v.0 <= first.above.0 + tol {
                    Err(StandardError::SpeedOutOfRange {
                        standard: self.name.clone(),
                        speed_mph: round_mph(v.mph()),
                        range: format!(
                            "above {} mph up to {} mph",
                            trim_number(first.above.mph()),
                            trim_number(last.up_to.mph())
                        ),
                    })
                } else {
                    Err(StandardError::SpeedInNoBand {
                        standard: self.name.clone(),
                        speed_mph: round_mph(v.mph()),
                        bands: self.band_list(),
                    })
                }
            }
            Selector::TrackClass(c) => self
                .speed_bands
                .iter()
                .position(|b| b.track_class == Some(c))
                .ok_or_else(|| StandardError::UnknownTrackClass {
                    standard: self.name.clone(),
                    class: c,
                    classes: {
                        let cs: Vec<String> = self
                            .speed_bands
                            .iter()
                            .filter_map(|b| b.track_class.map(|c| c.to_string()))
                            .collect();
                        if cs.is_empty() {
                            "none: it selects by line speed, give a line speed".to_string()
                        } else {
                            cs.join(", ")
                        }
                    },
                }),
        }
    }

    /// The index of the curvature band of `site`.
    pub fn curvature_band_index(&self, site: Site) -> Result<usize, StandardError> {
        let no_band = |what: String| StandardError::NoCurvatureBand {
            standard: self.name.clone(),
            what,
        };
        if site.turnout {
            return self
                .curvature_bands
                .iter()
                .position(|b| b.turnouts)
                .ok_or_else(|| no_band("the standard has no curvature band for turnouts".into()));
        }
        match site.radius {
            Radius::Tangent => self
                .curvature_bands
                .iter()
                .position(|b| b.tangent)
                .ok_or_else(|| no_band("the standard has no band for tangent track".into())),
            Radius::Curve(r) => {
                if !(r.0.is_finite() && r.0 > 0.0) {
                    return Err(no_band(format!("radius {} m must be > 0", r.0)));
                }
                let mut found = None;
                for (i, b) in self.curvature_bands.iter().enumerate() {
                    match b.holds_curve(r.0) {
                        None => {
                            return Err(no_band(format!(
                                "radius {} m is below 15.24 m (50 ft), where the chord \
                                 definition of degree of curve used by band `{}` is undefined",
                                trim_number(r.0),
                                b.name
                            )));
                        }
                        Some(true) if found.is_none() => found = Some(i),
                        Some(true) => {
                            return Err(no_band(format!(
                                "radius {} m is in two curvature bands",
                                trim_number(r.0)
                            )));
                        }
                        Some(false) => {}
                    }
                }
                found.ok_or_else(|| {
                    no_band(format!(
                        "radius {} m is in no curvature band",
                        trim_number(r.0)
                    ))
                })
            }
        }
    }

    /// The rule set (with its bands) for a selector and site.
    pub fn select(&self, selector: Selector, site: Site) -> Result<Cell<'_>, StandardError> {
        let s = self.speed_band_index(selector)?;
        let c = self.curvature_band_index(site)?;
        Ok(self.cell(s, c))
    }

    fn band_list(&self) -> String {
        self.speed_bands
            .iter()
            .map(|b| {
                format!(
                    "{}: ({}, {}] mph",
                    b.name,
                    trim_number(b.above.mph()),
                    trim_number(b.up_to.mph())
                )
            })
            .collect::<Vec<_>>()
            .join("; ")
    }
}

fn round_mph(v: f64) -> f64 {
    (v * 1e6).round() / 1e6
}

#[cfg(test)]
mod tests {
    use super::*;

    const MINI: &str = "\
name: mini
title: t
source: s
ineffective: {void_gap: 7 mm, source: s}
speed_bands:
  - {name: slow, above: 0 mph, up_to: 60 mph}
  - {name: fast, above: 60 mph, up_to: 100 mph}
curvature_bands:
  - {name: open, tangent: true, radius_above: 800 m}
  - {name: tight, radius_up_to: 800 m}
rule_sets:
  - speed_band: slow
    curvature_band: open
    rules: [{in_length: {max: 6, window: &w 60 ft}}, {consecutive: {max: 2}}]
  - {speed_band: slow, curvature_band: tight, rules: [{in_length: {max: 6, window: *w}}]}
  - {speed_band: fast, curvature_band: open, rules: [{separation: {min_sound: 2}}]}
  - {speed_band: fast, curvature_band: tight, rules: [{consecutive: {max: 1}}]}
";

    fn err(text: &str) -> String {
        Standard::parse(text, "x.yaml").unwrap_err().to_string()
    }

    #[test]
    fn reads_rules_bands_and_anchors() {
        let s = Standard::parse(MINI, "x.yaml").unwrap();
        let cell = s.cell(0, 1);
        assert_eq!(cell.rule_set.speed_band, "slow");
        assert_eq!(cell.rule_set.curvature_band, "tight");
        match cell.rule_set.rules[0] {
            Rule::InLength(r) => {
                assert_eq!(r.max, 6);
                assert!((r.window.0 - 18.288).abs() < 1e-12);
            }
            other => panic!("{other:?}"),
        }
        assert!((s.ineffective.void_gap.0 - 0.007).abs() < 1e-15);
    }

    #[test]
    fn speed_bands_are_half_open() {
        let s = Standard::parse(MINI, "x.yaml").unwrap();
        let band = |mph: f64| s.speed_band_index(Selector::LineSpeed(Speed::from_mph(mph)));
        assert_eq!(band(60.0).unwrap(), 0);
        assert_eq!(band(60.000001).unwrap(), 1);
        assert_eq!(band(100.0).unwrap(), 1);
        // 96.56064 km/h is 60 mph: the edge survives the unit conversion.
        assert_eq!(
            s.speed_band_index(Selector::LineSpeed("96.56064 km/h".parse().unwrap()))
                .unwrap(),
            0
        );
        let e = band(100.5).unwrap_err().to_string();
        assert!(e.contains("outside the standard's range"), "{e}");
        assert!(matches!(
            band(0.0).unwrap_err(),
            StandardError::SpeedNotPositive { .. }
        ));
        assert!(matches!(
            band(-5.0).unwrap_err(),
            StandardError::SpeedNotPositive { .. }
        ));
        let e = s
            .speed_band_index(Selector::TrackClass(3))
            .unwrap_err()
            .to_string();
        assert!(e.contains("line speed"), "{e}");
    }

    #[test]
    fn radius_bands_tight_is_closed_at_800() {
        let s = Standard::parse(MINI, "x.yaml").unwrap();
        let band = |r: Radius| s.curvature_band_index(Site::plain(r)).unwrap();
        assert_eq!(band(Radius::Tangent), 0);
        assert_eq!(band(Radius::curve_m(800.0)), 1);
        assert_eq!(band(Radius::curve_m(800.01)), 0);
        assert_eq!(band(Radius::curve_m(550.0)), 1);
        assert_eq!(band(Radius::curve_m(1200.0)), 0);
        let e = s
            .curvature_band_index(Site {
                radius: Radius::Tangent,
                turnout: true,
            })
            .unwrap_err()
            .to_string();
        assert!(e.contains("turnouts"), "{e}");
    }

    #[test]
    fn chord_definition_of_degree() {
        // 2 degrees: R = 15.24 m / sin(1 deg) = 873.232 m.
        let r2 = radius_of_degree(2f64.to_radians());
        assert!((r2 - 873.232).abs() < 1e-3, "{r2}");
        let d = degree_of_curve(r2).unwrap().to_degrees();
        assert!((d - 2.0).abs() < 1e-12);
        // The arc definition (5729.58 ft / D) is within 0.1 m for 2 degrees.
        let arc = 0.3048 * 100.0 / 2f64.to_radians();
        assert!((arc - r2).abs() < 0.11, "{arc}");
        assert!(degree_of_curve(15.0).is_none());
    }

    #[test]
    fn bad_files_name_the_field() {
        let e = err(&MINI.replace("max: 2}", "max: 2, maximum: 3}"));
        assert!(e.contains("maximum"), "{e}");
        let e = err(&MINI.replace("consecutive: {max: 1}", "consecutiv: {max: 1}"));
        assert!(e.contains("consecutiv"), "{e}");
        assert!(e.contains("rule_sets[3]"), "{e}");
        let e = err(&MINI.replace("max: 6, window: &w", "max: -6, window: &w"));
        assert!(e.contains("rule_sets[0]"), "{e}");
        let e = err(&MINI.replace("void_gap: 7 mm", "void_gap: -7 mm"));
        assert!(e.contains("ineffective.void_gap"), "{e}");
        assert!(e.contains("0.1 to 50 mm"), "{e}");
        let e = err(&MINI.replace("void_gap: 7 mm", "void_gap: 7 mph"));
        assert!(e.contains("speed"), "{e}");
        let e = err(&MINI.replace(
            "{speed_band: fast, curvature_band: tight",
            "{speed_band: fats, curvature_band: tight",
        ));
        assert!(e.contains("unknown speed band `fats`"), "{e}");
        assert!(e.contains("no rule set for speed band `fast`"), "{e}");
        let e = err(&MINI.replace("radius_up_to: 800 m", "radius_up_to: 700 m"));
        assert!(e.contains("exactly one band"), "{e}");
        let e = err(&MINI.replace("above: 60 mph, up_to: 100", "above: 50 mph, up_to: 100"));
        assert!(e.contains("overlap"), "{e}");
        let e = err(&MINI.replace("separation: {min_sound: 2}", "separation: {min_sound: 0}"));
        assert!(e.contains("min_sound"), "{e}");
        let e = err("name: [unclosed\n");
        assert!(e.starts_with("x.yaml"), "{e}");
        let e = err("");
        assert!(e.contains("empty"), "{e}");
    }

    #[test]
    fn rule_kind_names() {
        for k in RuleKind::ALL {
            assert_eq!(k.name().parse::<RuleKind>().unwrap(), k);
        }
        assert_eq!("in-length".parse::<RuleKind>().unwrap(), RuleKind::InLength);
        assert!(
            "length"
                .parse::<RuleKind>()
                .unwrap_err()
                .contains("in_length")
        );
    }
}
