//! The closing list of the report's files, and the reduced tables written
//! beside it as CSV.

use crate::reduce::Tables;
use crate::report::doc::{Block, Draft};
use crate::report::error::ReportError;
use crate::table::write_csv;
use polars::prelude::*;
use std::path::{Path, PathBuf};

/// The list of the report's files.
pub fn section(doc: &mut Draft, tables: &Tables) {
    doc.push(Block::Heading(2, "Files".into()));
    let mut items: Vec<String> = vec![
        "`maxima.csv`: one row per case and quantity: the maximum over the monitored zone, where and when, the nominal twin's maximum and `increase_pct`.".into(),
        "`distribution.csv`: per void, sleeper offset −3..3, rail and quantity, the largest value over time and the nominal twin's.".into(),
        "`trends.csv`: trend laws of `increase_pct` against `speed_kmh` with r².".into(),
        "`compliance.csv`, `limit-checks.csv`: the pass/fail tables above.".into(),
        "`rail_maxima.csv`: one row per case, quantity and rail (high/low on a curve, left/right on tangent track): the maximum on that rail over the monitored zone, the nominal twin's on the same rail and `increase_pct`.".into(),
        "`cases.csv`: every case with its inputs (`case_json`), status and error.".into(),
        "`receptance.csv`: the receptance curves.".into(),
    ];
    if tables.traces.height() > 0 {
        items.push("`traces.csv`, `trace_stats.csv`: the time histories the study asks for (one row per sample and rail: `case_name, case_id, trace, wheelset, rail, time_s, position_m, value, in_zone`; the reduced tables' `traces` adds the case columns) and their max, min, mean, RMS and standard deviation over the monitored zone, with the differences against the first case.".into());
    }
    doc.push(Block::List(items));
}

/// Writes the reduced tables as `NAME.csv` into `out` (the traces without
/// their case columns, which are in `cases.csv`).
pub fn write_tables(out: &Path, tables: &Tables) -> Result<Vec<PathBuf>, ReportError> {
    let mut files = Vec::new();
    let mut written = vec![
        ("maxima", &tables.maxima),
        ("distribution", &tables.distribution),
        ("trends", &tables.trends),
        ("cases", &tables.cases),
        ("rail_maxima", &tables.rail_maxima),
    ];
    let trace_samples;
    if tables.traces.height() > 0 {
        trace_samples = tables
            .traces
            .clone()
            .lazy()
            .select(
                std::iter::once("case_name")
                    .chain(crate::schema::TRACE_COLUMNS)
                    .map(col)
                    .collect::<Vec<_>>(),
            )
            .collect()?;
        written.extend([
            ("traces", &trace_samples),
            ("trace_stats", &tables.trace_stats),
        ]);
    }
    for (name, df) in written {
        let p = out.join(format!("{name}.csv"));
        write_csv(&p, &mut df.clone())?;
        files.push(p);
    }
    Ok(files)
}
