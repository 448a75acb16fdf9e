//! Stage 3: per-case results to tidy tables, with polars' lazy API.
//!
//! Inputs: the case list and the per-case result rows of
//! [`crate::pipeline::results`] (any number of shards). Outputs
//! ([`Tables`], written as Parquet and CSV):
//!
//! - `cases`: the case list with each case's `status` (`ok`, `error`,
//!   `missing`), `error` and `wall_time_s`.
//! - `maxima`: one row per finished case and quantity: the maximum over the
//!   monitored zone (`max_value`, in `unit`), where and when it occurs
//!   (`sleeper` or `wheel`/`wheelset`, `rail`, `time_s`, `position_m`), the
//!   nominal twin's maximum (`nominal_max_value`) and
//!   `increase_pct = 100·(max_value / nominal_max_value − 1)` (seed
//!   section 7.2: the maximum on voided track over the maximum on nominal
//!   track, each over the monitored zone; the maximum on voided track may
//!   lie at another sleeper than on nominal track, usually i + 1).
//! - `distribution`: the force distribution around each void (seed Fig. 9):
//!   for every voided sleeper i of a voided case and `offset` −3..=3, the
//!   per-sleeper maximum over time of pad force, ballast force and rail foot
//!   stress at sleeper i + offset and each rail, with the nominal twin's
//!   value at the same sleeper and rail and the increase.
//! - `trends`: per layout (and `all` layouts together, as seed Fig. 10
//!   pools them) and quantity, the least-squares trend of `increase_pct`
//!   against `speed_kmh` for two laws, with r²:
//!   `linear`: increase_pct = a_pct + b_per_kmh·speed_kmh;
//!   `exponential`: increase_pct = a_pct·exp(b_per_kmh·speed_kmh), fitted as
//!   a straight line to ln(increase_pct) (cases with increase_pct > 0), r²
//!   of that straight line (as spreadsheet trend lines report it).
//!   `seed_law` marks the law the seed describes (section 7.2.1-7.2.2: the
//!   wheel-rail force increase rises "exponentially" with speed, r² 0.927;
//!   pad and ballast force increases "linearly", r² 0.97 and 0.964). A fit
//!   needs 3 or more cases over 2 or more speeds; otherwise its coefficients
//!   are null.
//! - `rail_maxima`: one row per finished case, quantity and rail (`high`/`low`
//!   on a curve, `left`/`right` on tangent track): the largest value on that
//!   rail over the monitored zone, the nominal twin's on the same rail and
//!   `increase_pct` (seed section 7.3, Figs. 13-16: high and low rail). The
//!   quantities of sleeper ends and rail seats are the largest of the
//!   per-sleeper maxima (every time step); those of wheels (Q, Y, Y/Q) are
//!   the largest history sample of the wheels on that rail while in the zone
//!   (every `outputs.interval`; exact when it equals `dt`).
//! - `traces`: the time histories a study asks for (`traces:` of a study,
//!   e.g. the lateral force of wheelset 0), one row per sample and rail, with
//!   the case columns; `trace_stats`: per case, trace and rail, max, min,
//!   mean, RMS and standard deviation over the monitored zone, and the
//!   differences of max and RMS against the study's first case (seed Fig. 5:
//!   the flexible track against the moving track).
//!
//! Full (3D) cases add the lateral quantities ([`Measure::LATERAL`]) to
//! `maxima`, `rail_maxima` and `distribution`; every table carries the
//! case's `radius_m` (null on tangent track), `cant_mm` and
//! `cant_deficiency_mm` (the solver's D = G·v²/(g·R) − E, 0 on tangent track).
//!
//! All joins and group-bys are lazy polars queries; rows are never looped
//! over by hand. (The polars `log` feature is not built, so ln and exp are
//! applied as column functions.) Outputs are sorted, so they do not depend
//! on the thread count.

/// The engineering limits moved to [`crate::verdict::limits`]; this path
/// stays for one release, for the redesign's parallel branches.
pub use crate::verdict::limits;

use crate::table::{TableError, read_parquet, write_csv, write_parquet};
use polars::prelude::*;

use std::path::Path;

