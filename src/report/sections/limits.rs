//! The engineering limits: each case's largest value against each limit
//! (value, utilisation, verdict), the limits with their sources, and the
//! check table written as `limit-checks.csv`.

use crate::quantity::trim_number;
use crate::report::columns::fmt_opt;
use crate::report::doc::{Block, Cell, Draft};
use crate::report::error::ReportError;
use crate::report::input::ReportInput;
use crate::table::{bools, f64s, strs};
use polars::prelude::*;
use std::collections::{BTreeMap, BTreeSet};

/// The limits section; returns the check table as `limit-checks.csv` has
/// it and the number of failed checks. `unfinished` cases (failed or
/// without a result) have no maxima: the count of checks says they are
/// not in it.
pub fn section(
    doc: &mut Draft,
    input: &ReportInput,
    maxima: &DataFrame,
    unfinished: usize,
) -> Result<(DataFrame, usize), ReportError> {
    let (blocks, checks, failures) = limits_section(input, maxima, unfinished)?;
    doc.extend(blocks);
    let checks = checks
        .lazy()
        .select(
            [
                "case_index",
                "case_id",
                "case_name",
                "layout_name",
                "voided",
                "speed_kmh",
                "speed_mph",
                "ballast_stiffness_kn_per_mm",
                "radius_m",
                "cant_deficiency_mm",
                "program",
                "quantity",
                "max_value",
                "unit",
                "limit_id",
                "limit_value",
                "limit_unit",
                "utilisation_pct",
                "pass",
                "limit_name",
            ]
            .map(col),
        )
        .collect()?;
    Ok((checks, failures))
}

fn limits_section(
    input: &ReportInput,
    maxima: &DataFrame,
    unfinished: usize,
) -> Result<(Vec<Block>, DataFrame, usize), ReportError> {
    let checks = input.criteria.limits.check(maxima)?;
    let ids = strs(&checks, "case_id")?;
    let names = strs(&checks, "case_name")?;
    let lid = strs(&checks, "limit_id")?;
    let v = f64s(&checks, "max_value")?;
    let util = f64s(&checks, "utilisation_pct")?;
    let pass = bools(&checks, "pass")?;
    let limits = &input.criteria.limits.limits;
    let checked: BTreeSet<String> = lid.iter().flatten().cloned().collect();
    let shown: Vec<_> = limits.iter().filter(|l| checked.contains(&l.id)).collect();
    let mut rows: Vec<Vec<Cell>> = Vec::new();
    let mut index: BTreeMap<String, usize> = BTreeMap::new();
    let mut failures = 0;
    for i in 0..checks.height() {
        let cid = ids[i].clone().unwrap_or_default();
        let r = *index.entry(cid).or_insert_with(|| {
            let mut row = vec![Cell::text(names[i].clone().unwrap_or_default())];
            row.extend(shown.iter().map(|_| Cell::text("–")));
            rows.push(row);
            rows.len() - 1
        });
        let Some(j) = shown.iter().position(|l| Some(&l.id) == lid[i].as_ref()) else {
            continue;
        };
        let ok = pass[i].unwrap_or(false);
        if !ok {
            failures += 1;
        }
        let unit = limits[limits
            .iter()
            .position(|l| l.id == shown[j].id)
            .expect("shown")]
        .quantity
        .unit();
        rows[r][j + 1] = Cell::verdict(
            format!(
                "{} {unit} ({}): {}",
                fmt_opt(v[i], 1),
                format_args!("{} %", fmt_opt(util[i], 0)),
                if ok { "pass" } else { "FAIL" }
            ),
            ok,
        );
    }
    let mut header = vec!["case".to_string()];
    header.extend(shown.iter().map(|l| {
        format!(
            "`{}`: {} ≤ {} {}",
            l.id,
            l.quantity.label(),
            trim_number(l.max),
            l.quantity.unit()
        )
    }));
    let mut blocks = vec![
        Block::Heading(
            2,
            format!("Engineering limits ({})", input.criteria.limits.title),
        ),
        Block::Para(if checks.height() == 0 {
            format!(
                "No limit of `{}` was checked: no case finished with a value of a limited quantity.",
                input.criteria.limits.origin
            )
        } else {
            format!(
                "Each case's largest value against each limit of `{}` (value, utilisation = value / limit, verdict). {} of {} checks fail{}.",
                input.criteria.limits.origin,
                failures,
                checks.height(),
                match unfinished {
                    0 => String::new(),
                    1 => " (of the finished cases: the case that did not finish is not checked)"
                        .into(),
                    n => format!(
                        " (of the finished cases: the {n} cases that did not finish are not checked)"
                    ),
                }
            )
        }),
        Block::Table { header, rows },
    ];
    blocks.push(Block::List(
        limits
            .iter()
            .map(|l| {
                format!(
                    "`{}`: {} ≤ {} {} ({}). Source: {}{}{}",
                    l.id,
                    l.name,
                    trim_number(l.max),
                    l.quantity.unit(),
                    l.quantity.per(),
                    l.source.trim(),
                    l.assumption
                        .as_ref()
                        .map(|a| format!(" Assumption: {}", a.trim()))
                        .unwrap_or_default(),
                    if checked.contains(&l.id) {
                        String::new()
                    } else {
                        " Not checked: the cases do not compute this quantity.".into()
                    }
                )
            })
            .collect(),
    ));
    Ok((blocks, checks, failures))
}
