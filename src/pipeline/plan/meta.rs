//! The study's record, `study.json`: what a report needs to know about the
//! study, written into the results folder when the study is planned and
//! beside the tables when it is reduced, so that a report can be made
//! anywhere from a tables folder alone.
//!
//! It names the study's inputs as the study gave them (the standard, the
//! limits, the radius, the first case's track and section) and holds each
//! layout as it was placed on the flexible section ([`LayoutMeta`]), with
//! the layout the standard is checked on as plain data ([`LayoutRecord`]).

use super::file::TraceSpec;
use crate::standards::{Layout, Sleeper};
use crate::units::Length;
use serde::{Deserialize, Serialize};

/// The program that writes the files, as recorded in them (and hashed
/// into every case id).
pub const PROGRAM: &str = concat!("voidtrack ", env!("CARGO_PKG_VERSION"));

/// A study's description as written to `study.json` in the results and
/// tables folders: self-contained, so that a report can be made elsewhere.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StudyMeta {
    /// The program that planned the study.
    pub program: String,
    /// Short name.
    pub study: String,
    /// One line.
    pub title: String,
    /// A paragraph.
    pub description: String,
    /// The study file (path or built-in repository path).
    pub origin: String,
    /// Its folder, when a file.
    pub base_dir: Option<String>,
    /// SHA-256 of the study file.
    pub study_sha256: String,
    /// The standard argument.
    pub standard: String,
    /// The limits argument.
    pub limits: String,
    /// Where the layouts lie.
    pub radius: String,
    /// The track of the study's first case (for the receptance plot).
    pub track: String,
    /// Sleepers of the first case's flexible section.
    pub sleepers: usize,
    /// Rail elements per bay of the first case.
    pub elements_per_bay: usize,
    /// The layouts as placed on the section.
    pub layouts: Vec<LayoutMeta>,
    /// Number of cases.
    pub cases: usize,
    /// The time histories the tables carry (none for most studies).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub traces: Vec<TraceSpec>,
}

/// One layout of a study as placed on the flexible section.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LayoutMeta {
    /// Name.
    pub name: String,
    /// Where it came from, in words.
    pub source: String,
    /// S/V over the section (V: a void gap).
    pub voided: String,
    /// The layout the standard is checked on.
    pub checked: LayoutRecord,
}

/// A layout as data: positions, gaps and marks.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LayoutRecord {
    /// Positions, m.
    pub positions_m: Vec<f64>,
    /// Gaps, mm.
    pub gaps_mm: Vec<f64>,
    /// Sleepers marked ineffective whatever their gap.
    pub marked: Vec<usize>,
}

impl LayoutRecord {
    /// The record of a layout.
    pub fn of(l: &Layout) -> Self {
        LayoutRecord {
            positions_m: l.sleepers().iter().map(|s| s.position.0).collect(),
            gaps_mm: l.sleepers().iter().map(|s| s.gap.mm()).collect(),
            marked: l
                .sleepers()
                .iter()
                .enumerate()
                .filter(|(_, s)| s.marked_ineffective)
                .map(|(i, _)| i)
                .collect(),
        }
    }

    /// The layout back.
    pub fn layout(&self) -> Result<Layout, crate::standards::LayoutError> {
        let sleepers = self
            .positions_m
            .iter()
            .zip(&self.gaps_mm)
            .enumerate()
            .map(|(i, (&x, &g))| Sleeper {
                position: Length(x),
                gap: Length::from_mm(g),
                marked_ineffective: self.marked.contains(&i),
            })
            .collect();
        Layout::new(sleepers, "study.json")
    }
}