/// A reduction that could not be done.
#[derive(Debug, thiserror::Error)]
pub enum ReduceError {
    /// polars refused the query.
    #[error("reducing {what}: {message}")]
    Polars {
        /// Which table.
        what: &'static str,
        /// polars' message.
        message: String,
    },
    /// A table file.
    #[error(transparent)]
    Table(#[from] TableError),
}

fn perr(what: &'static str) -> impl Fn(PolarsError) -> ReduceError {
    move |e| ReduceError::Polars {
        what,
        message: e.to_string(),
    }
}

pub use crate::quantity::Quantity as Measure;
pub use crate::schema::NOMINAL_LAYOUT;
pub use crate::seed::Law;

/// The tables of a reduction.
#[derive(Clone, Debug)]
pub struct Tables {
    /// The case list with status.
    pub cases: DataFrame,
    /// One row per finished case and quantity.
    pub maxima: DataFrame,
    /// Around each void, per sleeper offset, rail and quantity.
    pub distribution: DataFrame,
    /// Trend fits.
    pub trends: DataFrame,
    /// One row per finished case, quantity and rail.
    pub rail_maxima: DataFrame,
    /// The time histories a study asks for (`traces:`), one row per sample.
    pub traces: DataFrame,
    /// Per case, trace and rail: statistics over the monitored zone.
    pub trace_stats: DataFrame,
}

/// The table names, in the order they are written.
pub const TABLES: [&str; 7] = [
    "cases",
    "maxima",
    "distribution",
    "trends",
    "rail_maxima",
    "traces",
    "trace_stats",
];

/// The case-describing columns carried into the reduced tables.
const CASE_COLUMNS: [&str; 16] = [
    "case_index",
    "case_id",
    "case_name",
    "layout_name",
    "voided",
    "nominal_case_id",
    "vehicle",
    "track",
    "speed_kmh",
    "speed_mph",
    "ballast_stiffness_kn_per_mm",
    "gap_mm",
    "radius_m",
    "cant_mm",
    "cant_deficiency_mm",
    "program",
];

/// The columns of the raw traces read from the per-case histories
/// ([`crate::pipeline::results`]): `case_id, trace, wheelset, rail, time_s,
/// position_m, value, in_zone`.
pub const TRACE_COLUMNS: [&str; 8] = [
    "case_id",
    "trace",
    "wheelset",
    "rail",
    "time_s",
    "position_m",
    "value",
    "in_zone",
];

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

fn cols(names: &[&str]) -> Vec<Expr> {
    names.iter().map(|n| col(*n)).collect()
}

fn increase(value: &str, nominal: &str) -> Expr {
    ((col(value) / col(nominal) - lit(1.0)) * lit(100.0)).alias("increase_pct")
}

/// A column function: `f` applied to each (non-null) f64 value.
fn apply_f64(e: Expr, f: fn(f64) -> f64) -> Expr {
    e.map(
        move |c: Column| {
            let ca = c.as_materialized_series().f64()?.apply_values(f);
            Ok(ca.into_series().into_column())
        },
        |_, field| Ok(Field::new(field.name().clone(), DataType::Float64)),
    )
}

/// Reduces the results (rows of [`crate::pipeline::results`]) of the cases
/// of `case_list`, without traces.
pub fn reduce(case_list: &DataFrame, results: &DataFrame) -> Result<Tables, ReduceError> {
    reduce_with_traces(case_list, results, &empty_traces())
}

/// Reduces the results and the raw traces (columns [`TRACE_COLUMNS`]) of the
/// cases of `case_list`.
pub fn reduce_with_traces(
    case_list: &DataFrame,
    results: &DataFrame,
    raw_traces: &DataFrame,
) -> Result<Tables, ReduceError> {
    let list = case_list.clone().lazy();
    let res = results.clone().lazy();
    let index = list.clone().select([col("case_id"), col("case_index")]);

    // The case list with each case's outcome.
    let outcome = res.clone().group_by([col("case_id")]).agg([
        col("status").first(),
        col("error").first(),
        col("wall_time_s").first(),
    ]);
    let cases = list
        .clone()
        .join(
            outcome,
            [col("case_id")],
            [col("case_id")],
            JoinArgs::new(JoinType::Left),
        )
        .with_column(col("status").fill_null(lit("missing")))
        .sort(["case_index"], SortMultipleOptions::default())
        .collect()
        .map_err(perr("cases"))?;

    let ok = res.filter(col("status").eq(lit("ok"))).join(
        index,
        [col("case_id")],
        [col("case_id")],
        JoinArgs::new(JoinType::Inner),
    );

    // Maxima over the zone, against the nominal twin.
    let zone = ok.clone().filter(col("scope").eq(lit("zone")));
    let nominal = zone.clone().select([
        col("case_id").alias("nominal_case_id"),
        col("quantity"),
        col("max_value").alias("nominal_max_value"),
    ]);
    let mut maxima_cols = cols(&CASE_COLUMNS);
    maxima_cols.extend(cols(&[
        "quantity",
        "unit",
        "max_value",
        "sleeper",
        "wheel",
        "wheelset",
        "rail",
        "time_s",
        "position_m",
        "nominal_max_value",
        "increase_pct",
    ]));
    let maxima = zone
        .join(
            nominal,
            [col("nominal_case_id"), col("quantity")],
            [col("nominal_case_id"), col("quantity")],
            JoinArgs::new(JoinType::Left),
        )
        .with_column(increase("max_value", "nominal_max_value"))
        .select(maxima_cols)
        .sort(["case_index", "quantity"], SortMultipleOptions::default())
        .collect()
        .map_err(perr("maxima"))?;

    // Around each void: sleepers i-3..=i+3 (seed Fig. 9).
    let sleepers = ok
        .clone()
        .filter(col("scope").eq(lit("sleeper")))
        .with_column(col("sleeper").cast(DataType::Int64));
    let voids = sleepers
        .clone()
        .filter(col("voided").and(col("sleeper_gap_mm").gt(lit(0.0))))
        .group_by([col("case_id"), col("sleeper").alias("void_sleeper")])
        .agg([col("sleeper_gap_mm").max().alias("void_gap_mm")]);
    let offsets = df!(
        "offset" => (-3i64..=3).collect::<Vec<_>>(),
        "cross" => vec![1i32; 7],
    )
    .map_err(perr("distribution"))?;
    let nominal_sleepers = sleepers.clone().select([
        col("case_id").alias("nominal_case_id"),
        col("sleeper"),
        col("rail"),
        col("quantity"),
        col("max_value").alias("nominal_max_value"),
    ]);
    let mut dist_cols = cols(&CASE_COLUMNS);
    dist_cols.extend(cols(&[
        "void_sleeper",
        "void_gap_mm",
        "offset",
        "sleeper",
        "rail",
        "quantity",
        "unit",
        "max_value",
        "nominal_max_value",
        "increase_pct",
    ]));
    let distribution = voids
        .with_column(lit(1i32).alias("cross"))
        .join(
            offsets.lazy(),
            [col("cross")],
            [col("cross")],
            JoinArgs::new(JoinType::Inner),
        )
        .with_column((col("void_sleeper") + col("offset")).alias("sleeper"))
        .join(
            sleepers,
            [col("case_id"), col("sleeper")],
            [col("case_id"), col("sleeper")],
            JoinArgs::new(JoinType::Inner),
        )
        .join(
            nominal_sleepers,
            [
                col("nominal_case_id"),
                col("sleeper"),
                col("rail"),
                col("quantity"),
            ],
            [
                col("nominal_case_id"),
                col("sleeper"),
                col("rail"),
                col("quantity"),
            ],
            JoinArgs::new(JoinType::Left),
        )
        .with_column(increase("max_value", "nominal_max_value"))
        .select(dist_cols)
        .sort(
            ["case_index", "void_sleeper", "quantity", "offset", "rail"],
            SortMultipleOptions::default(),
        )
        .collect()
        .map_err(perr("distribution"))?;

    // Per rail: the largest value on each rail over the monitored zone,
    // against the twin's on the same rail (high/low on curves).
    let rail_rows = ok.clone().filter(col("scope").eq(lit("rail")));
    let nominal_rails = rail_rows.clone().select([
        col("case_id").alias("nominal_case_id"),
        col("quantity"),
        col("rail"),
        col("max_value").alias("nominal_max_value"),
    ]);
    let mut rail_cols = cols(&CASE_COLUMNS);
    rail_cols.extend(cols(&[
        "quantity",
        "rail",
        "unit",
        "max_value",
        "sleeper",
        "wheel",
        "wheelset",
        "time_s",
        "position_m",
        "nominal_max_value",
        "increase_pct",
    ]));
    let rail_maxima = rail_rows
        .join(
            nominal_rails,
            [col("nominal_case_id"), col("quantity"), col("rail")],
            [col("nominal_case_id"), col("quantity"), col("rail")],
            JoinArgs::new(JoinType::Left),
        )
        .with_column(increase("max_value", "nominal_max_value"))
        .select(rail_cols)
        .sort(
            ["case_index", "quantity", "rail"],
            SortMultipleOptions::default(),
        )
        .collect()
        .map_err(perr("rail maxima"))?;

    let trends = trends(&maxima)?;
    let (traces, trace_stats) = traces(&cases, raw_traces)?;
    Ok(Tables {
        cases,
        maxima,
        distribution,
        trends,
        rail_maxima,
        traces,
        trace_stats,
    })
}

/// The traces with their case columns, and their statistics over the
/// monitored zone per case, trace and rail: `samples, max_value, min_value,
/// mean_value, rms_value = sqrt(mean(v²)), std_value = sqrt(mean(v²) −
/// mean(v)²)`, and against the study's first case with the same trace and
/// rail (`reference_case_id`): `max_diff_pct = 100·(max_value /
/// reference_max_value − 1)` and `rms_diff_pct` likewise.
fn traces(cases: &DataFrame, raw: &DataFrame) -> Result<(DataFrame, DataFrame), ReduceError> {
    // The case columns the case list has (all of them, but in hand-made lists).
    let names = cases.get_column_names();
    let present: Vec<&str> = CASE_COLUMNS
        .iter()
        .copied()
        .filter(|c| names.iter().any(|n| n.as_str() == *c))
        .collect();
    let case_cols = cases.clone().lazy().select(cols(&present));
    let mut trace_cols = cols(&present);
    trace_cols.extend(cols(&TRACE_COLUMNS[1..]));
    let traces = raw
        .clone()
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
        .map_err(perr("traces"))?;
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
    .filter(|c| present.contains(c) || ["trace", "rail"].contains(c))
    .collect();
    let stats = traces
        .clone()
        .lazy()
        .filter(col("in_zone"))
        .group_by(cols(&group))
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
        .map_err(perr("trace statistics"))?;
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
    let trace_stats = stats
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
        .map_err(perr("trace statistics"))?;
    Ok((traces, trace_stats))
}

/// Least-squares fits of increase_pct against speed_kmh (see the module docs).
fn trends(maxima: &DataFrame) -> Result<DataFrame, ReduceError> {
    let voided = maxima
        .clone()
        .lazy()
        .filter(col("voided").and(col("increase_pct").is_not_null()))
        .select([
            col("layout_name"),
            col("quantity"),
            col("speed_kmh").alias("x"),
            col("increase_pct").alias("y"),
        ]);
    let pooled = concat(
        [
            voided.clone(),
            voided.with_column(lit("all").alias("layout_name")),
        ],
        UnionArgs::default(),
    )
    .map_err(perr("trends"))?;
    let fit = |data: LazyFrame, law: Law| -> LazyFrame {
        let data = match law {
            Law::Linear => data,
            Law::Exponential => data
                .filter(col("y").gt(lit(0.0)))
                .with_column(apply_f64(col("y"), f64::ln).alias("y")),
        };
        let n = col("n").cast(DataType::Float64);
        let sxx = col("sum_xx") - col("sum_x") * col("sum_x") / n.clone();
        let sxy = col("sum_xy") - col("sum_x") * col("sum_y") / n.clone();
        let syy = col("sum_yy") - col("sum_y") * col("sum_y") / n.clone();
        let valid = col("n")
            .gt_eq(lit(3))
            .and(col("speed_max_kmh").gt(col("speed_min_kmh")));
        let slope = when(valid.clone())
            .then(sxy.clone() / sxx.clone())
            .otherwise(lit(NULL).cast(DataType::Float64));
        let r2 = when(valid.clone().and(syy.clone().gt(lit(0.0))))
            .then(sxy.clone() * sxy / (sxx * syy))
            .otherwise(lit(NULL).cast(DataType::Float64));
        let fitted = data
            .group_by([col("layout_name"), col("quantity")])
            .agg([
                len().alias("n"),
                col("x").min().alias("speed_min_kmh"),
                col("x").max().alias("speed_max_kmh"),
                col("x").sum().alias("sum_x"),
                col("y").sum().alias("sum_y"),
                (col("x") * col("x")).sum().alias("sum_xx"),
                (col("x") * col("y")).sum().alias("sum_xy"),
                (col("y") * col("y")).sum().alias("sum_yy"),
            ])
            .with_column(slope.alias("b_per_kmh"))
            .with_columns([
                ((col("sum_y") - col("b_per_kmh") * col("sum_x")) / n).alias("a_pct"),
                r2.alias("r2"),
                lit(law.key()).alias("law"),
            ]);
        match law {
            Law::Linear => fitted,
            Law::Exponential => {
                fitted.with_column(apply_f64(col("a_pct"), f64::exp).alias("a_pct"))
            }
        }
    };
    let seed = Measure::SIMULATED
        .iter()
        .filter_map(|m| crate::seed::trend_law(*m).map(|l| (m.key(), l.key())))
        .fold(lit(false), |acc, (q, l)| {
            acc.or(col("quantity").eq(lit(q)).and(col("law").eq(lit(l))))
        });
    concat(
        [
            fit(pooled.clone(), Law::Linear),
            fit(pooled, Law::Exponential),
        ],
        UnionArgs::default(),
    )
    .map_err(perr("trends"))?
    .with_column(seed.alias("seed_law"))
    .select(cols(&[
        "layout_name",
        "quantity",
        "law",
        "n",
        "speed_min_kmh",
        "speed_max_kmh",
        "a_pct",
        "b_per_kmh",
        "r2",
        "seed_law",
    ]))
    .sort(
        ["layout_name", "quantity", "law"],
        SortMultipleOptions::default(),
    )
    .collect()
    .map_err(perr("trends"))
}

impl Tables {
    fn named(&mut self) -> [(&'static str, &mut DataFrame); 7] {
        [
            ("cases", &mut self.cases),
            ("maxima", &mut self.maxima),
            ("distribution", &mut self.distribution),
            ("trends", &mut self.trends),
            ("rail_maxima", &mut self.rail_maxima),
            ("traces", &mut self.traces),
            ("trace_stats", &mut self.trace_stats),
        ]
    }

    /// The row count of each table, in the order of [`TABLES`].
    pub fn heights(&self) -> [usize; 7] {
        [
            self.cases.height(),
            self.maxima.height(),
            self.distribution.height(),
            self.trends.height(),
            self.rail_maxima.height(),
            self.traces.height(),
            self.trace_stats.height(),
        ]
    }

    /// Writes each table as `NAME.parquet` and `NAME.csv` into `dir`.
    pub fn write(&mut self, dir: &Path) -> Result<(), ReduceError> {
        for (name, df) in self.named() {
            write_parquet(&dir.join(format!("{name}.parquet")), df)?;
            write_csv(&dir.join(format!("{name}.csv")), df)?;
        }
        Ok(())
    }

    /// Reads the tables written by [`Tables::write`]. Tables folders written
    /// before `rail_maxima`, `traces` and `trace_stats` existed read them as
    /// empty.
    pub fn read(dir: &Path) -> Result<Tables, ReduceError> {
        let r = |name: &str| read_parquet(&dir.join(format!("{name}.parquet")));
        let opt = |name: &str| -> Result<DataFrame, ReduceError> {
            let p = dir.join(format!("{name}.parquet"));
            if p.is_file() {
                Ok(read_parquet(&p)?)
            } else {
                Ok(DataFrame::empty())
            }
        };
        Ok(Tables {
            cases: r("cases")?,
            maxima: r("maxima")?,
            distribution: r("distribution")?,
            trends: r("trends")?,
            rail_maxima: opt("rail_maxima")?,
            traces: opt("traces")?,
            trace_stats: opt("trace_stats")?,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A case list and result rows for `cases` (id, layout, voided, twin,
    /// speed km/h) with zone maxima from `value(case, quantity)` and
    /// per-sleeper rows at sleepers 20..=30 from `sleeper_value`.
    fn synthetic(
        cases: &[(&str, &str, bool, Option<&str>, f64)],
        zone: impl Fn(usize, Measure) -> f64,
        at_sleeper: impl Fn(usize, u32) -> f64,
        void_at: u32,
    ) -> (DataFrame, DataFrame) {
        let list = df!(
            "case_index" => (0..cases.len() as u32).collect::<Vec<_>>(),
            "case_id" => cases.iter().map(|c| c.0).collect::<Vec<_>>(),
            "case_name" => cases.iter().map(|c| format!("{} {}", c.1, c.4)).collect::<Vec<_>>(),
            "layout_name" => cases.iter().map(|c| c.1).collect::<Vec<_>>(),
            "voided" => cases.iter().map(|c| c.2).collect::<Vec<_>>(),
            "nominal_case_id" => cases.iter().map(|c| c.3).collect::<Vec<_>>(),
            "speed_kmh" => cases.iter().map(|c| c.4).collect::<Vec<_>>(),
        )
        .unwrap();
        let mut cols: Rows = Default::default();
        for (i, c) in cases.iter().enumerate() {
            for m in Measure::SIMULATED {
                cols.push(c, "zone", m, zone(i, m), None, 0.0);
            }
            for s in 20..=30u32 {
                for m in [
                    Measure::PadForce,
                    Measure::BallastForce,
                    Measure::RailFootStress,
                ] {
                    let gap = if c.2 && s == void_at { 7.0 } else { 0.0 };
                    cols.push(c, "sleeper", m, at_sleeper(i, s), Some(s), gap);
                }
            }
        }
        let results = cols.frame();
        (list.select(["case_index", "case_id"]).unwrap(), results)
    }

    #[derive(Default)]
    struct Rows {
        id: Vec<String>,
        layout: Vec<String>,
        voided: Vec<bool>,
        twin: Vec<Option<String>>,
        kmh: Vec<f64>,
        scope: Vec<String>,
        q: Vec<String>,
        v: Vec<f64>,
        sleeper: Vec<Option<u32>>,
        gap: Vec<f64>,
        rail: Vec<String>,
    }

    impl Rows {
        fn push(
            &mut self,
            c: &(&str, &str, bool, Option<&str>, f64),
            scope: &str,
            m: Measure,
            v: f64,
            sleeper: Option<u32>,
            gap: f64,
        ) {
            self.id.push(c.0.into());
            self.layout.push(c.1.into());
            self.voided.push(c.2);
            self.twin.push(c.3.map(String::from));
            self.kmh.push(c.4);
            self.scope.push(scope.into());
            self.q.push(m.key().into());
            self.v.push(v);
            self.sleeper.push(sleeper);
            self.gap.push(gap);
            self.rail.push("left".into());
        }

        fn frame(&self) -> DataFrame {
            let n = self.id.len();
            df!(
                "case_id" => self.id.clone(),
                "case_name" => self.id.clone(),
                "layout_name" => self.layout.clone(),
                "voided" => self.voided.clone(),
                "nominal_case_id" => self.twin.clone(),
                "vehicle" => vec!["class91"; n],
                "track" => vec!["t"; n],
                "speed_kmh" => self.kmh.clone(),
                "speed_mph" => self.kmh.iter().map(|k| k / 1.609344).collect::<Vec<_>>(),
                "ballast_stiffness_kn_per_mm" => vec![60.0; n],
                "gap_mm" => self.voided.iter().map(|v| if *v { 7.0 } else { 0.0 }).collect::<Vec<_>>(),
                "radius_m" => vec![None::<f64>; n],
                "cant_mm" => vec![0.0; n],
                "cant_deficiency_mm" => vec![0.0; n],
                "program" => vec!["voidtrack test"; n],
                "status" => vec!["ok"; n],
                "error" => vec![None::<String>; n],
                "wall_time_s" => vec![1.0; n],
                "scope" => self.scope.clone(),
                "quantity" => self.q.clone(),
                "unit" => self.q.iter().map(|q| Measure::from_key(q).unwrap().unit()).collect::<Vec<_>>(),
                "max_value" => self.v.clone(),
                "sleeper" => self.sleeper.clone(),
                "wheel" => vec![None::<u32>; n],
                "wheelset" => vec![None::<u32>; n],
                "rail" => self.rail.clone(),
                "time_s" => vec![None::<f64>; n],
                "position_m" => vec![None::<f64>; n],
                "sleeper_gap_mm" => self.gap.clone(),
            )
            .unwrap()
        }
    }

    fn col_f64(df: &DataFrame, name: &str) -> Vec<Option<f64>> {
        df.column(name)
            .unwrap()
            .cast(&DataType::Float64)
            .unwrap()
            .f64()
            .unwrap()
            .iter()
            .collect()
    }

    #[test]
    fn increases_are_against_the_nominal_twin_of_each_case() {
        let cases = [
            ("n1", "nominal", false, None, 100.0),
            ("v1", "one", true, Some("n1"), 100.0),
            ("n2", "nominal", false, None, 150.0),
            ("v2", "one", true, Some("n2"), 150.0),
        ];
        // Nominal maxima 100 + speed; voided 1.2x and 1.5x their twins.
        let zone = |i: usize, _m: Measure| match i {
            0 => 200.0,
            1 => 240.0,
            2 => 250.0,
            _ => 375.0,
        };
        let (list, res) = synthetic(&cases, zone, |_, _| 50.0, 25);
        let t = reduce(&list, &res).unwrap();
        assert_eq!(t.maxima.height(), 16, "one row per case and quantity");
        let inc = col_f64(&t.maxima, "increase_pct");
        let nominal = col_f64(&t.maxima, "nominal_max_value");
        for r in 0..4 {
            assert_eq!(inc[r], None, "nominal rows have no increase");
        }
        for r in 4..8 {
            assert!((inc[r].unwrap() - 20.0).abs() < 1e-9);
            assert_eq!(nominal[r], Some(200.0));
        }
        for r in 12..16 {
            assert!((inc[r].unwrap() - 50.0).abs() < 1e-9, "{:?}", inc[r]);
        }
        let status: Vec<Option<&str>> = t
            .cases
            .column("status")
            .unwrap()
            .str()
            .unwrap()
            .iter()
            .collect();
        assert_eq!(status, [Some("ok"); 4]);
    }

    #[test]
    fn missing_cases_are_listed() {
        let cases = [
            ("n1", "nominal", false, None, 100.0),
            ("v1", "one", true, Some("n1"), 100.0),
        ];
        let (list, res) = synthetic(&cases, |_, _| 1.0, |_, _| 1.0, 25);
        let only_nominal = res
            .lazy()
            .filter(col("case_id").eq(lit("n1")))
            .collect()
            .unwrap();
        let t = reduce(&list, &only_nominal).unwrap();
        let status: Vec<Option<&str>> = t
            .cases
            .column("status")
            .unwrap()
            .str()
            .unwrap()
            .iter()
            .collect();
        assert_eq!(status, [Some("ok"), Some("missing")]);
    }

    #[test]
    fn distribution_takes_seven_sleepers_around_each_void() {
        let cases = [
            ("n1", "nominal", false, None, 100.0),
            ("v1", "one", true, Some("n1"), 100.0),
        ];
        // Nominal 50 everywhere; voided: 0 at the void 25, 80 at 26, 65 at 24, 50 elsewhere.
        let at = |i: usize, s: u32| match (i, s) {
            (0, _) => 50.0,
            (_, 25) => 0.0,
            (_, 26) => 80.0,
            (_, 24) => 65.0,
            _ => 50.0,
        };
        let (list, res) = synthetic(&cases, |_, _| 1.0, at, 25);
        let t = reduce(&list, &res).unwrap();
        let d = t
            .distribution
            .lazy()
            .filter(col("quantity").eq(lit("ballast_force")))
            .collect()
            .unwrap();
        assert_eq!(d.height(), 7, "offsets -3..=3, one rail");
        let off = col_f64(&d, "offset");
        let inc = col_f64(&d, "increase_pct");
        let sl = col_f64(&d, "sleeper");
        assert_eq!(off, (-3..=3).map(|k| Some(k as f64)).collect::<Vec<_>>());
        assert_eq!(sl, (22..=28).map(|k| Some(k as f64)).collect::<Vec<_>>());
        let want = [0.0, 0.0, 30.0, -100.0, 60.0, 0.0, 0.0];
        for (g, w) in inc.iter().zip(want) {
            assert!((g.unwrap() - w).abs() < 1e-9, "{inc:?}");
        }
    }

    #[test]
    fn trends_recover_exact_linear_and_exponential_laws() {
        // Six speeds; the wheel-rail increase is 5·exp(0.01·v) and the pad
        // increase 2 + 0.3·v exactly; twins at 100.
        let speeds = [100.0, 120.0, 140.0, 160.0, 180.0, 200.0];
        let ids: Vec<(String, String)> = speeds
            .iter()
            .enumerate()
            .map(|(i, _)| (format!("n{i}"), format!("v{i}")))
            .collect();
        let cases: Vec<(&str, &str, bool, Option<&str>, f64)> = ids
            .iter()
            .zip(speeds)
            .flat_map(|((n, v), s)| {
                [
                    (n.as_str(), "nominal", false, None, s),
                    (v.as_str(), "one", true, Some(n.as_str()), s),
                ]
            })
            .collect();
        let zone = |i: usize, m: Measure| {
            if i % 2 == 0 {
                return 100.0;
            }
            let v = speeds[i / 2];
            let inc = match m {
                Measure::WheelRailForce => 5.0 * (0.01 * v).exp(),
                _ => 2.0 + 0.3 * v,
            };
            100.0 * (1.0 + inc / 100.0)
        };
        let (list, res) = synthetic(&cases, zone, |_, _| 1.0, 25);
        let t = reduce(&list, &res).unwrap();
        let pick = |layout: &str, q: &str, law: &str| {
            let r = t
                .trends
                .clone()
                .lazy()
                .filter(
                    col("layout_name")
                        .eq(lit(layout))
                        .and(col("quantity").eq(lit(q)))
                        .and(col("law").eq(lit(law))),
                )
                .collect()
                .unwrap();
            assert_eq!(r.height(), 1);
            (
                col_f64(&r, "a_pct")[0].unwrap(),
                col_f64(&r, "b_per_kmh")[0].unwrap(),
                col_f64(&r, "r2")[0].unwrap(),
                col_f64(&r, "n")[0].unwrap(),
                r.column("seed_law")
                    .unwrap()
                    .bool()
                    .unwrap()
                    .get(0)
                    .unwrap(),
            )
        };
        for layout in ["one", "all"] {
            let (a, b, r2, n, seed) = pick(layout, "wheel_rail_force", "exponential");
            assert!(
                (a - 5.0).abs() < 1e-9 && (b - 0.01).abs() < 1e-12 && (r2 - 1.0).abs() < 1e-9,
                "{a} {b} {r2}"
            );
            assert_eq!(n, 6.0);
            assert!(seed);
            let (a, b, r2, _, seed) = pick(layout, "pad_force", "linear");
            assert!((a - 2.0).abs() < 1e-9 && (b - 0.3).abs() < 1e-12 && (r2 - 1.0).abs() < 1e-9);
            assert!(seed);
            // The other law fits worse.
            let (_, _, r2, _, seed) = pick(layout, "pad_force", "exponential");
            assert!(r2 < 1.0 - 1e-4 && !seed);
        }
    }

    #[test]
    fn trends_need_three_cases_over_two_speeds() {
        let cases = [
            ("n1", "nominal", false, None, 100.0),
            ("v1", "one", true, Some("n1"), 100.0),
            ("v2", "two", true, Some("n1"), 100.0),
        ];
        let (list, res) = synthetic(
            &cases,
            |i, _| if i == 0 { 1.0 } else { 1.5 },
            |_, _| 1.0,
            25,
        );
        let t = reduce(&list, &res).unwrap();
        let b = col_f64(&t.trends, "b_per_kmh");
        assert!(b.iter().all(Option::is_none), "one speed: no slope");
    }

    #[test]
    fn rail_maxima_take_the_twin_on_the_same_rail() {
        let cases = [
            ("n1", "nominal", false, None, 200.0),
            ("v1", "one", true, Some("n1"), 200.0),
        ];
        let (list, res) = synthetic(&cases, |_, _| 1.0, |_, _| 1.0, 25);
        // Per-rail rows: nominal high 100, low 80; voided high 130, low 120.
        let mut rows: Rows = Default::default();
        for (i, c) in cases.iter().enumerate() {
            for (rail, v) in [("high", [100.0, 130.0]), ("low", [80.0, 120.0])] {
                rows.push(c, "rail", Measure::LateralBallastForce, v[i], Some(25), 0.0);
                *rows.rail.last_mut().unwrap() = rail.into();
            }
        }
        let all = concat([res.lazy(), rows.frame().lazy()], UnionArgs::default())
            .unwrap()
            .collect()
            .unwrap();
        let t = reduce(&list, &all).unwrap();
        let rm = &t.rail_maxima;
        assert_eq!(rm.height(), 4);
        let inc = col_f64(rm, "increase_pct");
        let rail: Vec<Option<&str>> = rm.column("rail").unwrap().str().unwrap().iter().collect();
        // Sorted by case, quantity, rail: n1 high, n1 low, v1 high, v1 low.
        assert_eq!(rail, [Some("high"), Some("low"), Some("high"), Some("low")]);
        assert_eq!(inc[0], None);
        assert!((inc[2].unwrap() - 30.0).abs() < 1e-9, "{inc:?}");
        assert!(
            (inc[3].unwrap() - 50.0).abs() < 1e-9,
            "against the low rail's 80"
        );
        // Rail rows are not zone maxima.
        assert_eq!(t.maxima.height(), 8);
    }

    #[test]
    fn trace_statistics_of_sines_are_exact() {
        // Case a: 1 + 2·sin over whole periods in the zone (and other values
        // outside it); case b: 1.5 times case a. RMS² = 1 + 2²/2, std = 2/√2.
        let list = df!(
            "case_index" => [0u32, 1],
            "case_id" => ["a", "b"],
            "case_name" => ["a", "b"],
        )
        .unwrap();
        let n = 400;
        let (mut id, mut x, mut v, mut z, mut t) = (vec![], vec![], vec![], vec![], vec![]);
        for (c, scale) in [("a", 1.0), ("b", 1.5)] {
            for k in 0..n + 20 {
                let xk = k as f64 / n as f64;
                let in_zone = k < n;
                id.push(c);
                x.push(xk);
                v.push(if in_zone {
                    scale * (1.0 + 2.0 * (2.0 * std::f64::consts::PI * 4.0 * xk).sin())
                } else {
                    99.0
                });
                z.push(in_zone);
                t.push(xk * 0.01);
            }
        }
        let m = id.len();
        let raw = df!(
            "case_id" => id,
            "trace" => vec!["y-wheelset-0"; m],
            "wheelset" => vec![0u32; m],
            "rail" => vec!["high"; m],
            "time_s" => t,
            "position_m" => x,
            "value" => v,
            "in_zone" => z,
        )
        .unwrap();
        let (samples, s) = traces(&list, &raw).unwrap();
        assert_eq!(samples.height(), m);
        assert_eq!(s.height(), 2);
        let rms = col_f64(&s, "rms_value");
        let sd = col_f64(&s, "std_value");
        let mx = col_f64(&s, "max_value");
        assert!((rms[0].unwrap() - 3f64.sqrt()).abs() < 1e-9, "{rms:?}");
        assert!((sd[0].unwrap() - 2f64.sqrt()).abs() < 1e-9, "{sd:?}");
        assert!((mx[0].unwrap() - 3.0).abs() < 1e-9, "{mx:?}");
        let d = col_f64(&s, "max_diff_pct");
        let dr = col_f64(&s, "rms_diff_pct");
        assert_eq!(d[0], Some(0.0));
        assert!((d[1].unwrap() - 50.0).abs() < 1e-9 && (dr[1].unwrap() - 50.0).abs() < 1e-9);
    }
}
