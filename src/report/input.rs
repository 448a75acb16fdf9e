//! What the report says about a study besides its tables: the study's
//! words, what its verdicts are decided on (standard, radius, limits,
//! layouts), and its track.

use crate::track::TrackParams;
use crate::verdict::Criteria;
use crate::verdict::compliance::StudyLayout;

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
    /// The standard, the study's radius and the engineering limits its
    /// verdicts are decided on.
    pub criteria: Criteria,
    /// The layouts.
    pub layouts: Vec<StudyLayout>,
    /// The track (receptance figure), when it could be read.
    pub track: Option<ReportTrack>,
    /// The command that regenerates the report.
    pub command: String,
}
