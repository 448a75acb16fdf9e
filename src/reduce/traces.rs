//! The `traces` and `trace_stats` tables: the time histories a study asks
//! for and their statistics.
//!
//! `traces`: the histories of a study's `traces:` (e.g. the lateral force
//! of wheelset 0), one row per sample and rail, with the case columns.
//! `trace_stats`: per case, trace and rail, over the monitored zone,
//! `samples, max_value, min_value, mean_value, rms_value = sqrt(mean(v²)),
//! std_value = sqrt(mean(v²) − mean(v)²)`, and against the study's first
//! case with the same trace and rail (`reference_case_id`): `max_diff_pct =
//! 100·(max_value / reference_max_value − 1)` and `rms_diff_pct` likewise
//! (seed Fig. 5: the flexible track against the moving track).

use super::{ReduceError, apply_f64, cols, perr};
use crate::schema::{CASE_COLUMNS, TRACE_COLUMNS};
use polars::prelude::*;

/// An empty raw trace table (the schema of [`TRACE_COLUMNS`]).
pub fn empty_traces() -> DataFrame {
    df!(
        "case_id" => Vec::<String>::new(),
        "trace" => Vec::<String>::new(),
        "wheelset" => Vec::<u32>::new(),
        "rail" => Vec::<String>::new(),
        "time_s" => Vec::<f64>::new(),
        "position_m" => Vec::<f64>::new(),
        "value" => Vec::<f64>::new(),
        "in_zone" => Vec::<bool>::new(),
    )
    .expect("the trace schema builds")
}

/// The raw traces `raw` (columns [`TRACE_COLUMNS`]) with the case columns
/// of `cases` (those it has: all of them, but in hand-made lists).
pub(super) fn traces(cases: &DataFrame, raw: &DataFrame) -> Result<DataFrame, ReduceError> {
    let names = cases.get_column_names();
    let present: Vec<&str> = CASE_COLUMNS
        .iter()
        .copied()
        .filter(|c| names.iter().any(|n| n.as_str() == *c))
        .collect();
    let case_cols = cases.clone().lazy().select(cols(&present));
    let mut trace_cols = cols(&present);
    trace_cols.extend(cols(&TRACE_COLUMNS[1..]));
    raw.clone()
        .lazy()
        .join(
            case_cols,
            [col("case_id")],
            [col("case_id")],
            JoinArgs::new(JoinType::Inner),
        )
        .select(trace_cols)
        .sort(
            ["case_index", "trace", "rail", "time_s"],
            SortMultipleOptions::default(),
        )
        .collect()
        .map_err(perr("traces"))
}

/// The statistics of `traces` (the `traces` table) per case, trace and
/// rail over the monitored zone, against the study's first case.
pub(super) fn trace_stats(traces: &DataFrame) -> Result<DataFrame, ReduceError> {
    let names = traces.get_column_names();
    let group: Vec<&str> = [
        "case_index",
        "case_id",
        "case_name",
        "layout_name",
        "speed_kmh",
        "speed_mph",
        "radius_m",
        "cant_deficiency_mm",
        "trace",
        "rail",
    ]
    .into_iter()
    .filter(|c| names.iter().any(|n| n.as_str() == *c))
    .collect();
    let stats = zone_stats(traces, &group)?;
    let first = |c: &str| {
        col(c)
            .sort_by([col("case_index")], SortMultipleOptions::default())
            .first()
    };
    let reference = stats
        .clone()
        .lazy()
        .group_by([col("trace"), col("rail")])
        .agg([
            first("case_id").alias("reference_case_id"),
            first("max_value").alias("reference_max_value"),
            first("rms_value").alias("reference_rms_value"),
        ]);
    let mut stat_cols = cols(&group);
    stat_cols.extend(cols(&[
        "samples",
        "max_value",
        "min_value",
        "mean_value",
        "rms_value",
        "std_value",
        "reference_case_id",
        "reference_max_value",
        "reference_rms_value",
        "max_diff_pct",
        "rms_diff_pct",
    ]));
    stats
        .lazy()
        .join(
            reference,
            [col("trace"), col("rail")],
            [col("trace"), col("rail")],
            JoinArgs::new(JoinType::Left),
        )
        .with_columns([
            ((col("max_value") / col("reference_max_value") - lit(1.0)) * lit(100.0))
                .alias("max_diff_pct"),
            ((col("rms_value") / col("reference_rms_value") - lit(1.0)) * lit(100.0))
                .alias("rms_diff_pct"),
        ])
        .select(stat_cols)
        .sort(
            ["case_index", "trace", "rail"],
            SortMultipleOptions::default(),
        )
        .collect()
        .map_err(perr("trace statistics"))
}

/// The samples, max, min, mean, RMS and standard deviation of the in-zone
/// samples of `traces` per `group`.
fn zone_stats(traces: &DataFrame, group: &[&str]) -> Result<DataFrame, ReduceError> {
    traces
        .clone()
        .lazy()
        .filter(col("in_zone"))
        .group_by(cols(group))
        .agg([
            len().alias("samples"),
            col("value").max().alias("max_value"),
            col("value").min().alias("min_value"),
            col("value").mean().alias("mean_value"),
            (col("value") * col("value")).mean().alias("mean_square"),
        ])
        .with_columns([
            apply_f64(col("mean_square"), f64::sqrt).alias("rms_value"),
            apply_f64(
                col("mean_square") - col("mean_value") * col("mean_value"),
                |v| v.max(0.0).sqrt(),
            )
            .alias("std_value"),
        ])
        .sort(
            ["case_index", "trace", "rail"],
            SortMultipleOptions::default(),
        )
        .collect()
        .map_err(perr("trace statistics"))
}
