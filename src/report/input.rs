//! What the report says about a study besides its tables: the study's
//! words, its standard, limits and layouts, and its track.

use crate::standards::{Layout, Radius, Standard};
use crate::track::TrackParams;
use crate::verdict::Limits;

/// A layout of the study, as checked against the standard.
#[derive(Clone, Debug)]
pub struct ReportLayout {
    /// Name.
    pub name: String,
    /// Where it came from.
    pub source: String,
    /// The layout.
    pub layout: Layout,
}

/// The track of the study, for the receptance figure.
#[derive(Clone, Debug)]
pub struct ReportTrack {
    /// Its argument (name or path).
    pub name: String,
    /// The parameters.
    pub params: TrackParams,
    /// Sleepers of the flexible section.
    pub sleepers: usize,
    /// Rail elements per bay.
    pub elements_per_bay: usize,
}

/// What the report says about the study besides the tables.
#[derive(Clone, Debug)]
pub struct ReportInput {
    /// Short name.
    pub study: String,
    /// Title.
    pub title: String,
    /// Description.
    pub description: String,
    /// The study file.
    pub origin: String,
    /// The program that ran the cases.
    pub program: String,
    /// The sleeper standard.
    pub standard: Standard,
    /// Where the layouts lie.
    pub radius: Radius,
    /// The engineering limits.
    pub limits: Limits,
    /// The layouts.
    pub layouts: Vec<ReportLayout>,
    /// The track (receptance figure), when it could be read.
    pub track: Option<ReportTrack>,
    /// The command that regenerates the report.
    pub command: String,
}
