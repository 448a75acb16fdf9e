//! The `trends` table: least-squares trends of the increases against speed.
//!
//! Per layout (and `all` layouts together, as seed Fig. 10 pools them) and
//! quantity, the least-squares trend of `increase_pct` against `speed_kmh`
//! for two laws, with r²:
//! `linear`: increase_pct = a_pct + b_per_kmh·speed_kmh;
//! `exponential`: increase_pct = a_pct·exp(b_per_kmh·speed_kmh), fitted as a
//! straight line to ln(increase_pct) (cases with increase_pct > 0), r² of
//! that straight line (as spreadsheet trend lines report it).
//! `seed_law` marks the law the seed describes (section 7.2.1-7.2.2: the
//! wheel-rail force increase rises "exponentially" with speed, r² 0.927; pad
//! and ballast force increases "linearly", r² 0.97 and 0.964). A fit needs 3
//! or more cases over 2 or more speeds; otherwise its coefficients are null.

use super::{ReduceError, apply_f64, cols, perr};
use crate::quantity::Quantity;
use crate::seed::{Law, trend_law};
use polars::prelude::*;

/// Least-squares fits of increase_pct against speed_kmh of the voided cases
/// of `maxima` (see the module docs).
pub(super) fn trends(maxima: &DataFrame) -> Result<DataFrame, ReduceError> {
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
    concat(
        [
            fit(pooled.clone(), Law::Linear),
            fit(pooled, Law::Exponential),
        ],
        UnionArgs::default(),
    )
    .map_err(perr("trends"))?
    .with_column(seed_law().alias("seed_law"))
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

/// The fit of `law` to the points `x`, `y` of `data` per layout and
/// quantity.
fn fit(data: LazyFrame, law: Law) -> LazyFrame {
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
        Law::Exponential => fitted.with_column(apply_f64(col("a_pct"), f64::exp).alias("a_pct")),
    }
}

/// True on the rows of the law the seed describes for their quantity
/// ([`crate::seed::trend_law`]).
fn seed_law() -> Expr {
    Quantity::SIMULATED
        .iter()
        .filter_map(|m| trend_law(*m).map(|l| (m.key(), l.key())))
        .fold(lit(false), |acc, (q, l)| {
            acc.or(col("quantity").eq(lit(q)).and(col("law").eq(lit(l))))
        })
}
