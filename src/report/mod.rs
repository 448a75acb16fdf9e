//! Stage 4: the report of a study, from the reduced tables
//! ([`crate::reduce::Tables`]).
//!
//! `REPORT/` holds `index.html` (self-contained: the figures inline as SVG),
//! `report.md` (the same text; the figures as the SVG files next to it), the
//! figures `fig-*.svg`, and CSV tables: `maxima.csv`, `distribution.csv`,
//! `trends.csv`, `cases.csv` (as reduced), `compliance.csv` (each layout at
//! each speed band of the standard), `limit-checks.csv` (each case against
//! each engineering limit) and `receptance.csv`. A study none of whose
//! cases finished gets only its opening (saying so, with the failed cases)
//! and `cases.csv`: no figure, table or verdict.
//!
//! Figures, after the seed's: the force distribution around the void
//! (Fig. 9; per sleeper i−3..i+3 as a percentage of the nominal twin's value
//! at the same sleeper, around the middle void of each layout), the increase
//! of wheel-rail, pad and ballast force against speed with the seed's trend
//! laws (Fig. 10), the rail foot bending stress against ballast stiffness,
//! nominal and voided (Fig. 11), its increase (Fig. 12), and the track's
//! vertical receptance above a sleeper and at mid-span for each ballast
//! stiffness of the study (Fig. 3).
//!
//! The report draws; it does not decide. The pass/fail tables come from
//! [`crate::verdict`], and every section reads the reduced tables (the
//! receptance section also evaluates the track model of
//! [`ReportInput::track`] at its frequencies):
//!
//! - [`sections::summary`]: the study in one paragraph, the failed cases;
//! - [`sections::compliance`]: the layouts against the standard;
//! - [`sections::voids`]: the maxima of the voided cases, Fig. 9;
//! - [`sections::trends`]: Fig. 10, the trends, the seed's tangent findings;
//! - [`sections::stress`]: Figs. 11 and 12;
//! - [`sections::curving`]: Figs. 13-16, Y/Q against Nadal;
//! - [`sections::traces`]: the time histories (Fig. 5);
//! - [`sections::limits`]: the engineering limits;
//! - [`sections::receptance`]: Fig. 3;
//! - [`sections::files`]: the list of files, and the tables as CSV.
//!
//! [`doc`] is the document model (Markdown and HTML), [`plot`] the charts.
//!
//! The report holds no wall times or dates, so regenerating it from the
//! same results gives the same files.

mod columns;
pub mod doc;
mod error;
mod input;
pub mod plot;
pub mod route;
pub mod sections;

pub use error::ReportError;
pub use input::{ReportInput, ReportTrack};

use crate::fsio::{FileError, write_bytes_atomic};
use crate::reduce::Tables;
use crate::table::write_csv;
use crate::verdict::compliance::of_layouts;
use doc::Draft;
use polars::prelude::*;
use sections::{
    compliance, curving, files, limits, receptance, stress, summary, traces, trends, voids,
};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// What was written.
#[derive(Clone, Debug, PartialEq)]
pub struct ReportSummary {
    /// The files written.
    pub files: Vec<PathBuf>,
    /// Cases by status (`ok`, `error`, `missing`).
    pub statuses: BTreeMap<String, usize>,
    /// Case × limit checks that failed.
    pub limit_failures: usize,
    /// Figures.
    pub figures: usize,
}

impl ReportSummary {
    /// True when no case of the report finished: it holds no verdict.
    pub fn none_finished(&self) -> bool {
        !self.statuses.contains_key("ok")
    }
}

