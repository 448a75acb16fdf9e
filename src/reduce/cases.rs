//! The `cases` table: the case list with each case's `status` (`ok`,
//! `error`, `missing`), `error` and `wall_time_s`; and the result rows of
//! the finished cases the other tables start from.

use super::{ReduceError, perr};
use polars::prelude::*;

/// The case list `list` with the outcome of each case in the result rows
/// `res` (`missing` when it has none), in case order.
pub(super) fn cases(list: LazyFrame, res: LazyFrame) -> Result<DataFrame, ReduceError> {
    let outcome = res.group_by([col("case_id")]).agg([
        col("status").first(),
        col("error").first(),
        col("wall_time_s").first(),
    ]);
    list.join(
        outcome,
        [col("case_id")],
        [col("case_id")],
        JoinArgs::new(JoinType::Left),
    )
    .with_column(col("status").fill_null(lit("missing")))
    .sort(["case_index"], SortMultipleOptions::default())
    .collect()
    .map_err(perr("cases"))
}

/// The result rows `res` of the finished cases of `list`, with their
/// `case_index`.
pub(super) fn finished(list: LazyFrame, res: LazyFrame) -> LazyFrame {
    let index = list.select([col("case_id"), col("case_index")]);
    res.filter(col("status").eq(lit("ok"))).join(
        index,
        [col("case_id")],
        [col("case_id")],
        JoinArgs::new(JoinType::Inner),
    )
}
