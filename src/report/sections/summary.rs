//! The opening of the report: the study in one paragraph (its cases by
//! status, voided and nominal, its standard, limits and sites, the program
//! and the command that regenerates the report) and the cases that failed;
//! when none finished, a paragraph that says so (and the report stops
//! there: see [`crate::report::write`]).

use crate::report::columns::site_text;
use crate::report::doc::{Block, Draft};
use crate::report::error::ReportError;
use crate::report::input::ReportInput;
use crate::table::{bools, f64s, strs};
use crate::verdict::compliance::Compliance;
use polars::prelude::*;
use std::collections::BTreeMap;

/// The heading, the study in one paragraph and the failed cases.
pub fn section(
    doc: &mut Draft,
    input: &ReportInput,
    cases: &DataFrame,
    statuses: &BTreeMap<String, usize>,
    compliance: &Compliance,
) -> Result<(), ReportError> {
    let sites = &compliance.sites;
    let n_cases: usize = statuses.values().sum();
    doc.push(Block::Heading(1, input.title.clone()));
    if !input.description.is_empty() {
        doc.push(Block::Para(input.description.clone()));
    }
    let voided_n = voided_count(cases)?;
    doc.push(Block::Para(format!(
        "Study `{}` (`{}`): {n_cases} cases, {voided_n} voided and {} nominal; {}. Standard `{}`, limits `{}`, {}. Program {}. Regenerate with `{}`.",
        input.study,
        input.origin,
        n_cases - voided_n,
        statuses
            .iter()
            .map(|(k, v)| format!("{v} {k}"))
            .collect::<Vec<_>>()
            .join(", "),
        compliance.standard,
        input.criteria.limits.name,
        match sites[..] {
            [None] => "tangent track".to_string(),
            [r] => format!("radius {}", site_text(r)),
            _ => format!(
                "{} (each case checked against the standard at its own radius)",
                sites
                    .iter()
                    .map(|r| match r {
                        None => "tangent track".to_string(),
                        r => format!("radius {}", site_text(*r)),
                    })
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        },
        input.program,
        input.command
    )));
    if !statuses.contains_key("ok") {
        doc.push(no_result(statuses));
    }
    if let Some(errors) = failed_cases(cases)? {
        doc.push(Block::Heading(2, "Failed cases".into()));
        doc.push(Block::List(errors));
    }
    Ok(())
}

/// The paragraph of a report none of whose cases finished: it says so,
/// and that the report judges nothing.
fn no_result(statuses: &BTreeMap<String, usize>) -> Block {
    let n: usize = statuses.values().sum();
    Block::Para(format!(
        "No case finished: not one of the {n} cases has a result ({}), so this report holds no verdict: no maxima, figures, trends, comparison with the standard or limit checks. The failed cases are listed below with their errors; correct them and regenerate the report.",
        statuses
            .iter()
            .map(|(k, v)| format!("{v} {k}"))
            .collect::<Vec<_>>()
            .join(", ")
    ))
}

/// The number of voided cases.
pub fn voided_count(cases: &DataFrame) -> Result<usize, ReportError> {
    Ok(bools(cases, "voided")?
        .iter()
        .filter(|v| **v == Some(true))
        .count())
}

/// Cases by status (`ok`, `error`, `missing`).
pub fn status_counts(cases: &DataFrame) -> Result<BTreeMap<String, usize>, ReportError> {
    let counts = cases
        .clone()
        .lazy()
        .group_by([col("status")])
        .agg([len().alias("n")])
        .sort(["status"], SortMultipleOptions::default())
        .collect()?;
    Ok(strs(&counts, "status")?
        .into_iter()
        .zip(f64s(&counts, "n")?)
        .map(|(s, n)| (s.unwrap_or_default(), n.unwrap_or(0.0) as usize))
        .collect())
}

fn failed_cases(cases: &DataFrame) -> Result<Option<Vec<String>>, ReportError> {
    let status = strs(cases, "status")?;
    let names = strs(cases, "case_name")?;
    let errors = strs(cases, "error")?;
    let ids = strs(cases, "case_id")?;
    let list: Vec<String> = (0..cases.height())
        .filter(|&i| status[i].as_deref() != Some("ok"))
        .map(|i| {
            format!(
                "`{}` {} ({}): {}",
                ids[i].clone().unwrap_or_default(),
                names[i].clone().unwrap_or_default(),
                status[i].clone().unwrap_or_default(),
                errors[i].clone().unwrap_or_else(|| "no result file".into())
            )
        })
        .collect();
    Ok((!list.is_empty()).then_some(list))
}