/// Writes the report of `tables` into `out`.
pub fn write(
    input: &ReportInput,
    tables: &Tables,
    out: &Path,
) -> Result<ReportSummary, ReportError> {
    std::fs::create_dir_all(out).map_err(|e| FileError::new(out, e))?;
    let mut files = Vec::new();
    let mut draft = Draft::default();
    let statuses = summary::status_counts(&tables.cases)?;
    let layouts = of_layouts(&input.criteria, &input.layouts, &tables.cases)?;
    summary::section(&mut draft, input, &tables.cases, &statuses, &layouts)?;
    if !statuses.contains_key("ok") {
        return write_no_result(draft, input, tables, out, statuses);
    }
    let df = compliance::section(&mut draft, &layouts)?;
    write_table(out, "compliance", df, &mut files)?;

    let curved = layouts.sites.iter().any(Option::is_some);
    if summary::voided_count(&tables.cases)? > 0 {
        voids::section(&mut draft, input, tables)?;
        trends::section(&mut draft, input, tables, curved)?;
        stress::section(&mut draft, &tables.maxima)?;
    }
    // Curves: high and low rail (Figs. 13-16) and Y/Q against Nadal.
    if curved && tables.rail_maxima.height() > 0 {
        curving::section(&mut draft, input, tables)?;
    }
    // Time histories (Fig. 5).
    if tables.traces.height() > 0 {
        traces::section(&mut draft, tables)?;
    }
    let unfinished = statuses
        .iter()
        .filter(|(k, _)| k.as_str() != "ok")
        .map(|(_, n)| n)
        .sum();
    let (checks, limit_failures) = limits::section(&mut draft, input, &tables.maxima, unfinished)?;
    write_table(out, "limit-checks", checks, &mut files)?;
    // Fig. 3.
    if let Some(track) = &input.track {
        let stiffnesses = columns::unique_f64(&tables.maxima, "ballast_stiffness_kn_per_mm")?;
        let df = receptance::section(&mut draft, track, &stiffnesses)?;
        write_table(out, "receptance", df, &mut files)?;
    }
    files::section(&mut draft, tables);

    files.extend(files::write_tables(out, tables)?);
    for (file, svg) in &draft.figures {
        let p = out.join(file);
        write_bytes_atomic(&p, svg.as_bytes())?;
        files.push(p);
    }
    write_documents(out, &input.title, &draft, &mut files)?;
    Ok(ReportSummary {
        files,
        statuses,
        limit_failures,
        figures: draft.figures.len(),
    })
}

/// Writes `report.md` and `index.html` of `draft` into `out`.
fn write_documents(
    out: &Path,
    title: &str,
    draft: &Draft,
    files: &mut Vec<PathBuf>,
) -> Result<(), ReportError> {
    for (name, text) in [
        ("report.md", doc::markdown(&draft.blocks)),
        ("index.html", doc::html(title, &draft.blocks)),
    ] {
        let p = out.join(name);
        write_bytes_atomic(&p, text.as_bytes())?;
        files.push(p);
    }
    Ok(())
}

/// The report of a study none of whose cases finished: the opening (the
/// study, a paragraph saying that no case finished, the failed cases with
/// their errors) and `cases.csv`; no figure, table or verdict, since there
/// is no result to judge ("0 of 0 checks fail" would be one).
fn write_no_result(
    mut draft: Draft,
    input: &ReportInput,
    tables: &Tables,
    out: &Path,
    statuses: BTreeMap<String, usize>,
) -> Result<ReportSummary, ReportError> {
    draft.push(doc::Block::Heading(2, "Files".into()));
    draft.push(doc::Block::List(vec![
        "`cases.csv`: every case with its inputs (`case_json`), status and error.".into(),
    ]));
    let mut files = Vec::new();
    write_table(out, "cases", tables.cases.clone(), &mut files)?;
    write_documents(out, &input.title, &draft, &mut files)?;
    Ok(ReportSummary {
        files,
        statuses,
        limit_failures: 0,
        figures: 0,
    })
}

/// Writes `df` as `NAME.csv` into `out` and lists the file.
fn write_table(
    out: &Path,
    name: &str,
    mut df: DataFrame,
    files: &mut Vec<PathBuf>,
) -> Result<(), ReportError> {
    let p = out.join(format!("{name}.csv"));
    write_csv(&p, &mut df)?;
    files.push(p);
    Ok(())
}
